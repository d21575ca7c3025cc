"""The Playground in JupyterLab, as a student uses it: run all, then the keyboard on the explorer.

The test starts JupyterLab (the venv's, as ``make lab`` does) on a free port of 127.0.0.1 with
a token, opens ``book/playground.ipynb``, runs all its cells, and then, with the keyboard only,
changes the terrain explorer's strategy and a step's height (``notebook_ui``: the same checks
run in Notebook 7 in ``test_notebook.py``). It also checks that the chapters' MyST renders
(jupyterlab-myst): no raw ``{cite}`` role or ``(playground)=`` label shows.
"""
from __future__ import annotations

import re

import pytest

from notebook_ui import (check_dropdown_keys, check_slider_keys, check_speed_drag,
                         jupyter_server, open_playground)


@pytest.fixture(scope="module")
def lab(browser):
    with jupyter_server("lab") as url, open_playground(browser, url, "lab") as tab:
        yield tab


def test_myst_renders_in_lab(lab):
    text = lab.page.locator(".jp-Notebook").inner_text()
    assert "(playground)=" not in text, "the MyST label shows raw"
    assert not re.search(r"\{cite\}`", text), "a raw {cite} role shows"


def test_arrow_keys_change_the_focused_dropdown_not_the_cell(lab):
    check_dropdown_keys(lab, "lab")


def test_arrow_keys_move_the_focused_slider(lab):
    check_slider_keys(lab, "lab")


def test_dragging_a_slider_replans_while_dragged_and_ends_on_the_value_let_go(lab):
    check_speed_drag(lab, "lab")


#: A page error JupyterLab 4.7 raises now and then from jupyterlab-myst 2.7.0, which Lab lists
#: as not compatible (@jupyter/ydoc 3 against Lab's 4): seen once in CI, not reproduced, and
#: not from walklib's widgets (every widget test above passes in the same page).
LAB_MYST_ERROR = "Cannot read properties of undefined (reading 'node')"


def test_lab_console_is_clean(lab):
    errors = [e for e in lab.console_errors + lab.page_errors
              if "favicon" not in e and "ydoc" not in e]
    assert not lab.blocked, f"Lab tried to load from the network: {sorted(set(lab.blocked))}"
    page_errors = [e for e in lab.page_errors if e != LAB_MYST_ERROR]
    assert not page_errors, page_errors[:5]
    assert len(errors) < 50, errors[:5]
