"""The app's server under a class, measured without browsers (``widget_client.py``).

Eight students open ``make app`` at once, each over HTTP and the kernel's websocket as a browser
does, and receive the state of every widget, the three figures included: that is the server's
whole part of a first render. Then all change the strategy at once and wait for the new figure
(the re-plot), and disconnect without the page's shutdown request (a closed laptop): the
server must shut their kernels down by itself. The browser load test (``test_app_class.py``)
runs the same class in chromium, where this machine's CPU, shared by eight browsers, is most
of what it measures.
"""
from __future__ import annotations

import pytest

from classroom import settle_kernels, start_server, wait_for_kernels
from widget_client import headless_class

STUDENTS, POOL = 8, 9
#: The issue's goal for a first render (s): every student, all eight at once.
FIRST_RENDER_LIMIT_S = 5.0
#: The issue's goal for a re-plot under that load (s).
REPLOT_LIMIT_S = 2.0
#: app/voila.py shuts a kernel down 15 s after its last connection closed; the culler's look.
UNCONNECTED_S = 15 + 30


@pytest.fixture(scope="module")
def server_class():
    server = start_server({"APP_STUDENTS": STUDENTS, "APP_POOL": POOL},
                          log_name="app-server-load.log")
    try:
        wait_for_kernels(server, POOL, timeout=300)
        students = headless_class(server.url, STUDENTS)
        left = settle_kernels(server, [s.kernel for s in students if s.kernel], UNCONNECTED_S)
        yield {"students": students, "left": left, "log": server.log_text()}
    finally:
        server.stop()


def test_every_student_gets_all_three_figures_within_5_s(server_class):
    students = server_class["students"]
    assert not [s.error for s in students if s.error]
    assert len({s.kernel for s in students}) == STUDENTS  # each student has a kernel of their own
    assert all(s.figures == 3 for s in students), [s.figures for s in students]
    worst = max(s.first_render_s for s in students)
    assert worst <= FIRST_RENDER_LIMIT_S, [round(s.first_render_s, 2) for s in students]


def test_every_student_gets_the_new_figure_within_2_s_all_changing_at_once(server_class):
    replots = [s.replot_s for s in server_class["students"]]
    assert max(replots) <= REPLOT_LIMIT_S, [round(r, 2) for r in replots]


def test_kernels_of_students_who_vanished_are_shut_down(server_class):
    assert server_class["left"] == [], server_class["log"][-2000:]
