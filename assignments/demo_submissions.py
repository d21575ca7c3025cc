"""Fake student submissions, for a local demo of ``make grade`` (and for the tests).

Run it from this folder after ``make assignments`` (``make demo-submissions`` does both)::

    python demo_submissions.py

For every assignment in ``release/`` it writes two submissions in nbgrader's layout,
``submitted/<student>/<assignment>/<assignment>.ipynb``:

- ``demo-solutions``: the student version with every solution cell filled in from the
  instructor's version in ``source/``, as a student who got everything right would submit it
  (the autograded tests should give full marks; the written answers await a grader);
- ``demo-blank``: the student version as released, untouched (it should score 0).

Real submissions get into ``submitted/`` with ``nbgrader collect`` (JupyterHub) or by
unpacking the students' files into the same layout (see README.md).
"""
from __future__ import annotations

import sys
from pathlib import Path

import nbformat

HERE = Path(__file__).resolve().parent
MARKERS = ("BEGIN SOLUTION", "END SOLUTION")


def _is_solution(cell) -> bool:
    return bool(cell.metadata.get("nbgrader", {}).get("solution", False))


def fill_solutions(release_nb, source_nb):
    """The released notebook with each solution cell's text taken from the source notebook.

    The solution markers are dropped, as a student's own code would not have them. Cells
    are matched by their nbgrader ``grade_id``.

    Examples
    --------
    >>> cell = nbformat.v4.new_code_cell
    >>> meta = {"nbgrader": {"solution": True, "grade_id": "a"}}
    >>> src = nbformat.v4.new_notebook(cells=[cell("### BEGIN SOLUTION\\nx = 1\\n"
    ...                                            "### END SOLUTION", metadata=meta)])
    >>> rel = nbformat.v4.new_notebook(cells=[cell("raise NotImplementedError()", metadata=meta)])
    >>> fill_solutions(rel, src).cells[0].source
    'x = 1'
    """
    answers = {c.metadata.nbgrader.grade_id: c.source for c in source_nb.cells if _is_solution(c)}
    filled = nbformat.from_dict(release_nb)  # a copy
    for cell in filled.cells:
        if _is_solution(cell):
            text = answers[cell.metadata.nbgrader.grade_id]
            cell.source = "\n".join(line for line in text.split("\n")
                                    if not any(m in line for m in MARKERS))
    return filled


def submit(course: Path, student: str, assignment: str, nb) -> Path:
    """Write ``nb`` as ``student``'s submission of ``assignment`` in the course folder."""
    path = Path(course) / "submitted" / student / assignment / f"{assignment}.ipynb"
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


def main(course: Path = HERE) -> int:
    released = sorted(p for p in (course / "release").glob("*") if p.is_dir())
    if not released:
        print(f"demo_submissions: no assignments in {course / 'release'}: run "
              "`make assignments` first.", file=sys.stderr)
        return 2
    for folder in released:
        name = folder.name
        release_nb = nbformat.read(folder / f"{name}.ipynb", as_version=4)
        source_nb = nbformat.read(course / "source" / name / f"{name}.ipynb", as_version=4)
        for student, nb in (("demo-solutions", fill_solutions(release_nb, source_nb)),
                            ("demo-blank", release_nb)):
            print("wrote", submit(course, student, name, nb).relative_to(course))
    return 0


if __name__ == "__main__":
    sys.exit(main())
