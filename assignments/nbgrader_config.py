"""nbgrader configuration of the course: run every nbgrader command from this folder.

It needs no edits to run from a clone: the course root is this folder, whatever its path,
and the gradebook (gradebook.db), the student versions (release/), the submissions
(submitted/), the graded copies (autograded/), the feedback (feedback/) and the exported
grades (grades.csv) are all made here and never committed (see .gitignore).
See README.md for the instructor's workflow.
"""
import os

c = get_config()  # noqa: F821  (defined by nbgrader when it loads this file)

HERE = os.path.dirname(os.path.abspath(__file__))

c.CourseDirectory.course_id = "walking-uneven-terrain"
c.CourseDirectory.root = HERE
c.CourseDirectory.db_url = "sqlite:///" + os.path.join(HERE, "gradebook.db")
# Where `nbgrader export` writes the gradebook: one row per student and assignment.
c.ExportApp.plugin_class = "nbgrader.plugins.export.CsvExportPlugin"
c.CsvExportPlugin.to = os.path.join(HERE, "grades.csv")
# A cell may plan a walk or load the human data: allow more than nbgrader's 30 s default.
c.Execute.timeout = 300
