"""Checks that fail with a message saying what is wrong and where to look.

Made for exercises and graded assignments (``assignments/`` runs them under
nbgrader): a failed check raises :class:`AssertionError` whose message names the
task, the quantity, the value found and the value expected (first line), a hint
about the likely mistake (``Hint:``) and the place to look (``Where to look:``),
instead of a bare ``assert``.

Wrap the checks of one task in :class:`task`. It also turns the errors of
unfinished or broken student code (``NotImplementedError`` left by nbgrader,
``NameError`` from a cell that was not run, any other exception) into the same
kind of message.

A part that builds on earlier parts runs its checks with :func:`fair`: when the grader has
registered correct versions of those earlier parts (:func:`reference`, in hidden tests), a
part that fails is checked again on them, so that one mistake costs its own points only.

Examples
--------
>>> with task("Part 1 (eq 1)", where="the cell under Part 1"):
...     close(0.5, 0.5, "v+ with no push-off")
>>> with task("Part 1 (eq 1)", where="the cell under Part 1"):
...     close(0.6, 0.5, "v+, no push-off", hint="only the collision acts")
Traceback (most recent call last):
...
walklib.checks.CheckFailed: Part 1 (eq 1): v+, no push-off is 0.6, expected 0.5 (to within 5e-10)
Hint: only the collision acts
Where to look: the cell under Part 1.
"""
from __future__ import annotations

import ast
import inspect
import sys
import textwrap
import types

import numpy as np

__all__ = ["task", "close", "true", "own_code", "reference", "fair", "CheckFailed"]


class CheckFailed(AssertionError):
    """A failed check. In IPython it is shown as its message alone, without a traceback."""


def _message_only(shell, etype, value, tb, tb_offset=None):
    """IPython's handler of :class:`CheckFailed`: the message alone, shown as the cell's error.

    IPython's ``run_code`` calls a custom handler and discards what it returns, so the
    handler shows the error itself (else a failed check shows nothing under the cell);
    ``showtraceback`` (``%tb``) shows what it returns.
    """
    stb = [f"{etype.__name__}: {value}"]
    if sys._getframe(2).f_code.co_name != "showtraceback":
        shell._showtraceback(etype, value, stb)
    return stb


