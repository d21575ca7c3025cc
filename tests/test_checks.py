"""walklib.checks: every failure is one AssertionError saying what is wrong and where to look."""
import re

import numpy as np
import pytest

from walklib import checks

WHERE = "\nWhere to look: `f` in Part 1."


def _fails(block) -> str:
    with pytest.raises(AssertionError) as info:
        with checks.task("Part 1", where="`f` in Part 1"):
            block()
    assert info.value.__cause__ is None and info.value.__suppress_context__  # no chained traceback
    return str(info.value)


def test_passing_checks_return_none_so_nbgrader_gives_full_points():
    # nbgrader reads a number left as a test cell's result as partial credit: return nothing.
    with checks.task("Part 1", where="here"):
        assert checks.close([1.0, 2.0], np.array([1.0, 2.0]), "speeds") is None
        assert checks.close(0.1 + 0.2, 0.3, "a sum") is None
        assert checks.true(True, "always") is None


def test_unfinished_code_says_to_replace_the_stub():
    def stub():
        raise NotImplementedError()
    assert _fails(stub) == ("Part 1 is not done yet: the code still raises NotImplementedError.\n"
                            "Replace the line `raise NotImplementedError()` with your solution."
                            + WHERE)


def test_a_cell_not_run_says_which_name_is_missing():
    def missing():
        return v_star  # noqa: F821
    message = _fails(missing)
    assert message.startswith("Part 1: name 'v_star' is not defined.\nRun every cell above")
    assert message.endswith(WHERE)


def test_other_errors_name_the_exception():
    message = _fails(lambda: 1 / 0)
    assert message == "Part 1: the code raised ZeroDivisionError: division by zero" + WHERE


def test_failed_values_say_which_element_and_by_how_much():
    message = _fails(lambda: checks.close([0.0, 0.5], [0.0, 0.4], "speeds", rtol=0.1,
                                          hint="check eq 1"))
    assert message == ("Part 1: speeds[1] is 0.5, expected 0.4 (to within 0.04)\n"
                       "Hint: check eq 1" + WHERE)


@pytest.mark.parametrize("actual, problem", [
    (float("nan"), "x is nan, expected 1"),
    ([1.0, 1.0], "x should have shape (), got shape (2,)"),
    (None, "x is None: does the code `return` its result?"),
    ((0.1, None), "x is (0.1, None): does the code `return` its result?"),
    ("fast", "x should be a number, got 'fast'"),
])
def test_bad_values_are_named(actual, problem):
    with pytest.raises(AssertionError, match="^" + re.escape(problem)):
        checks.close(actual, 1.0, "x")


def test_a_false_condition_gives_its_words_and_hint():
    with pytest.raises(AssertionError) as info:
        checks.true(np.array([True, False]), "all speeds should be positive", hint="look at v-")
    assert str(info.value) == "all speeds should be positive\nHint: look at v-"
