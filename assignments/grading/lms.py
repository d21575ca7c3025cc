"""Reading who submitted what from the file names of an LMS's "download all submissions" zip.

``nbgrader zip_collect`` (``make collect``) uses :class:`LmsCollector`, which knows the names
that Canvas and Blackboard give the files in their downloads:

- Canvas: ``<student>[_late]_<user id>_<submission id>_<file>``, e.g.
  ``smithjane_late_1002_5002_a1_step_map-1.ipynb`` (``-1``: a resubmission); no time, but
  ``_late`` when Canvas judged it late: ``make collect`` leaves :data:`LATE_MARK` beside the
  submission, and the grading report lists it as late ("flagged by the LMS").
- Blackboard: ``<assignment>_<student>_attempt_<YYYY-MM-DD-HH-MM-SS>_<file>``, e.g.
  ``A1_carol_attempt_2027-02-02-18-30-00_a1_step_map.ipynb``; the time of the attempt (taken
  as UTC) becomes the submission's timestamp, so a late one is reported late.

The student's id is the name the LMS gives (lower case); import the roster with the same ids.
The notebook's name loses the copy marks that downloads add (``a1_step_map-1`` is
``a1_step_map``). A file that fits neither pattern is skipped, and ``make collect`` names it.
"""
from __future__ import annotations

import os
import re

from nbgrader.plugins.zipcollect import FileNameCollectorPlugin
from traitlets import List

from .submissions import normalized

BLACKBOARD = (r"(?P<assignment>.+)_(?P<student_id>[^_]+)_attempt_"
              r"(?P<timestamp>\d{4}-\d\d-\d\d-\d\d-\d\d-\d\d)_(?P<file_id>.+)")
CANVAS = (r"(?P<student_id>[a-z0-9]+)(?P<late>_late)?_(?P<user_id>\d+)_(?P<submission_id>\d+)_"
          r"(?P<file_id>.+)")
#: The file ``make collect`` writes beside a submission the LMS flagged late (it gave no time).
LATE_MARK = "lms_late.txt"


def parse(name: str, patterns=(BLACKBOARD, CANVAS)) -> dict | None:
    """``student_id``, ``file_id`` (and ``timestamp``, or ``late``) from one file name, or None.

    Examples
    --------
    >>> parse("smithjane_late_1002_5002_a1_step_map-1.ipynb")
    {'student_id': 'smithjane', 'file_id': 'a1_step_map.ipynb', 'late': True}
    >>> parse("smithjane_1002_5002_a1_step_map.ipynb")
    {'student_id': 'smithjane', 'file_id': 'a1_step_map.ipynb'}
    >>> parse("A1_carol_attempt_2027-02-02-18-30-00_a1_step_map.ipynb")["timestamp"]
    '2027-02-02 18:30:00 UTC'
    >>> parse("a1_step_map.ipynb") is None
    True
    """
    stem, ext = os.path.splitext(name)
    for pattern in patterns:
        match = re.fullmatch(pattern, stem, re.IGNORECASE)
        if match:
            found = match.groupdict()
            out = {"student_id": found["student_id"].lower(),
                   "file_id": normalized(found["file_id"]) + ext}
            if found.get("timestamp"):
                d = found["timestamp"].split("-")
                out["timestamp"] = f"{'-'.join(d[:3])} {':'.join(d[3:])} UTC"
            if found.get("late"):
                out["late"] = True
            return out
    return None


class LmsCollector(FileNameCollectorPlugin):
    """nbgrader's file-name collector, for the file names of Canvas and Blackboard downloads."""

    patterns = List([BLACKBOARD, CANVAS], help="Regular expressions tried in turn on each "
                    "file name (without its extension); each gives student_id and file_id, "
                    "and may give timestamp (YYYY-MM-DD-HH-MM-SS, UTC).").tag(config=True)

    def collect(self, submitted_file: str):
        if os.path.splitext(submitted_file)[1] not in self.valid_ext:
            return None
        found = parse(os.path.basename(submitted_file), self.patterns)
        if found is None:
            self.log.warning("No student in the file name: %s", submitted_file)
        return found
