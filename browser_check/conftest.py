"""Browser checks of the built book and the Voilà app (``make browser-check``).

Playwright for Python drives Debian's chromium (``CHROMIUM``; ``playwright install`` is never
used). Every request that is not to 127.0.0.1 (or ``file:``, ``data:``, ``blob:``) is aborted
and recorded, so the checks prove that the pages work offline. Screenshots go to
``_build/screenshots/``.
"""
from __future__ import annotations

import functools
import http.server
import shutil
import threading
from pathlib import Path

import pytest

from browsing import BUILD, CHROMIUM, CHROMIUM_ARGS, open_tab as _open_tab


@pytest.fixture(scope="session")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api")
    if not shutil.which(CHROMIUM) and not Path(CHROMIUM).is_file():
        pytest.fail(f"no chromium at {CHROMIUM}: install Debian's (apt-get install chromium) "
                    "or set CHROMIUM; `playwright install` is not used")
    with sync_api.sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()


@pytest.fixture
def open_tab(browser):
    """``open_tab()``: a fresh page in its own context, with request blocking; closed after."""
    contexts = []

    def make(width: int = 1100, height: int = 900):
        context, tab = _open_tab(browser, width, height)
        contexts.append(context)
        return tab

    yield make
    for context in contexts:
        context.close()


@pytest.fixture(scope="session")
def site():
    """The built book served on 127.0.0.1 (a thread), as ``http://127.0.0.1:<port>``."""
    html = BUILD / "html"
    if not (html / "index.html").is_file():
        pytest.fail(f"no built book in {html}: run `make book` first (make browser-check does)")

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                             functools.partial(Quiet, directory=str(html)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()
