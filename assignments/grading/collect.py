"""``make collect``: put an LMS's "download all submissions" zip into ``submitted/``.

``python assignments/collect.py ASSIGNMENT ZIP`` copies the zip to
``downloaded/<assignment>/archive/`` and runs ``nbgrader zip_collect`` with the course's
collector (:mod:`lms`: Canvas and Blackboard file names), which writes each notebook to
``submitted/<student>/<assignment>/<assignment>.ipynb`` (with ``timestamp.txt`` when the name
holds the time). Several zips of one assignment (say, one per section) can be collected one
after another. Every file of the zip that names no student is listed, and then the exit
status is 1; a missing or broken zip or an unknown assignment is one line on stderr, exit 2.
"""
from __future__ import annotations

import re
import shutil
import sys
import zipfile
from pathlib import Path

from .driver import LOGS, assignment_command
from .lms import LATE_MARK, parse


def _mark_late(submitted: Path, name: str, zip_path: Path, collected: list) -> None:
    """Leave LATE_MARK beside each collected submission that the LMS flagged late (and remove
    an old one from a submission collected again on time)."""
    with zipfile.ZipFile(zip_path) as z:
        late = {found["student_id"] for member in z.namelist()
                if (found := parse(Path(member).name)) and found.get("late")}
    for student in collected:
        mark = submitted / student / name / LATE_MARK
        if student in late:
            mark.write_text("flagged late by the LMS, which gave no submission time\n")
        else:
            mark.unlink(missing_ok=True)


def main(argv=None) -> int:
    args, course = assignment_command("make collect", __doc__.split("\n")[0], argv,
                                      ("zip", Path))
    if course is None:
        return 2
    name = args.assignment
    if not zipfile.is_zipfile(args.zip):
        print(f"make collect: {args.zip} is not a zip file (give ZIP=<the LMS's download of "
              "all submissions>)", file=sys.stderr)
        return 2
    if not (course.root / "release" / name).is_dir():
        log = course.root / LOGS / f"generate_{name}.log"
        log.parent.mkdir(exist_ok=True)
        if course.run(["generate_assignment", name], log) != 0:
            print(f"make collect: could not generate {name}: see {log}", file=sys.stderr)
            return 2
    archive = course.root / "downloaded" / name / "archive"
    if archive.exists():
        shutil.rmtree(archive)
    archive.mkdir(parents=True)
    shutil.copy(args.zip, archive / args.zip.name)
    log = course.root / LOGS / f"zip_collect_{name}.log"
    log.parent.mkdir(exist_ok=True)
    rc = course.run(["zip_collect", name, "--force"], log)
    text = log.read_text(errors="replace")
    if rc != 0:
        print(f"make collect: nbgrader zip_collect failed: see {log}", file=sys.stderr)
        return 2
    collected = sorted(set(re.findall(rf"Copying to: .*/submitted/([^/]+)/{name}/", text)))
    _mark_late(course.root / "submitted", name, args.zip, collected)
    skipped = re.findall(r"No student in the file name: .*/extracted/(.*)$", text, re.M)
    print(f"make collect: {len(collected)} submission(s) of {name} in "
          f"assignments/submitted/: {', '.join(collected) or 'none'}")
    for path in skipped:
        print(f"make collect: skipped {path}: its name gives no student (expected Canvas's "
              "<student>_<id>_<id>_<file> or Blackboard's "
              "<assignment>_<student>_attempt_<time>_<file>)", file=sys.stderr)
    return 1 if skipped else 0
