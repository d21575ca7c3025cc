"""Every public docstring example in walklib runs and prints what it says."""
import doctest
import importlib
import pkgutil

import matplotlib.pyplot as plt
import pytest

import walklib

MODULES = sorted(m.name for m in pkgutil.walk_packages(walklib.__path__, "walklib.") if m.name != "walklib.__main__")


@pytest.mark.parametrize("name", MODULES)
def test_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    plt.close("all")  # plotting examples leave their figures open
    assert result.failed == 0, f"{result.failed} docstring example(s) failed in {name}"
