"""``python assignments/release.py NAME``: release an assignment on a JupyterHub, MathJax with it.

It generates the student version if there is none yet (never regenerates: see README.md), puts
MathJax (``feedback/mathjax/``'s ``tex-svg.js``) in ``release/<name>/mathjax/`` and runs
``nbgrader release_assignment``. Students then fetch ``<name>/mathjax/`` with the notebook,
and the feedback they fetch later, ``<name>/feedback/<time>/<name>.html``, finds it where
the template looks (``../../mathjax/``), so its maths is typeset offline. (nbgrader applies
one ignore list to fetching and submitting, so the folder, 2.1 MB, comes back with each
submission; ``make grade`` grades only the notebook.)
"""
from __future__ import annotations

import shutil
import sys
from pathlib import Path

from . import mathjax
from .driver import LOGS, assignment_command


def main(argv=None) -> int:
    args, course = assignment_command("release.py", __doc__.split("\n")[0], argv)
    if course is None:
        return 2
    name = args.assignment
    (course.root / LOGS).mkdir(exist_ok=True)
    log = course.root / LOGS / f"release_{name}.log"
    if not (course.root / "release" / name / f"{name}.ipynb").is_file():
        if course.run(["generate_assignment", name], log) != 0:
            print(f"release.py: could not generate {name}: see {log}", file=sys.stderr)
            return 2
    js = mathjax.install(course.root / "feedback")
    if js is not None:
        (course.root / "release" / name / "mathjax").mkdir(exist_ok=True)
        shutil.copy(js, course.root / "release" / name / "mathjax" / js.name)
    if course.run(["release_assignment", name, "--force"], log) != 0:
        print(f"release.py: nbgrader could not release {name}: see {log}", file=sys.stderr)
        return 2
    print(f"release.py: released {name}" + ("" if js else " (without MathJax)"))
    return 0
