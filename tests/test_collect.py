"""An LMS's zips, a roster and a due date, through ``make collect`` and ``make grade``.

One module-scoped fixture copies the course into a temporary folder, releases A1, imports a
roster of four students (``nbgrader db student import``), sets A1's due date
(``nbgrader db assignment add --duedate``) and collects two downloads with
``assignments/collect.py`` (what ``make collect`` runs):

- a Canvas zip (``<student>[_late]_<user id>_<submission id>_<file>``): ``smithjane`` with the
  solutions, ``jonesbob`` with the release untouched, flagged late by Canvas and renamed as a
  resubmission (``a1_step_map-1.ipynb``), and a stray ``a1_step_map.ipynb`` with no student;
- a Blackboard zip (``<assignment>_<student>_attempt_<time>_<file>``): ``carol`` with the
  solutions, one day and 1.5 hours after the due date.

``dave`` is on the roster and submitted nothing. Then ``grade.py`` grades what was collected.
"""
from __future__ import annotations

import csv
import subprocess
import sys
import zipfile
from pathlib import Path

import nbformat
import pytest

from scripts import course_copy, load_script

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

ROOT = Path(__file__).resolve().parents[1]
COURSE = ROOT / "assignments"
A1 = "a1_step_map"
DUE = "2027-02-01 17:00:00 UTC"
ROSTER = """id,first_name,last_name,email
smithjane,Jane,Smith,jane@example.org
jonesbob,Bob,Jones,bob@example.org
carol,Carol,King,carol@example.org
dave,Dave,Lee,dave@example.org
"""


def _zip(path, files):
    with zipfile.ZipFile(path, "w") as z:
        for name, nb in files.items():
            z.writestr(name, nbformat.writes(nb))
    return path


@pytest.fixture(scope="module")
def collected(tmp_path_factory):
    root = tmp_path_factory.mktemp("lms")
    env = course_copy(root)

    def nbgrader(*args):
        subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=root, env=env,
                       check=True, capture_output=True)

    nbgrader("generate_assignment", A1)
    (root / "roster.csv").write_text(ROSTER)
    nbgrader("db", "student", "import", "roster.csv")
    nbgrader("db", "assignment", "add", A1, f"--duedate={DUE}")

    demo = load_script(str((COURSE / "demo_submissions.py").relative_to(ROOT)))
    release = nbformat.read(root / "release" / A1 / f"{A1}.ipynb", as_version=4)
    solved = demo.fill_solutions(release, nbformat.read(
        root / "source" / A1 / f"{A1}.ipynb", as_version=4))
    canvas = _zip(root / "canvas.zip", {
        f"smithjane_1001_5001_{A1}.ipynb": solved,
        f"jonesbob_late_1002_5002_{A1}-1.ipynb": release,
        f"{A1}.ipynb": solved,
    })
    blackboard = _zip(root / "blackboard.zip", {
        f"A1_carol_attempt_2027-02-02-18-30-00_{A1}.ipynb": solved})

    def collect(zip_path):
        return subprocess.run([sys.executable, str(COURSE / "collect.py"), A1, str(zip_path),
                               "--course", str(root)], env=env, capture_output=True,
                              text=True, timeout=300)

    runs = {"canvas": collect(canvas), "blackboard": collect(blackboard)}
    grade = subprocess.run([sys.executable, str(COURSE / "grade.py"), "--course", str(root),
                            "--jobs", "2"], env=env, capture_output=True, text=True,
                           timeout=600)
    with open(root / "grades.csv", newline="") as f:
        rows = {(r["student_id"], r["assignment"]): r for r in csv.DictReader(f)}
    return {"root": root, "runs": runs, "grade": grade, "rows": rows,
            "report": (root / "grading-report.md").read_text(), "collect": collect}


def test_canvas_names_land_in_each_students_folder_and_the_stray_file_is_named(collected):
    run = collected["runs"]["canvas"]
    assert run.returncode == 1, run  # the stray file needs the instructor
    assert run.stdout.strip() == (f"make collect: 2 submission(s) of {A1} in "
                                  "assignments/submitted/: jonesbob, smithjane")
    assert run.stderr.startswith(f"make collect: skipped canvas/{A1}.ipynb: its name gives no "
                                 "student"), run.stderr
    assert len(run.stderr.strip().splitlines()) == 1
    submitted = collected["root"] / "submitted"
    assert sorted(p.name for p in (submitted / "jonesbob" / A1).iterdir()) == [
        f"{A1}.ipynb", "lms_late.txt"]  # Canvas's _late flag, kept for the report
    assert [p.name for p in (submitted / "smithjane" / A1).iterdir()] == [f"{A1}.ipynb"]
    assert collected["runs"]["blackboard"].returncode == 0
    assert (submitted / "carol" / A1 / "timestamp.txt").read_text() == "2027-02-02 18:30:00"


def test_collected_submissions_are_graded(collected):
    rows = collected["rows"]
    assert (rows[("smithjane", A1)]["status"], rows[("smithjane", A1)]["score"]) == (
        "graded", "18")  # A1's 18 test points (assignments/README.md)
    # Canvas flagged jonesbob's file late (``_late``) but gives no time: late, by the LMS's word.
    bob = rows[("jonesbob", A1)]
    assert (bob["status"], bob["score"], bob["late_by"]) == ("late", "0", "flagged by the LMS")
    assert f"| jonesbob | {A1} | late | 0 / 22 |  | flagged by the LMS |" in (
        collected["report"])


def test_a_late_submission_is_late_in_the_report_and_the_roster_lists_who_is_missing(
        collected):
    row = collected["rows"][("carol", A1)]
    # 2027-02-02 18:30 against a due date of 2027-02-01 17:00: 1 day 1 h 30 min late.
    assert (row["status"], row["late_by"], row["score"]) == ("late", "1 day, 1:30:00", "18")
    report = collected["report"]
    assert f"| {A1} | 2027-02-01 17:00 UTC |" in report
    assert f"| carol | {A1} | late | 18 / 22 |" in report
    assert "Late policy: late submissions are graded in full and flagged here" in report
    dave = collected["rows"][("dave", A1)]
    assert (dave["status"], dave["score"], dave["reason"]) == ("not submitted", "",
                                                             "no submission")
    assert collected["grade"].returncode == 0, collected["grade"].stderr


def test_a_missing_zip_or_unknown_assignment_is_one_line(collected, tmp_path):
    run = collected["collect"](tmp_path / "nowhere.zip")
    assert (run.returncode, run.stdout) == (2, "")
    assert run.stderr == (f"make collect: {tmp_path / 'nowhere.zip'} is not a zip file "
                          "(give ZIP=<the LMS's download of all submissions>)\n")
    run = subprocess.run([sys.executable, str(COURSE / "collect.py"), "a9", str(tmp_path),
                          "--course", str(collected["root"])], capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.startswith("make collect: no assignment "
                                                         "called 'a9'; use one of a1_step_map")
