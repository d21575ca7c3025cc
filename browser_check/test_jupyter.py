"""The Playground in JupyterLab and in Notebook 7, as a student uses it: run all, then the
keyboard and the mouse on the terrain explorer.

Each front end (``make lab``'s JupyterLab, ``make notebook``'s Notebook 7; the tests run once
for each) is started on a free port of 127.0.0.1 with a token; ``book/playground.ipynb`` is
opened and run all (``notebook_ui``). Then, with the keyboard only, the explorer's strategy
(ArrowDown on the focused drop-down) and a step's height (ArrowUp on the focused slider handle)
change: each key must change the control, not move the notebook's active cell, and the figure
and ``terrain_explorer.plan`` (read back by running a new cell) must follow; Tab from the
drop-down must skip the horizon slider, which the strategy does not use (where the focus goes
next is the front end's choice). The speed slider is then dragged with the mouse: the explorer
re-plans while the button is down and ends on the value let go. The chapters' MyST must render
(jupyterlab-myst): no raw ``{cite}`` role or ``(playground)=`` label shows.
"""
from __future__ import annotations

import re

import pytest

from browsing import screenshot
from notebook_ui import (EXPLORER, active_cell, figure_src, jupyter_server, open_playground,
                         press_on, run_python, settled, summary, wait_for_change)

from walklib.widgets.terrain_explorer import HEIGHT_STEP

#: Page errors of the front ends' own bundles, not of walklib (every widget check passes in the
#: same page). "node": JupyterLab 4.7 raises it now and then from jupyterlab-myst 2.7.0, which
#: Lab lists as not compatible (@jupyter/ydoc 3 against Lab's 4): seen once in Lab in CI, and in
#: Notebook 7.7.0 here. "schema": Notebook 7.7.0 raises it as it opens the notebook, before any
#: cell runs (a document-model event, the same mismatch).
FRONT_END_ERRORS = {"Cannot read properties of undefined (reading 'node')",
                    "Cannot read properties of undefined (reading 'schema')"}


@pytest.fixture(scope="module", params=["lab", "notebook"])
def jupyter(request, browser):
    with jupyter_server(request.param) as url, \
            open_playground(browser, url, request.param) as tab:
        tab.name = request.param
        yield tab


def test_myst_renders(jupyter):
    text = jupyter.page.locator(".jp-Notebook").inner_text()
    assert "(playground)=" not in text, "the MyST label shows raw"
    assert not re.search(r"\{cite\}`", text), "a raw {cite} role shows"


def test_arrow_keys_change_the_focused_dropdown_not_the_cell(jupyter):
    page = jupyter.page
    explorer = page.locator(EXPLORER).first
    select = explorer.locator(".widget-dropdown", has_text="strategy").locator("select")
    before = press_on(page, select, "ArrowDown")
    assert select.input_value() == "reactive", (
        explorer.get_attribute("data-lm-suppress-shortcuts"),
        page.evaluate("document.activeElement.outerHTML.slice(0, 200)"),
        explorer.locator(".walklib-figure").inner_html()[-400:])
    assert active_cell(page) == before["cell"], "ArrowDown moved the notebook's active cell"
    assert "reactive" in summary(page) and figure_src(page) != before["src"]
    # Tab skips the horizon slider (hidden: "reactive" does not use it)
    page.keyboard.press("Tab")
    focused = page.evaluate("(document.activeElement.closest('.widget-slider') || {}).innerText"
                            " || document.activeElement.tagName")
    assert "horizon" not in focused, f"Tab reached the unused horizon slider: {focused}"
    screenshot(jupyter, f"{jupyter.name}-after-dropdown")


def test_arrow_keys_move_the_focused_slider(jupyter):
    page = jupyter.page
    handle = page.locator(EXPLORER).first.locator(".widget-vslider", has_text="i=0").locator(
        ".noUi-handle")
    before = press_on(page, handle, "ArrowUp")
    assert active_cell(page) == before["cell"], "ArrowUp moved the notebook's active cell"
    assert figure_src(page) != before["src"]
    out = run_python(page, "p = terrain_explorer.plan; print(p.strategy, p.terrain_name, "
                           "round(float(p.terrain.heights[p.terrain.pad]), 4))")
    raised = f"{0.05 + HEIGHT_STEP:.4f}".rstrip("0")        # hill's 0.05 L + one slider step
    assert out.split() == ["reactive", "custom", raised], out


def test_dragging_a_slider_replans_while_dragged_and_ends_where_let_go(jupyter):
    page = jupyter.page
    slider = page.locator(EXPLORER).first.locator(".widget-hslider", has_text="speed")
    handle = slider.locator(".noUi-handle")
    handle.scroll_into_view_if_needed()
    box, track = handle.bounding_box(), slider.locator(".noUi-target").bounding_box()
    y = box["y"] + box["height"] / 2
    at = lambda fraction: track["x"] + fraction * track["width"]  # noqa: E731 (0.8..2.0 m/s)
    before = {"summary": settled(page), "src": figure_src(page)}
    page.mouse.move(box["x"] + box["width"] / 2, y)
    page.mouse.down()
    page.mouse.move(at(0.75), y, steps=10)                         # about 1.7 m/s
    try:
        wait_for_change(page, before["summary"])       # re-planned while the button is down
    finally:
        page.mouse.move(at(0.55), y, steps=10)                     # back to about 1.46 m/s
        page.mouse.up()
    final = settled(page)
    shown = slider.locator(".widget-readout").inner_text().strip()
    assert final != before["summary"] and figure_src(page) != before["src"]
    out = run_python(page, "c = terrain_explorer.controls; p = terrain_explorer.plan; "
                           "from walklib import Walker; w = Walker.from_si(c['speed'].value, "
                           "1.0, c['step_length'].value); print(f\"{c['speed'].value:.2f}\", "
                           "p.walker == w, f'{p.total_work:.4f}')")
    speed, same_walker, work = out.split()
    assert speed == shown and 1.35 < float(shown) < 1.6, (shown, out)   # where it was let go
    assert same_walker == "True", out
    assert f"push-off work {work} MgL" in final, (work, final)   # the summary of that plan
    screenshot(jupyter, f"{jupyter.name}-after-drag")


def test_console_is_clean_and_offline(jupyter):
    assert not jupyter.blocked, (
        f"{jupyter.name} tried to load from the network: {sorted(set(jupyter.blocked))}")
    page_errors = [e for e in jupyter.page_errors if e not in FRONT_END_ERRORS]
    assert not page_errors, page_errors[:5]
    errors = [e for e in jupyter.console_errors + jupyter.page_errors
              if "favicon" not in e and "ydoc" not in e]
    assert len(errors) < 50, errors[:5]
