"""CasADi nonlinear programs over a window of steps: built once per shape, solved many times.

A *window* is ``n`` consecutive steps starting from a known mid-stance speed.
Its decision variables are, for each step k, the push-off impulse ``P_k``, the
post-transition speed ``vplus_k`` and the mid-stance speed ``v_k`` that ends
the step. The step map of :mod:`walklib.stepmap` links them (multiple shooting).
Terrain angles, start and end speeds, the time budget and the walker's
``alpha`` are parameters, so one built problem serves every terrain and walker
of the same length and the same *model* (:attr:`walklib.Walker.model`: the
pendulum, and whether the step length is fixed). The step map's expressions
come from :mod:`walklib.stepmap` with the walker's pendulum.

With a speed-dependent step length (:mod:`walklib.steplength`) each step's
``alpha_k`` is an expression of the mid-stance speed that starts it, and its
landing angle of the height change; the parameters are then the height changes,
and the walker's nominal mid-stance speed and exponent join ``alpha``.

The formulation never evaluates a square root or log of a negative number:
``vplus_k`` is bounded below by the speed needed to rise past the landing angle
(a bound for a fixed step length, an inequality constraint when ``alpha_k``
varies), ``v_k`` is bounded away from zero (and, for a varying step length,
kept where every step's geometry exists, :func:`walklib.steplength.speed_range`),
the mid-stance relation is imposed squared, and step times use ``asinh`` or the
elliptic integral of :mod:`walklib.pendulum`.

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

from . import steplength, stepmap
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


#: The paper's model: linearized pendulum, fixed step length (see :attr:`walklib.Walker.model`).
PAPER_MODEL = ("linear", True)


@functools.lru_cache(maxsize=None)
def build(window: Window, method: str = "sqpmethod", model: tuple = PAPER_MODEL):
    """Build (once, then cached) the CasADi solver of a window shape and walker model.

    Parameters
    ----------
    window : Window
    method : {"sqpmethod", "ipopt"}
    model : tuple
        ``(pendulum, fixed_step_length)``, a :attr:`walklib.Walker.model`.
        Parameters ``p``: for a fixed step length ``(delta_1..n, v0, v_end, budget,
        alpha, T)``; for a varying one ``(db_1..n, v0, v_end, budget, alpha, T, V,
        beta)`` with the height changes ``db`` in place of the landing angles.

    Examples
    --------
    >>> build(Window(4)) is build(Window(4))
    True
    >>> build(Window(4), model=("nonlinear", True)) is build(Window(4))
    False
    """
    n = window.n
    pendulum, fixed = model
    stepmap.check_pendulum(pendulum)
    P, vplus, v = ca.SX.sym("P", n), ca.SX.sym("vplus", n), ca.SX.sym("v", n)
    ground, v0, v_end, budget, alpha, T = (ca.SX.sym(s, k) for s, k in (
        ("delta" if fixed else "db", n), ("v0", 1), ("v_end", 1), ("budget", 1), ("alpha", 1),
        ("T", 1)))
    V, beta = ca.SX.sym("V"), ca.SX.sym("beta")
    g, tau, rise = [], [], []
    v_start = v0
    for k in range(n):
        if fixed:
            a, d = alpha, ground[k]
        else:  # this step's length follows the mid-stance speed that starts it
            a = steplength.step_alpha(v_start, alpha, V, beta)
            d = steplength.landing_angle(ground[k], a)
            rise.append(vplus[k] - stepmap.rise_threshold(d, a, pendulum))
        v_minus = stepmap.pre_transition_speed(v_start, d, a, pendulum)
        g.append(vplus[k] - stepmap.post_transition_speed(v_minus, P[k], a))
        g.append(v[k] ** 2 - stepmap.midstance_speed_squared(vplus[k], d, a, pendulum))
        tau.append(stepmap.fall_time(v_start, d, a, pendulum)
                   + stepmap.rise_time(v[k], d, a, pendulum))
        v_start = v[k]
    tau = ca.vertcat(*tau)
    if window.end_speed:
        g.append(v[n - 1] - v_end)
    if window.total_time:
        g.append(ca.sum1(tau) - budget)
    g.extend(rise)  # inequalities (>= RISE_MARGIN) last
    if window.objective == "work":
        f = ca.sum1(stepmap.pushoff_work(P))
    elif window.objective == "timing":
        f = ca.sumsqr(tau - T)
    else:
        raise ValueError(f"unknown objective {window.objective!r}: use 'work' or 'timing'.")
    params = [ground, v0, v_end, budget, alpha, T] + ([] if fixed else [V, beta])
    problem = {"x": ca.vertcat(P, vplus, v), "p": ca.vertcat(*params), "f": f, "g": ca.vertcat(*g)}
    options = _SQP_OPTIONS if method == "sqpmethod" else _IPOPT_OPTIONS
    name = f"window{n}_{window.objective}_{method}"
    if model != PAPER_MODEL:
        name += f"_{pendulum}_{'fixed' if fixed else 'varying'}"
    return ca.nlpsol(name, method, problem, options)


def initial_guess(n: int, walker) -> np.ndarray:
    """Nominal gait on every step: the default starting point."""
    return np.concatenate([np.full(n, walker.pushoff_impulse), np.full(n, walker.post_transition_speed),
                           np.full(n, walker.midstance_speed)])


def bounds(window: Window, delta, walker) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Variable and constraint bounds ``(lbx, ubx, lbg, ubg)`` of a window for a walker.

    ``delta`` are the landing angles at the walker's nominal step length
    (:meth:`walklib.Terrain.deltas`).

    Examples
    --------
    >>> from walklib.walker import Walker
    >>> lbx, ubx, lbg, ubg = bounds(Window(2), [0.0, 0.1], Walker())
    >>> [round(float(x), 6) for x in lbx[2:4]], len(lbg)
    ([0.410001, 0.510001], 6)
    """
    n = window.n
    delta = np.asarray(delta, dtype=float)
    n_eq = 2 * n + int(window.end_speed) + int(window.total_time)
    if walker.fixed_step_length:
        rise = stepmap.rise_threshold(delta, walker.alpha, walker.pendulum) + RISE_MARGIN
        lbx = np.concatenate([np.zeros(n), rise, np.full(n, MIN_MIDSTANCE_SPEED)])
        return lbx, np.full(3 * n, np.inf), np.zeros(n_eq), np.zeros(n_eq)
    # v_k starts step k + 1: keep it where that step's geometry exists.
    changes = _height_changes(delta, walker)
    ranges = [steplength.speed_range(db, walker.alpha, walker.midstance_speed,
                                     walker.step_length_exponent) for db in changes]
    low = [max(MIN_MIDSTANCE_SPEED, r[0]) for r in ranges[1:]] + [MIN_MIDSTANCE_SPEED]
    high = min(r[1] for r in ranges)
    lbx = np.concatenate([np.zeros(n), np.zeros(n), low])
    ubx = np.concatenate([np.full(2 * n, np.inf), np.full(n, high)])
    lbg = np.concatenate([np.zeros(n_eq), np.full(n, RISE_MARGIN)])
    ubg = np.concatenate([np.zeros(n_eq), np.full(n, np.inf)])
    return lbx, ubx, lbg, ubg