def _show_messages_in_ipython() -> None:
    """Show :class:`CheckFailed` as its message only, in a running IPython (Jupyter) shell."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is not None and CheckFailed not in getattr(shell, "custom_exceptions", ()):
        shell.set_custom_exc((CheckFailed,), _message_only)


_show_messages_in_ipython()


def _fmt(x) -> str:
    return f"{float(x):.6g}"


class task:
    """Run the checks of one task; any failure becomes one AssertionError that says where to look.

    Use it as ``with task(name, where): ...``.

    Parameters
    ----------
    name : str
        The task, as the student sees it (``"Part 2 (eq 2)"``).
    where : str
        Where to look: the cell, the function, the equation.

    Raises
    ------
    CheckFailed
        (an ``AssertionError``) ``"<name>: <what went wrong>\\nWhere to look: <where>."``
        for a failed check, an unfinished solution (``NotImplementedError``), a name that
        is not defined (a cell not run) or any other exception of the checked code.
        The original traceback is dropped, and in Jupyter the message is all a student
        sees under the test cell.

    Examples
    --------
    >>> def unfinished():
    ...     raise NotImplementedError()
    >>> with task("Part 3", where="`stance_time`"):
    ...     unfinished()
    Traceback (most recent call last):
    ...
    walklib.checks.CheckFailed: Part 3 is not done yet: the code still raises NotImplementedError.
    Replace the line `raise NotImplementedError()` with your solution.
    Where to look: `stance_time`.
    """

    def __init__(self, name: str, where: str):
        self.name, self.where = name, where

    def __enter__(self) -> "task":
        return self

    def __exit__(self, kind, err, tb) -> bool:
        __tracebackhide__ = True  # noqa: F841  (IPython and pytest shorten tracebacks with it)
        if kind is None or not issubclass(kind, Exception):
            return False  # success, or KeyboardInterrupt and the like: let them through
        if issubclass(kind, NotImplementedError):
            message = (f"{self.name} is not done yet: the code still raises NotImplementedError."
                       "\nReplace the line `raise NotImplementedError()` with your solution.")
        elif issubclass(kind, NameError):
            message = (f"{self.name}: {err}.\nRun every cell above this one in order (Kernel > "
                       "Restart & Run All) and check that your solution cell defines it.")
        elif issubclass(kind, AssertionError):
            message = f"{self.name}: {err or 'an assert failed'}"
        else:  # the student's code failed: say how
            message = f"{self.name}: the code raised {kind.__name__}: {err}"
        raise CheckFailed(f"{message}\nWhere to look: {self.where}.") from None


def close(actual, expected, what: str, *, rtol: float = 1e-9, atol: float = 0.0,
          hint: str = "") -> None:
    """Check that ``actual`` equals ``expected`` to within ``atol + rtol * |expected|``.

    Works on numbers and arrays (compared element by element, same shape).

    Parameters
    ----------
    actual, expected : float or array_like
    what : str
        The quantity, for the message (``"the nominal step time (sqrt(L/g))"``).
    rtol, atol : float
        Relative and absolute tolerance.
    hint : str
        The likely mistake, added to the message.

    Raises
    ------
    AssertionError
        Saying which value (and for arrays which element) is off, by how much.

    Examples
    --------
    >>> close([1.0, 2.0], [1.0, 2.0], "speeds")
    >>> close([1.0, 2.5], [1.0, 2.0], "speeds", rtol=1e-3)
    Traceback (most recent call last):
    ...
    AssertionError: speeds[1] is 2.5, expected 2 (to within 0.002)
    >>> close(None, 1.0, "the speed")
    Traceback (most recent call last):
    ...
    AssertionError: the speed is None: does the code `return` its result?
    >>> close("fast", 1.0, "the speed")
    Traceback (most recent call last):
    ...
    AssertionError: the speed should be a number, got 'fast'
    """
    suffix = f"\nHint: {hint}" if hint else ""
    if actual is None or (isinstance(actual, (list, tuple)) and any(x is None for x in actual)):
        raise AssertionError(f"{what} is {actual!r}: does the code `return` its result?{suffix}")
    try:
        a = np.asarray(actual, dtype=float)
    except (TypeError, ValueError):
        raise AssertionError(f"{what} should be a number, got {actual!r}{suffix}") from None
    e = np.asarray(expected, dtype=float)
    if a.shape != e.shape:
        raise AssertionError(f"{what} should have shape {e.shape}, got shape {a.shape}{suffix}")
    tol = atol + rtol * np.abs(e)
    bad = ~(np.abs(a - e) <= tol)  # also catches NaN
    if np.any(bad):
        k = tuple(int(j) for j in np.argwhere(bad)[0])
        label = f"{what}[{', '.join(map(str, k))}]" if a.ndim else what
        raise AssertionError(f"{label} is {_fmt(a[k])}, expected {_fmt(e[k])} "
                             f"(to within {float(tol[k]):.2g}){suffix}")


def true(condition, what: str, *, hint: str = "") -> None:
    """Check a condition; ``what`` says, in words, what should hold.

    Examples
    --------
    >>> collision_work = -0.034
    >>> true(collision_work < 0, "the collision work should be negative")
    >>> true(-collision_work < 0, "the collision work should be negative",
    ...      hint="it dissipates energy")
    Traceback (most recent call last):
    ...
    AssertionError: the collision work should be negative
    Hint: it dissipates energy
    """
    if not bool(np.all(condition)):
        raise AssertionError(what + (f"\nHint: {hint}" if hint else ""))


# ---- own work: a part that asks students to write something must not delegate it ----------

def _origin(obj) -> str:
    """The dotted place an object comes from: ``"walklib.stepmap.step"``, ``"numpy"``."""
    if isinstance(obj, types.ModuleType):
        return obj.__name__
    if isinstance(obj, types.MethodType):
        return _origin(obj.__func__)
    if callable(obj) and hasattr(obj, "__qualname__"):
        return f"{getattr(obj, '__module__', None) or ''}.{obj.__qualname__}".lstrip(".")
    kind = type(obj)
    return f"{kind.__module__}.{kind.__qualname__}"


def _matches(obj, origin: str, patterns) -> bool:
    for p in patterns:
        if isinstance(p, str):
            if origin == p or origin.startswith(p + "."):
                return True
        elif obj is p:
            return True
    return False


def _is_students(obj, namespace: dict) -> bool:
    return isinstance(obj, types.FunctionType) and obj.__globals__ is namespace


def _chains(tree):
    """Every name the code reads, with its attribute chain (``np.linalg.norm``: np, linalg, norm).
    """
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and not isinstance(getattr(node, "_parent", None),
                                                              ast.Attribute):
            parts, inner = [], node
            while isinstance(inner, ast.Attribute):
                parts.insert(0, inner.attr)
                inner = inner.value
            if isinstance(inner, ast.Name):
                yield [inner.id] + parts
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
            yield [node.id]
        elif isinstance(node, ast.Import):
            for alias in node.names:
                yield ["import:" + alias.name]
        elif isinstance(node, ast.ImportFrom) and node.module:
            for alias in node.names:
                yield ["import:" + node.module + "." + alias.name]


def _parse(source: str):
    tree = ast.parse(textwrap.dedent(source))
    for node in ast.walk(tree):
        for child in ast.iter_child_nodes(node):
            child._parent = node
    return tree


def _local_names(code) -> set:
    """The local names of a function and of the functions and lambdas inside it."""
    names = set(code.co_varnames) | set(code.co_cellvars)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            names |= _local_names(const)
    return names


#: Names :func:`own_code` does not follow (set for the duration of one call): the student's
#: functions that other parts check, so that one mistake costs its own part only.
_TRUSTED: set = set()

#: Test cells start with one of these comments; what they assign is not the student's work.
TEST_CELL_MARKS = ("# Tests", "# Hidden tests")


def _cell_setting(name: str, history):
    """``(source, statements)``: the last notebook cell that sets ``name``, and its statements
    that touch it; ``("", [])`` when no cell does."""
    for source in reversed(list(history)):
        if source.lstrip().startswith(TEST_CELL_MARKS):
            continue
        try:
            tree = _parse(source)
        except SyntaxError:
            continue
        found = []
        for node in ast.walk(tree):
            if not isinstance(node, (ast.Assign, ast.AugAssign, ast.AnnAssign, ast.Expr,
                                     ast.For)):
                continue
            targets = node.targets if isinstance(node, ast.Assign) else [
                getattr(node, "target", None) or getattr(node, "value", None)]
            for t in targets:
                base = t
                while isinstance(base, (ast.Attribute, ast.Subscript, ast.Call)):
                    base = base.func if isinstance(base, ast.Call) else base.value
                if isinstance(base, ast.Name) and base.id == name:
                    found.append(node)
                elif isinstance(t, ast.Tuple) and any(
                        isinstance(e, ast.Name) and e.id == name for e in t.elts):
                    found.append(node)
        if any(not isinstance(n, ast.Expr) for n in found):
            return source, found
    return "", []


def _assignments(name: str, history) -> list:
    """The statements of the last notebook cell that sets ``name`` and that touch it."""
    return _cell_setting(name, history)[1]


def _uses(obj, label, namespace, history, forbid, allow, seen):
    """The first forbidden thing (its dotted name) that ``obj`` (a function or value) uses."""
    if id(obj) in seen:
        return None
    seen.add(id(obj))
    if isinstance(obj, types.FunctionType):
        try:
            trees = [_parse(inspect.getsource(obj))]
        except (OSError, TypeError, SyntaxError):  # no source: the names its bytecode reads
            trees, names = [], set(obj.__code__.co_names)
            return next((n for n in names if _matches(None, n, forbid)), None)
        scope = obj.__globals__
        local = _local_names(obj.__code__)
        extra = [c.cell_contents for c in (obj.__closure__ or ())] + list(obj.__defaults__ or ())
    else:
        trees, scope, extra, local = _assignments(label, history), namespace, [], set()
    for value in extra:
        hit = _check_object(value, "", namespace, history, forbid, allow, seen)
        if hit:
            return hit
    for tree in trees:
        for chain in _chains(tree):
            if chain[0].startswith("import:"):
                module = chain[0][len("import:"):]
                if _matches(None, module, forbid) and not _matches(None, module, allow):
                    return module
                continue
            if chain[0] not in scope or chain[0] in local or chain[0] in _TRUSTED or \
                    chain[0] == label and \
                    not isinstance(obj, types.FunctionType):
                continue
            current = scope[chain[0]]
            hit = _check_object(current, chain[0], namespace, history, forbid, allow, seen)
            if hit:
                return hit
            for attr in chain[1:]:  # follow modules and classes only: no property is run
                if not isinstance(current, (types.ModuleType, type)):
                    break
                current = getattr(current, attr, None)
                hit = _check_object(current, "", namespace, history, forbid, allow, seen)
                if hit:
                    return hit
    return None


def _check_object(obj, name, namespace, history, forbid, allow, seen):
    if obj is None:
        return None
    origin = _origin(obj)
    if _matches(obj, origin, forbid) and not _matches(obj, origin, allow):
        return origin
    if _is_students(obj, namespace):
        return _uses(obj, name, namespace, history, forbid, allow, seen)
    if name and name in namespace and not callable(obj) and not isinstance(obj, types.ModuleType):
        return _uses(obj, name, namespace, history, forbid, allow, seen)
    return None


def own_code(*names: str, forbid=("walklib",), allow=("walklib.checks",), trust=(),
             why: str = "") -> None:
    """Check that the student's ``names`` (functions or results) do not use what is forbidden.

    A function is read from its source, and every function of the notebook it calls too; a
    result (a variable) from the statements of the notebook cell that set it. Every name they
    read is looked up in the notebook: a forbidden module, function, class or object (by
    dotted prefix, such as ``"walklib"``, or as the object itself, such as ``np.corrcoef``)
    fails the check, however it was imported or renamed. Call it from a notebook cell (it reads
    the cell history ``In``); outside IPython only functions are checked.

    Parameters
    ----------
    *names : str
        Names in the caller's namespace: the student's functions or results.
    forbid : sequence of str or objects
        What they must not use.
    allow : sequence of str or objects
        Exceptions to ``forbid`` (``walklib.checks`` by default).
    trust : sequence of str
        The student's functions not to look into, because another part checks them: a
        delegating ``post_transition_speed`` then costs Part 1, not every part that calls it.
    why : str
        Why, for the message (what the part asks for).

    Raises
    ------
    CheckFailed
        ``"<name> uses <thing>: <why>"``.

    Examples
    --------
    >>> import numpy as np
    >>> def pearson(x, y):
    ...     return np.corrcoef(x, y)[0, 1]
    >>> own_code("pearson", forbid=[np.corrcoef], why="write the formula yourself")
    Traceback (most recent call last):
    ...
    walklib.checks.CheckFailed: `pearson` uses numpy.corrcoef: write the formula yourself
    """
    frame = sys._getframe(1)
    namespace = frame.f_globals
    history = namespace.get("In", [])[:-1]  # the cells run before this one
    for name in names:
        if name not in namespace:
            continue  # a cell not run: the other checks say so
        _TRUSTED.clear()
        _TRUSTED.update(trust)
        try:
            hit = _check_object(namespace[name], name, namespace, history, tuple(forbid),
                                tuple(allow), set())
        finally:
            _TRUSTED.clear()
        if hit:
            raise CheckFailed(f"`{name}` uses {hit}" + (f": {why}" if why else ""))


# ---- partial credit: a part that builds on earlier parts is checked on correct ones too ------

#: Where :func:`reference` keeps the correct versions, in the notebook's own namespace.
_REFERENCES = "__walklib_checks_references__"

#: Cells a grader stopped for time (``assignments/grading/kernel_guard.py`` lists them here):
#: :func:`fair` does not run them again.
TIMED_OUT = "__walklib_timed_out__"


def reference(**correct) -> None:
    """Register correct versions of students' functions and results, for :func:`fair`.

    Graders call it in hidden tests (students never see it). Later parts that use these names
    are then checked again on the correct versions when they fail, so that a mistake in an
    earlier part is not counted again in every part built on it. The versions are kept in
    the calling notebook's namespace.

    Parameters
    ----------
    **correct
        Name: the correct function or value (``step_map=reference_step_map, u_star=0.0342``).

    Examples
    --------
    >>> reference(double=lambda x: 2 * x)
    >>> sorted(globals()["__walklib_checks_references__"])
    ['double']
    """
    sys._getframe(1).f_globals.setdefault(_REFERENCES, {}).update(correct)


def _rerun(source: str, namespace: dict) -> None:
    """Run a notebook cell's ``source`` again in ``namespace``, quietly (no print, no figure)."""
    import contextlib
    import io

    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    tree = ast.parse(shell.transform_cell(source) if shell is not None else source)
    if shell is not None:  # as IPython runs a cell: with its AST transformers (a grading guard)
        tree = ast.fix_missing_locations(shell.transform_ast(tree))
    pyplot = sys.modules.get("matplotlib.pyplot")
    figures = set(pyplot.get_fignums()) if pyplot else set()
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            exec(compile(tree, "<your cell, run again>", "exec"), namespace)
    finally:
        for number in set(pyplot.get_fignums() if pyplot else ()) - figures:
            pyplot.close(number)


