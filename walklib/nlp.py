"""CasADi nonlinear programs over a window of steps: built once per shape, solved many times.

A *window* is ``n`` consecutive steps starting from a known mid-stance speed.
Its decision variables are, for each step k, the push-off impulse ``P_k``, the
post-transition speed ``vplus_k`` and the mid-stance speed ``v_k`` that ends
the step. The step map of :mod:`walklib.stepmap` links them (multiple shooting).
Terrain angles, start and end speeds, the time budget and the walker's
``alpha`` are parameters, so one built problem serves every terrain and walker
of the same length.

The formulation never evaluates a square root or log of a negative number:
``vplus_k`` is bounded below by ``alpha + delta_k`` (the walker must rise past
the landing angle), ``v_k`` is bounded away from zero, the mid-stance relation
is imposed squared, and step times use ``asinh``.

Examples
--------
>>> from walklib.walker import Walker
>>> import numpy as np
>>> w = Walker()
>>> sol = solve(Window(n=3), np.zeros(3), w, v0=w.midstance_speed, v_end=w.midstance_speed,
...             time_budget=3 * w.step_time)
>>> np.allclose(sol.impulses, w.pushoff_impulse)
True
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import NamedTuple

import casadi as ca
import numpy as np

from . import stepmap
from .errors import PlanError

# Smallest mid-stance speed the optimizer may visit (sqrt(gL)); keeps 1/v finite.
MIN_MIDSTANCE_SPEED = 1e-3
# Margin by which the post-transition speed must exceed alpha + delta.
RISE_MARGIN = 1e-6
# Constraint tolerance used to accept a solution after re-simulating it.
FEASIBILITY_TOL = 1e-7

_SQP_OPTIONS = {
    "qpsol": "qrqp",
    "qpsol_options": {"print_iter": False, "print_header": False, "error_on_fail": False},
    "print_time": False, "print_header": False, "print_iteration": False, "print_status": False,
    "error_on_fail": False, "max_iter": 100, "tol_pr": 1e-10, "tol_du": 1e-9,
}
_IPOPT_OPTIONS = {"print_time": False, "error_on_fail": False,
                  "ipopt": {"print_level": 0, "sb": "yes", "max_iter": 500}}


@dataclass(frozen=True)
class Window:
    """The shape of one optimal-control problem.

    Parameters
    ----------
    n : int
        Number of steps (push-offs) optimized.
    objective : {"work", "timing"}
        "work": total push-off work. "timing": sum of squared step-time errors.
    end_speed : bool
        Require the last mid-stance speed to equal ``v_end``.
    total_time : bool
        Require the summed step times to equal ``time_budget``.
    """

    n: int
    objective: str = "work"
    end_speed: bool = True
    total_time: bool = True


#: Running count of solves, by method, for benchmarks (``walklib.nlp.SOLVES["sqpmethod"]``).
SOLVES = {"sqpmethod": 0, "ipopt": 0}


class Solution(NamedTuple):
    impulses: np.ndarray
    x: np.ndarray        # full primal solution, for warm starts
    status: str


class Formulation(NamedTuple):
    """The symbolic problem of one window shape (CasADi SX), before any solver is attached."""

    x: ca.SX      # decision variables [P_0..P_n-1, vplus_0.., v_0..]
    p: ca.SX      # parameters [delta_0..delta_n-1, v0, v_end, budget, alpha, T]
    f: ca.SX      # objective
    g: ca.SX      # equality constraints (all = 0)
    tau: ca.SX    # step times, mid-stance to mid-stance


def formulate(window: Window) -> Formulation:
    """The symbolic NLP of a window: variables, parameters, objective, constraints, step times.

    For each step k the constraints are the step map of :mod:`walklib.stepmap`
    (multiple shooting): ``vplus_k`` equals the post-transition speed reached from
    the previous mid-stance speed with push-off ``P_k`` (eq 1), and ``v_k**2``
    equals the mid-stance speed squared after rising from ``vplus_k``. Then,
    optionally, the last mid-stance speed equals ``v_end`` and the step times add
    up to ``budget``.

    Examples
    --------
    >>> form = formulate(Window(1))
    >>> form.x.size1(), form.p.size1(), form.g.size1()
    (3, 6, 4)
    >>> str(form.f)
    '(sq(P_0)/2)'
    """
    n = window.n
    P = ca.vertcat(*(ca.SX.sym(f"P_{k}") for k in range(n)))
    vplus = ca.vertcat(*(ca.SX.sym(f"vplus_{k}") for k in range(n)))
    v = ca.vertcat(*(ca.SX.sym(f"v_{k}") for k in range(n)))
    delta = ca.vertcat(*(ca.SX.sym(f"delta_{k}") for k in range(n)))
    v0, v_end, budget, alpha, T = (ca.SX.sym(s) for s in ("v0", "v_end", "budget", "alpha", "T"))
    g, tau = [], []
    v_start = v0
    for k in range(n):
        v_minus = stepmap.pre_transition_speed(v_start, delta[k], alpha)
        g.append(vplus[k] - stepmap.post_transition_speed(v_minus, P[k], alpha))
        g.append(v[k] ** 2 - stepmap.midstance_speed_squared(vplus[k], delta[k], alpha))
        tau.append(stepmap.fall_time(v_start, delta[k], alpha) + stepmap.rise_time(v[k], delta[k], alpha))
        v_start = v[k]
    tau = ca.vertcat(*tau)
    if window.end_speed:
        g.append(v[n - 1] - v_end)
    if window.total_time:
        g.append(ca.sum1(tau) - budget)
    if window.objective == "work":
        f = ca.sum1(stepmap.pushoff_work(P))
    elif window.objective == "timing":
        f = ca.sumsqr(tau - T)
    else:
        raise ValueError(f"unknown objective {window.objective!r}: use 'work' or 'timing'.")
    return Formulation(x=ca.vertcat(P, vplus, v), p=ca.vertcat(delta, v0, v_end, budget, alpha, T),
                       f=f, g=ca.vertcat(*g), tau=tau)


@functools.lru_cache(maxsize=None)
def build(window: Window, method: str = "sqpmethod"):
    """Build (once, then cached) the CasADi solver of a window shape.

    Examples
    --------
    >>> build(Window(4)) is build(Window(4))
    True
    """
    form = formulate(window)
    problem = {"x": form.x, "p": form.p, "f": form.f, "g": form.g}
    options = _SQP_OPTIONS if method == "sqpmethod" else _IPOPT_OPTIONS
    return ca.nlpsol(f"window{window.n}_{window.objective}_{method}", method, problem, options)


def lower_bounds(delta, walker) -> np.ndarray:
    """Lower bounds of the decision variables ``[P, vplus, v]`` (no upper bounds).

    ``P >= 0`` (push-off only pushes); ``vplus_k >= alpha + delta_k`` (plus a
    margin: the walker must rise past the landing angle to reach mid-stance);
    ``v_k >= MIN_MIDSTANCE_SPEED`` (keeps the step times finite).

    Examples
    --------
    >>> from walklib.walker import Walker
    >>> lower_bounds([0.0, 0.1], Walker()).round(6).tolist()
    [0.0, 0.0, 0.410001, 0.510001, 0.001, 0.001]
    """
    delta = np.asarray(delta, dtype=float)
    n = delta.size
    return np.concatenate([np.zeros(n), walker.alpha + delta + RISE_MARGIN, np.full(n, MIN_MIDSTANCE_SPEED)])


def parameters(delta, walker, v0: float, v_end: float, time_budget: float) -> np.ndarray:
    """The parameter vector ``[delta, v0, v_end, budget, alpha, T]`` of a window.

    Examples
    --------
    >>> from walklib.walker import Walker
    >>> parameters([0.0], Walker(), 0.44, 0.44, 1.665).round(3).tolist()
    [0.0, 0.44, 0.44, 1.665, 0.41, 1.665]
    """
    delta = np.asarray(delta, dtype=float)
    return np.concatenate([delta, [v0, v_end, time_budget, walker.alpha, walker.step_time]])


def initial_guess(n: int, walker) -> np.ndarray:
    """Nominal gait on every step: the default starting point."""
    return np.concatenate([np.full(n, walker.pushoff_impulse), np.full(n, walker.post_transition_speed),
                           np.full(n, walker.midstance_speed)])


def solve(window: Window, delta, walker, v0: float, v_end: float, time_budget: float,
          x0=None) -> Solution:
    """Solve one window: SQP (qrqp) first, IPOPT if SQP fails.

    Raises
    ------
    PlanError
        If neither solver converges; carries the last solver status and a hint.
    """
    n = window.n
    delta = np.asarray(delta, dtype=float)
    lbx = lower_bounds(delta, walker)
    x0 = initial_guess(n, walker) if x0 is None else np.asarray(x0, dtype=float)
    x0 = np.maximum(x0, lbx + 1e-9)
    p = parameters(delta, walker, v0, v_end, time_budget)
    status = ""
    for method in ("sqpmethod", "ipopt"):
        solver = build(window, method)
        result = solver(x0=x0, p=p, lbx=lbx, ubx=np.inf, lbg=0, ubg=0)
        SOLVES[method] += 1
        stats = solver.stats()
        status = str(stats.get("return_status", "unknown"))
        if stats.get("success", False):
            x = np.asarray(result["x"]).ravel()
            return Solution(impulses=x[:n].copy(), x=x, status=status)
    raise PlanError(
        f"the optimizer found no {window.objective}-optimal plan over {n} steps", status=status,
        hint="check that the terrain is walkable (smaller height changes), use a longer horizon, "
             "or a walker with a higher mid-stance speed")
