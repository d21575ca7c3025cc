"""``make grade``: grade every submission that can be graded, and say what happened to each.

For each folder ``submitted/<student>/<assignment>/`` it

1. finds the notebook, even renamed (:mod:`submissions`), and reads it; a file that is not a
   notebook is *not graded*, with the reason;
2. compares it with the released version: deleted, edited or re-pointed read-only cells are
   *tampered* (graded, with nbgrader restoring the cells; deleted ones are put back here);
3. stages the repaired copy in ``.staged/`` (the student's file is never changed) and runs
   ``nbgrader autograde`` on it in its own process, several at once, each with a bound on the
   whole notebook (a cell has its own limit, :mod:`kernel_guard`);
4. writes feedback for everything graded, then ``grading-report.md`` and ``grades.csv``
   (:mod:`report`).

It exits 1 when something needs the instructor (a submission not graded, or tampered with),
else 0. Submissions already graded from the same file are not graded again (``--force``
does). Everything nbgrader prints goes to ``grading-logs/``; the terminal gets one line per
submission.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

import nbformat

from . import mathjax, report
from .lms import LATE_MARK
from .submissions import compare_with_release, find_notebook, read_notebook

STAGED = ".staged"
LOGS = "grading-logs"
STATE = ".grading-state.json"


@dataclass
class Result:
    """One student's submission of one assignment, and what grading made of it."""

    student: str
    assignment: str
    status: str = "graded"          # graded | not graded | tampered | late
    reason: str = ""
    todo: str = ""
    notes: list = field(default_factory=list)
    score: float | None = None
    max_score: float | None = None
    needs_manual: bool = False
    seconds_late: float = 0.0
    late_note: str = ""             # late without a time (the LMS only flagged it)
    seconds: float | None = None    # grading time
    digest: str = ""


class Course:
    """The course folder, and how to run nbgrader in it."""

    def __init__(self, root: Path, cell_timeout: float, notebook_timeout: float):
        self.root = Path(root).resolve()
        self.cell_timeout, self.notebook_timeout = cell_timeout, notebook_timeout
        self.assignments = sorted(p.name for p in (self.root / "source").iterdir()
                                  if p.is_dir())
        bin_dir = str(Path(sys.executable).parent)
        self.env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ.get("PATH", ""),
                        WALKLIB_GRADING_CELL_TIMEOUT=str(cell_timeout),
                        PYTHONWARNINGS="ignore")
        self.nbgrader = [sys.executable, "-m", "nbgrader"]

    def run(self, args, log: Path | None = None, timeout: float | None = None) -> int:
        """Run ``nbgrader args`` in the course folder; its output goes to ``log``."""
        out = open(log, "w") if log else subprocess.DEVNULL
        try:
            proc = subprocess.Popen(self.nbgrader + list(args), cwd=self.root, env=self.env,
                                    stdout=out, stderr=subprocess.STDOUT,
                                    start_new_session=True)
            try:
                return proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)  # nbgrader and its kernel
                proc.wait()
                return -1
        finally:
            if log:
                out.close()

    def released(self, name: str):
        return nbformat.read(self.root / "release" / name / f"{name}.ipynb", as_version=4)


def ensure_released(course: Course) -> None:
    """Generate the student versions that do not exist yet (never regenerate: see README)."""
    from nbgrader.api import Gradebook, MissingEntry
    with Gradebook(f"sqlite:///{course.root / 'gradebook.db'}") as gb:
        for name in course.assignments:
            try:
                known = bool(gb.find_assignment(name).notebooks)
            except MissingEntry:
                known = False
            if not known or not (course.root / "release" / name).is_dir():
                log = course.root / LOGS / f"generate_{name}.log"
                if course.run(["generate_assignment", name, "--force"], log) != 0:
                    raise SystemExit(f"make grade: could not generate {name}: see {log}")