def _height_changes(delta, walker) -> np.ndarray:
    """Height changes (L) from landing angles at the nominal step length: eq 2 inverted."""
    return walker.step_length * np.sin(np.asarray(delta, dtype=float))


def parameters(window: Window, delta, walker, v0: float, v_end: float,
               time_budget: float) -> np.ndarray:
    """The parameter vector ``p`` of :func:`build`'s problem for a walker (see its layout there).

    Examples
    --------
    >>> from walklib.walker import Walker
    >>> parameters(Window(1), [0.0], Walker(), 0.44, 0.44, 1.7).tolist()[:4]
    [0.0, 0.44, 0.44, 1.7]
    """
    common = [v0, v_end, time_budget, walker.alpha, walker.step_time]
    if walker.fixed_step_length:
        return np.concatenate([np.asarray(delta, dtype=float), common])
    return np.concatenate([_height_changes(delta, walker), common,
                           [walker.midstance_speed, walker.step_length_exponent]])


def solve(window: Window, delta, walker, v0: float, v_end: float, time_budget: float,
          x0=None) -> Solution:
    """Solve one window: SQP (qrqp) first, IPOPT if SQP fails.

    ``delta`` are the landing angles at the walker's nominal step length
    (:meth:`walklib.Terrain.deltas`); with a speed-dependent step length they stand
    for the height changes ``S sin(delta)``, and each step's own angle is computed
    from its speed.

    Raises
    ------
    PlanError
        If neither solver converges; carries the last solver status and a hint.
        With a speed-dependent step length, also if the start speed ``v0`` makes the
        first step too short for its height change.
    """
    n = window.n
    lbx, ubx, lbg, ubg = bounds(window, delta, walker)
    if not walker.fixed_step_length:
        first = _height_changes(delta, walker)[0]
        low, high = steplength.speed_range(first, walker.alpha, walker.midstance_speed,
                                           walker.step_length_exponent, margin=0.0)
        if not low < v0 < high:
            raise PlanError(f"at mid-stance speed {v0:.3f} the first step's length cannot take "
                            f"its height change of {first:+.3f} L", status="step too short",
                            hint="a larger start speed or smaller height changes")
    x0 = initial_guess(n, walker) if x0 is None else np.asarray(x0, dtype=float)
    x0 = np.minimum(np.maximum(x0, lbx + 1e-9), ubx - 1e-9)
    p = parameters(window, delta, walker, v0, v_end, time_budget)
    status = ""
    for method in ("sqpmethod", "ipopt"):
        solver = build(window, method, walker.model)
        result = solver(x0=x0, p=p, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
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
