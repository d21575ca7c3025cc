"""Exceptions raised by walklib."""
from __future__ import annotations


class PlanError(RuntimeError):
    """A plan could not be found.

    Attributes
    ----------
    status : str
        The solver's return status (or a short reason when no solver ran).
    hint : str
        What to try instead.
    footfall : int or None
        The paper's step index i of the footfall where the walk fails (it falls back, or the
        step is too short), when it is known; else None.

    Examples
    --------
    >>> e = PlanError("no plan", status="Infeasible_Problem_Detected", hint="lower the heights")
    >>> print(e)
    no plan (status: Infeasible_Problem_Detected). Try: lower the heights
    >>> print(e.footfall)
    None
    """

    def __init__(self, message: str, status: str = "", hint: str = "",
                 footfall: int | None = None):
        self.message, self.status, self.hint = message, status, hint
        self.footfall = footfall
        text = message
        if status:
            text += f" (status: {status})"
        if hint:
            text += f". Try: {hint}"
        super().__init__(text)
