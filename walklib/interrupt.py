"""Ctrl-C during a CasADi solve: turn CasADi's report of it back into ``KeyboardInterrupt``.

While a solver runs, CasADi checks for Ctrl-C (SIGINT) between iterations, stops, and
raises a ``RuntimeError`` whose message names ``KeyboardInterrupt``. walklib re-raises it
as ``KeyboardInterrupt``, so that Ctrl-C stops a long plan or sweep within one solver
iteration in Python as anywhere else, and the ``walklib`` command exits with
:data:`EXIT_INTERRUPTED` after printing ``walklib: interrupted``.

Examples
--------
>>> try:
...     with casadi_interrupts():
...         raise RuntimeError("Error in Function::call for 'solver' [Sqpmethod]: KeyboardInterrupt")
... except KeyboardInterrupt:
...     print("stopped by Ctrl-C")
stopped by Ctrl-C
"""
from __future__ import annotations

import contextlib

#: Exit status of the ``walklib`` command after Ctrl-C (128 + SIGINT, the shell convention).
EXIT_INTERRUPTED = 130


def is_interrupt(error: BaseException) -> bool:
    """Whether ``error`` is CasADi reporting a Ctrl-C during one of its calls.

    Examples
    --------
    >>> is_interrupt(RuntimeError(".../function.cpp:514:\\nKeyboardInterrupt")), is_interrupt(ValueError("x"))
    (True, False)
    """
    return isinstance(error, RuntimeError) and "KeyboardInterrupt" in str(error)


@contextlib.contextmanager
def casadi_interrupts():
    """Context for CasADi calls: a Ctrl-C that CasADi caught comes out as ``KeyboardInterrupt``."""
    try:
        yield
    except RuntimeError as error:
        if is_interrupt(error):
            raise KeyboardInterrupt from None
        raise
