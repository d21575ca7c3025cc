"""The Playground web app, live: ``make app`` on a free port, driven in chromium.

The test starts the documented command, waits for the three explorers, changes the terrain
explorer's strategy (a click on its drop-down) and then a step's height (the keyboard, on the
slider), and checks after each change that the figure changed and that the work summary shows
what ``walklib.plan`` gives for the setting read back from the page.
"""
from __future__ import annotations

import re
import subprocess

import pytest

from browsing import ROOT, free_port, open_tab, screenshot, stop_group, wait_until_serving

import walklib
from walklib import Terrain, Walker
from walklib.widgets.terrain_explorer import HEIGHT_STEP, parse_heights

START_TIMEOUT_S = 90      # Voila serving (first run imports walklib, casadi, matplotlib)
RENDER_TIMEOUT_MS = 180_000   # the page: kernel start, imports, the sweep of HorizonExplorer
CHANGE_TIMEOUT_MS = 20_000


@pytest.fixture(scope="module")
def app_url():
    port = free_port()
    (ROOT / "_build").mkdir(exist_ok=True)
    log = open(ROOT / "_build" / "app.log", "w")
    process = subprocess.Popen(["make", "--no-print-directory", "app", f"APP_PORT={port}"],
                               cwd=ROOT, stdout=log, stderr=subprocess.STDOUT,
                               start_new_session=True)
    url = f"http://127.0.0.1:{port}/"
    try:
        try:
            wait_until_serving(process, url + "voila/static/", "`make app`", START_TIMEOUT_S)
        except RuntimeError as error:
            pytest.fail(f"{error} (see _build/app.log)")
        yield url
    finally:
        stop_group(process)                     # make, voila and its kernels: our group only
        log.close()


def summary_numbers(p) -> tuple[str, str]:
    """What the summary must show for plan ``p``: total work and change against nominal."""
    return f"{p.total_work:.4f}", f"{p.work_change_percent:+.2f} %"


@pytest.fixture(scope="module")
def app(browser, app_url):
    context, tab = open_tab(browser, 1200, 2600)  # Voila scrolls inside the page: a tall window
    tab.page.goto(app_url, timeout=RENDER_TIMEOUT_MS)
    tab.page.wait_for_function("document.querySelectorAll('.walklib-summary').length >= 3 && "
                               "[...document.querySelectorAll('.walklib-figure img')]"
                               ".every(i => i.complete && i.naturalWidth > 0)",
                               timeout=RENDER_TIMEOUT_MS)
    yield tab
    context.close()


def terrain_explorer(page):
    return page.locator(".walklib-explorer").first


def state(page) -> dict:
    explorer = terrain_explorer(page)
    return {"summary": explorer.locator(".walklib-summary").inner_text(),
            "figure": explorer.locator(".walklib-figure img").get_attribute("src"),
            "heights": explorer.locator(".widget-text input").input_value(),
            "message": explorer.locator(".walklib-message").inner_text()}


def wait_for_new_summary(page, old: str) -> None:
    page.wait_for_function(
        "old => { const s = document.querySelector('.walklib-explorer .walklib-summary');"
        " return s && s.innerText !== old; }", arg=old, timeout=CHANGE_TIMEOUT_MS)


def test_the_app_shows_three_explorers_and_no_code(app):
    page = app.page
    assert page.locator(".walklib-explorer").count() == 3
    code = page.locator(".jp-CodeCell .jp-InputArea, .jp-CodeMirrorEditor").filter(visible=True)
    assert code.count() == 0, "the app shows code"
    text = page.locator("body").inner_text()
    assert "Walking on uneven terrain: the playground" in text
    assert not re.search(r"\{(cite|glue|numref|ref)[^}]*\}`|```\{", text), "raw MyST in the app"
    screenshot(app, "app")


def test_strategy_by_click_replans(app):
    page = app.page
    before = state(page)
    explorer = terrain_explorer(page)
    explorer.locator(".widget-dropdown", has_text="strategy").locator("select").select_option(
        "reactive")
    wait_for_new_summary(page, before["summary"])
    after = state(page)
    expected = walklib.plan(Terrain.from_heights(parse_heights(after["heights"])), Walker(),
                            strategy="reactive")
    work, change = summary_numbers(expected)
    assert work in after["summary"] and change in after["summary"], (after["summary"], work, change)
    assert "reactive" in after["summary"]
    assert after["figure"] != before["figure"], "the figure did not change"
    assert not after["message"]


def test_height_by_keyboard_replans(app):
    page = app.page
    before = state(page)
    heights = parse_heights(before["heights"])
    explorer = terrain_explorer(page)
    handle = explorer.locator(".widget-vslider", has_text="i=2").locator(".noUi-handle")
    handle.focus()
    page.keyboard.press("ArrowUp")
    wait_for_new_summary(page, before["summary"])
    after = state(page)
    raised = parse_heights(after["heights"])
    assert raised[2] > heights[2] and raised[:2] + raised[3:] == heights[:2] + heights[3:]
    assert raised[2] - heights[2] == pytest.approx(HEIGHT_STEP)    # one slider step, 5 mm
    expected = walklib.plan(Terrain.from_heights(raised), Walker(), strategy="reactive")
    work, change = summary_numbers(expected)
    assert work in after["summary"] and change in after["summary"], (after["summary"], work, change)
    assert after["figure"] != before["figure"], "the figure did not change"
    screenshot(app, "app-after-changes")


def test_the_app_console_is_clean_and_offline(app):
    assert not app.console_errors and not app.page_errors, app.console_errors + app.page_errors
    assert not app.failed, app.failed
    assert not app.blocked, f"the app tried to load from the network: {sorted(set(app.blocked))}"