def _digest(folder: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(folder.iterdir()):
        if p.is_file():
            h.update(p.name.encode() + b"\0" + p.read_bytes())
    return h.hexdigest()


def prepare(course: Course, folder: Path, name: str) -> Result:
    """Find, read and check one submission, and stage what nbgrader will grade."""
    student = folder.parent.name
    result = Result(student, name, digest=_digest(folder))
    found = find_notebook(folder, name)
    if found.path is None:
        result.status, result.reason, result.todo = "not graded", found.problem, found.todo
        return result
    if found.renamed_from:
        result.notes.append(f"graded {found.renamed_from} (expected {name}.ipynb)")
    nb, problem = read_notebook(found.path)
    if nb is None:
        result.status = "not graded"
        result.reason = f"{found.path.name} {problem}"
        result.todo = ("ask the student to download the notebook again from Jupyter "
                       "(File > Download) and resubmit")
        return result
    changes, repaired = compare_with_release(nb, course.released(name))
    if changes:
        result.status = "tampered"
        result.reason = "; ".join(changes.lines())
        result.todo = ("graded with the original cells restored; check the notebook and "
                       "talk to the student")
    staged = course.root / STAGED / student / name
    if staged.exists():
        shutil.rmtree(staged)
    staged.mkdir(parents=True)
    nbformat.write(repaired, staged / f"{name}.ipynb")
    for extra in ("timestamp.txt", "submission_secret.txt"):  # as `nbgrader collect` left them
        if (folder / extra).is_file():  # (release_feedback needs the secret)
            shutil.copy(folder / extra, staged / extra)
    return result


def autograde(course: Course, result: Result) -> Result:
    """Run ``nbgrader autograde`` on one staged submission, within the notebook's bound."""
    log = course.root / LOGS / f"{result.student}__{result.assignment}.log"
    autograded = course.root / "autograded" / result.student / result.assignment
    start = time.monotonic()
    rc = course.run(["autograde", result.assignment, "--student", result.student, "--force",
                     f"--CourseDirectory.submitted_directory={STAGED}"], log,
                    timeout=course.notebook_timeout)
    if rc != 0 and "database is locked" in log.read_text(errors="replace"):
        rc = course.run(["autograde", result.assignment, "--student", result.student,
                         "--force", f"--CourseDirectory.submitted_directory={STAGED}"], log,
                        timeout=course.notebook_timeout)
    result.seconds = round(time.monotonic() - start, 1)
    notebook = autograded / f"{result.assignment}.ipynb"
    if rc == 0 and notebook.is_file():
        result.notes += _stopped_cells(notebook, course.cell_timeout)
        return result
    if autograded.exists():
        shutil.rmtree(autograded, ignore_errors=True)
    result.status = "not graded"
    if rc == -1:
        result.reason = (f"grading took longer than {course.notebook_timeout:g} s for the "
                         "whole notebook and was stopped")
    else:
        errors = [line for line in log.read_text(errors="replace").splitlines()
                  if "ERROR" in line or "Error" in line]
        result.reason = "nbgrader could not grade it: " + (errors[-1].strip()[:200]
                                                          if errors else f"exit status {rc}")
    result.todo = f"see {LOGS}/{log.name}; fix the notebook or grade it by hand"
    return result


def _stopped_cells(path: Path, limit: float) -> list:
    nb = nbformat.read(path, as_version=4)
    stopped = [c.metadata.get("nbgrader", {}).get("grade_id", f"cell {i + 1}")
               for i, c in enumerate(nb.cells) if c.cell_type == "code"
               and any(o.get("ename") in ("CellTimeout", "CellTimeoutError", "KeyboardInterrupt")
                       for o in c.get("outputs", []))]
    return [f"cell {g} was stopped after {limit:g} s" for g in stopped]


def read_scores(course: Course, results: list) -> None:
    """Fill in the scores and lateness of the graded results from the gradebook."""
    from nbgrader.api import Gradebook, MissingEntry
    with Gradebook(f"sqlite:///{course.root / 'gradebook.db'}") as gb:
        for r in results:
            if r.status == "not graded":
                continue
            try:
                sub = gb.find_submission(r.assignment, r.student)
            except MissingEntry:
                r.status, r.reason = "not graded", "no record in the gradebook"
                continue
            r.score, r.max_score = float(sub.score), float(sub.max_score)
            r.needs_manual = bool(sub.needs_manual_grade)
            r.seconds_late = float(sub.total_seconds_late or 0)
            flagged = (course.root / "submitted" / r.student / r.assignment / LATE_MARK).is_file()
            if flagged and not r.seconds_late:
                r.late_note = "flagged by the LMS"
            if (r.seconds_late > 0 or flagged) and r.status == "graded":
                r.status = "late"


def default_course() -> Path:
    """The course folder: the current one if it is a course (as on a hub), else this one."""
    here = Path.cwd()
    if (here / "nbgrader_config.py").is_file() and (here / "source").is_dir():
        return here
    return Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="make grade", description=__doc__.split("\n")[0])
    parser.add_argument("--course", type=Path, default=default_course())
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--cell-timeout", type=float, default=60.0)
    parser.add_argument("--notebook-timeout", type=float, default=600.0)
    parser.add_argument("--force", action="store_true", help="grade everything again")
    args = parser.parse_args(argv)
    course = Course(args.course, args.cell_timeout, args.notebook_timeout)
    (course.root / LOGS).mkdir(exist_ok=True)
    folders = sorted(p for p in (course.root / "submitted").glob("*/*") if p.is_dir())
    if not folders:
        print("make grade: no submissions in assignments/submitted/<student>/<assignment>/; "
              "collect them first (see assignments/README.md), or make demo-submissions",
              file=sys.stderr)
        return 2
    ensure_released(course)
    state_file = course.root / STATE
    state = json.loads(state_file.read_text()) if state_file.is_file() else {}
    results, todo, unknown = [], [], []
    for folder in folders:
        name = folder.name
        if name not in course.assignments:
            unknown.append(folder)
            continue
        key = f"{folder.parent.name}/{name}"
        old = state.get(key)
        done = course.root / "autograded" / folder.parent.name / name / f"{name}.ipynb"
        if (not args.force and old and old["digest"] == _digest(folder)
                and (done.is_file() or old["status"] == "not graded")):
            results.append(Result(**old))
            continue
        result = prepare(course, folder, name)
        results.append(result)
        if result.status != "not graded":
            todo.append(result)
    for folder in unknown:
        results.append(Result(folder.parent.name, folder.name, "not graded",
                              f"no assignment called {folder.name}",
                              f"rename the folder to one of {', '.join(course.assignments)}"))
    start = time.monotonic()
    with ThreadPoolExecutor(max(1, args.jobs)) as pool:
        for r in pool.map(lambda r: autograde(course, r), todo):
            print(f"graded {r.student}/{r.assignment}: {r.status}"
                  + (f" ({r.reason})" if r.reason else "") + f" in {r.seconds:g} s")
    wall = time.monotonic() - start
    read_scores(course, results)
    graded = sorted({r.assignment for r in results if r.status != "not graded"})
    mathjax.install(course.root / "feedback")
    for name in graded:
        course.run(["generate_feedback", name, "--force"],
                   course.root / LOGS / f"feedback_{name}.log")
    state.update({f"{r.student}/{r.assignment}": asdict(r) for r in results
                  if r.assignment in course.assignments})
    state_file.write_text(json.dumps(state, indent=1))
    report.write(course, results, wall, len(todo))
    needs_you = [r for r in results if r.status in ("not graded", "tampered")]
    print(f"make grade: {len(results)} submissions, {len(todo)} graded now in {wall:.0f} s; "
          f"report in assignments/{report.REPORT}, grades in assignments/{report.CSV}")
    if needs_you:
        print(f"make grade: {len(needs_you)} submission(s) need you: see "
              f"assignments/{report.REPORT}", file=sys.stderr)
        return 1
    return 0


def assignment_command(prog: str, description: str, argv, *extra):
    """Read ``<assignment> [extra ...] [--course DIR]`` for a command on one assignment.

    ``extra`` are ``(name, type)`` of further positional arguments. Returns ``(args, course)``,
    or ``(None, None)`` after saying in one line that there is no such assignment.
    """
    parser = argparse.ArgumentParser(prog=prog, description=description)
    parser.add_argument("assignment")
    for name, kind in extra:
        parser.add_argument(name, type=kind)
    parser.add_argument("--course", type=Path, default=default_course())
    args = parser.parse_args(argv)
    course = Course(args.course, 60, 600)
    if args.assignment not in course.assignments:
        print(f"{prog}: no assignment called {args.assignment!r}; use one of "
              f"{', '.join(course.assignments)}", file=sys.stderr)
        return None, None
    return args, course