def _rerun_cells(cells: list, namespace: dict, history, extra: int = 5) -> None:
    """Run ``cells`` again in order; a name one of them lacks (an earlier cell that failed)
    is set first by running again the cell that sets it, up to ``extra`` such cells."""
    done = []
    for source in cells:
        for _ in range(extra + 1):
            try:
                _rerun(source, namespace)
                break
            except NameError as missing:
                before = _cell_setting(missing.name, history)[0]
                if (not before or before in done or before == source or len(done) >= extra
                        or before.strip() in namespace.get(TIMED_OUT, ())):
                    raise
                _rerun(before, namespace)
                done.append(before)


def fair(test, name: str, where: str, *, uses, own=()) -> None:
    """Run ``test()`` as :class:`task` ``(name, where)``; if it fails, rerun on correct parts.

    The second run replaces the names in ``uses`` (the earlier parts this part builds on) by
    the correct versions registered with :func:`reference`, and runs again the notebook cells
    that set the values in ``own`` (this part's results), so that they are computed from the
    correct earlier parts. If ``test()`` passes then, this part's own work is right: the
    check passes, with a note saying that the mistake is in an earlier part. Otherwise the
    second run's failure is raised. Either way the notebook's names are restored. Without
    registered versions (a student's own run) it is :class:`task` alone. A cell that a
    grader stopped for time (listed in the notebook's ``__walklib_timed_out__``) is not run
    again: the first failure stands.

    Parameters
    ----------
    test : callable
        The checks, a function of no arguments.
    name, where : str
        As for :class:`task`.
    uses : sequence of str
        The student's earlier functions and results that this part builds on.
    own : sequence of str
        This part's results, set by notebook cells (their cells run again; functions need
        not, since they look up ``uses`` when called).

    Raises
    ------
    CheckFailed
        As :class:`task`.

    Examples
    --------
    >>> reference(double=lambda x: 2 * x)   # the grader's: the correct earlier part
    >>> def double(x):                      # the student's earlier part: wrong
    ...     return x + 1
    >>> def quadruple(x):                   # the student's later part: right
    ...     return double(double(x))
    >>> fair(lambda: close(quadruple(1), 4, "quadruple(1)"), "Part 2", where="`quadruple`",
    ...      uses=("double",))
    Part 2: right with correct versions of double:
    the mistake is in an earlier part, so these points are kept.
    >>> double(1)                           # the student's own version is back
    2
    """
    __tracebackhide__ = True  # noqa: F841
    namespace = sys._getframe(1).f_globals
    try:
        with task(name, where):
            test()
        return
    except CheckFailed as failure:
        first = failure
    registered = namespace.get(_REFERENCES, {})
    swap = {k: registered[k] for k in uses if k in registered}
    if not swap:
        raise first
    history = namespace.get("In", [])[:-1]  # the cells run before this one
    cells = []
    for result in own:
        if not callable(namespace.get(result)):
            source = _cell_setting(result, history)[0]
            if source.strip() in namespace.get(TIMED_OUT, ()):
                raise first  # the grader stopped that cell for time: it is not run again
            if source and source not in cells:
                cells.append(source)
    cells.sort(key=lambda c: max(i for i, s in enumerate(history) if s == c))
    saved = dict(namespace)
    try:
        namespace.update(swap)
        with task(name, where):
            _rerun_cells(cells, namespace, history)
            namespace.update(swap)  # a cell run again may have set them back
            test()
    finally:
        for key in [k for k in namespace if k not in saved]:
            del namespace[key]
        namespace.update(saved)
    print(f"{name}: right with correct versions of {', '.join(swap)}:\n"
          "the mistake is in an earlier part, so these points are kept.")
