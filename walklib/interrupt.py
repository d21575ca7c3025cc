"""Ctrl-C during a CasADi solve: turn CasADi's report of it back into ``KeyboardInterrupt``.

While a solver runs, CasADi checks for Ctrl-C (SIGINT) between iterations and stops: SQP
raises a ``RuntimeError`` whose message names ``KeyboardInterrupt``, IPOPT returns a failure
status. walklib turns both back into ``KeyboardInterrupt``, so that Ctrl-C stops a long plan
or sweep within one solver iteration in Python as anywhere else, and the ``walklib`` command
exits with
:data:`EXIT_INTERRUPTED` after printing ``walklib: interrupted``.

Examples
--------
>>> try:
...     with casadi_interrupts():
...         raise RuntimeError("Function::call for 'solver' [Sqpmethod]: KeyboardInterrupt")
... except KeyboardInterrupt:
...     print("stopped by Ctrl-C")
stopped by Ctrl-C
"""
from __future__ import annotations

import _signal
import contextlib
import signal
import threading

#: Exit status of the ``walklib`` command after Ctrl-C (128 + SIGINT, the shell convention).
EXIT_INTERRUPTED = 130
_SIGINT = int(signal.SIGINT)


def is_interrupt(error: BaseException) -> bool:
    """Whether ``error`` is CasADi reporting a Ctrl-C during one of its calls.

    Examples
    --------
    >>> is_interrupt(RuntimeError(".../function.cpp:514:\\nKeyboardInterrupt"))
    True
    >>> is_interrupt(ValueError("x"))
    False
    """
    return isinstance(error, RuntimeError) and "KeyboardInterrupt" in str(error)


@contextlib.contextmanager
def casadi_interrupts():
    """Context for CasADi calls: a Ctrl-C that CasADi caught comes out as ``KeyboardInterrupt``.

    SQP reports the interrupt as a ``RuntimeError``; IPOPT swallows it and returns a failure
    status. So in the main thread, while Python's default SIGINT handler is in place, the
    handler is wrapped for the duration of the call to remember that it ran.
    """
    seen = []
    previous = None
    # _signal: the C functions behind the signal module (signal.signal adds a slow enum lookup).
    if threading.current_thread() is threading.main_thread() and \
            _signal.getsignal(_SIGINT) is signal.default_int_handler:
        def remember(signum, frame):
            seen.append(signum)
            signal.default_int_handler(signum, frame)  # raises KeyboardInterrupt, as always
        previous = _signal.signal(_SIGINT, remember)
    try:
        yield
    except Exception as error:
        # A Ctrl-C seen during the call explains whatever error came out of it: CasADi's
        # RuntimeError, or e.g. a SystemError when the signal lands while CasADi hands a matrix
        # to NumPy (DM.__array__ "returned a result with an exception set").
        if seen or is_interrupt(error):
            raise KeyboardInterrupt from None
        raise
    finally:
        if previous is not None:
            _signal.signal(_SIGINT, previous)
    if seen:  # CasADi caught the KeyboardInterrupt and returned normally (IPOPT)
        raise KeyboardInterrupt
