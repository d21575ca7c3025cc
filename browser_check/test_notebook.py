"""The Playground in Notebook 7, as a student uses it: run all, then the keyboard on the explorer.

The same checks as in JupyterLab (``test_lab.py``; both from ``notebook_ui``): ``jupyter
notebook`` (the venv's Notebook 7) on a free port of 127.0.0.1, ``book/playground.ipynb`` run
all, then ArrowDown on the strategy drop-down and ArrowUp on a height slider change the
explorer (its figure and ``terrain_explorer.plan``), not the notebook's active cell, and Tab
skips the unused horizon slider.
"""
from __future__ import annotations

import pytest

from notebook_ui import (check_dropdown_keys, check_slider_keys, check_speed_drag,
                         jupyter_server, open_playground)


@pytest.fixture(scope="module")
def notebook(browser):
    with jupyter_server("notebook") as url, open_playground(browser, url, "notebook") as tab:
        yield tab


def test_arrow_keys_change_the_focused_dropdown_not_the_cell(notebook):
    check_dropdown_keys(notebook, "notebook")


def test_arrow_keys_move_the_focused_slider(notebook):
    check_slider_keys(notebook, "notebook")


def test_dragging_a_slider_replans_while_dragged_and_ends_on_the_value_let_go(notebook):
    check_speed_drag(notebook, "notebook")


#: Page errors of Notebook 7.7.0's own bundle, not of walklib: "schema" is raised as the
#: notebook opens, with no cell run (a document-model event; jupyterlab-myst 2.7.0 is built
#: against @jupyter/ydoc 3, Lab 4.7 and Notebook 7.7 ship 4), and "node" is test_lab.py's
#: LAB_MYST_ERROR, from jupyterlab-myst as well. Every widget check above passes in the page.
NOTEBOOK_LOAD_ERRORS = {"Cannot read properties of undefined (reading 'schema')",
                        "Cannot read properties of undefined (reading 'node')"}


def test_notebook_stays_offline_without_page_errors(notebook):
    assert not notebook.blocked, (
        f"Notebook 7 tried to load from the network: {sorted(set(notebook.blocked))}")
    errors = [e for e in notebook.page_errors if e not in NOTEBOOK_LOAD_ERRORS]
    assert not errors, errors[:5]
