"""Shared test set-up: the data folder and the paper's terrains."""
import os
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")  # tests draw off-screen, whatever MPLBACKEND says

ROOT = Path(__file__).resolve().parents[1]
# CI and these machines keep the data at ../shared (never committed into the project).
_SHARED_DATA = ROOT.parent / "shared" / "data" / "uneventerrainexperiment"
if "WALKLIB_DATA_DIR" not in os.environ and _SHARED_DATA.is_dir():
    os.environ["WALKLIB_DATA_DIR"] = str(_SHARED_DATA)

from walklib import TERRAIN_NAMES  # noqa: E402


@pytest.fixture(scope="session")
def data_dir() -> Path:
    path = os.environ.get("WALKLIB_DATA_DIR")
    if not path:
        pytest.fail("WALKLIB_DATA_DIR is not set and ../shared/data/uneventerrainexperiment is missing")
    return Path(path)


@pytest.fixture(params=TERRAIN_NAMES)
def terrain_name(request) -> str:
    return request.param


@pytest.fixture(autouse=True)
def _close_figures():
    """Figures made by a test are closed after it (the tests draw with the Agg backend)."""
    yield
    import matplotlib.pyplot as plt
    plt.close("all")
