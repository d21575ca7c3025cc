"""CasADi nonlinear programs over a window of steps: built once per shape, solved many times.

A *window* is ``n`` consecutive steps starting from a known mid-stance speed.
Its decision variables are, for each step k, the push-off impulse ``P_k``, the
post-transition speed ``vplus_k`` and the mid-stance speed ``v_k`` that ends
the step. The step map of :mod:`walklib.stepmap` links them (multiple shooting).
Terrain angles, start and end speeds, the time budget and the walker's
``alpha`` are parameters, so one built problem serves every terrain and walker
of the same length.

Short windows (up to :data:`SQP_MAX_STEPS` steps, e.g. every terrain of the paper) are one SX
expression graph solved by SQP (qrqp), with IPOPT as fallback; longer windows are solved by IPOPT
(MUMPS, a sparse solver that is linear on this banded problem) on a formulation that maps one
chunk of steps over the window, so that building it is linear in the number of steps too.
Solvers are cached in a bounded cache and every CasADi call holds one lock
(:mod:`walklib.solvercache`), so :func:`solve` may be called from any thread.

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

from dataclasses import dataclass
from typing import NamedTuple

import casadi as ca
import numpy as np

from . import stepmap, validation
from .errors import PlanError
from .interrupt import casadi_interrupts
from .solvercache import CASADI_LOCK, SolverCache

# Smallest mid-stance speed the optimizer may visit (sqrt(gL)); keeps 1/v finite.
MIN_MIDSTANCE_SPEED = 1e-3
# Margin by which the post-transition speed must exceed alpha + delta.
RISE_MARGIN = 1e-6
# Constraint tolerance used to accept a solution after re-simulating it.
FEASIBILITY_TOL = 1e-7
#: Longest window solved by SQP (qrqp). The SQP's QP solves grow superlinearly with the number of
#: steps (0.5 ms at 28 steps, 0.15 s at 400, 2.5 s at 500), IPOPT's sparse (MUMPS) solves linearly
#: but with a larger constant (2 ms at 28 steps); longer windows go to IPOPT on a mapped
#: formulation whose build time is linear too. Crossover measured in benchmarks/bench_scaling.py.
SQP_MAX_STEPS = 128
#: Steps per chunk of the mapped formulation (fewer, larger calls: less overhead per step).
CHUNK_STEPS = 16

# Quiet solvers: no banners, no per-iteration lines, and no CasADi WARNING lines on stderr for
# evaluations that hit a NaN or Inf on the way (the status says whether the solve succeeded).
# The parametric multipliers (lam_p) are not used, and computing them only adds warnings.
_QUIET = {"print_time": False, "error_on_fail": False, "show_eval_warnings": False,
          "calc_lam_p": False}
_SQP_OPTIONS = {
    **_QUIET, "qpsol": "qrqp",
    "qpsol_options": {"print_iter": False, "print_header": False, "error_on_fail": False},
    "print_header": False, "print_iteration": False, "print_status": False,
    "max_iter": 100, "tol_pr": 1e-10, "tol_du": 1e-9,
}
_IPOPT_OPTIONS = {**_QUIET, "ipopt": {"print_level": 0, "sb": "yes", "max_iter": 500}}
# Long windows: the adaptive barrier update takes about half the iterations of the monotone one
# on long terrains (7 instead of 16 on 10,000 steps), measured in benchmarks/bench_scaling.py.
_IPOPT_MAPPED_OPTIONS = {**_QUIET, "ipopt": {**_IPOPT_OPTIONS["ipopt"], "mu_strategy": "adaptive"}}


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

    def __post_init__(self):
        n = validation.whole(self.n, "window length n", minimum=1, what="steps")
        object.__setattr__(self, "n", n)
        if self.objective not in ("work", "timing"):
            raise ValueError(f"unknown objective {self.objective!r}: use 'work' or 'timing'.")


#: Running count of solves, by method, for benchmarks (``walklib.nlp.SOLVES["sqpmethod"]``).
SOLVES = {"sqpmethod": 0, "ipopt": 0}

#: The built solvers, bounded (see :mod:`walklib.solvercache` for the bounds and the lock).
CACHE = SolverCache()


class Solution(NamedTuple):
    impulses: np.ndarray
    x: np.ndarray        # full primal solution, for warm starts
    status: str


def methods(n: int) -> tuple:
    """The solvers tried, in order, on a window of ``n`` steps.

    Examples
    --------
    >>> methods(28), methods(1000)
    (('sqpmethod', 'ipopt'), ('ipopt',))
    """
    return ("sqpmethod", "ipopt") if n <= SQP_MAX_STEPS else ("ipopt",)


def build(window: Window, method: str = "sqpmethod", mapped: bool | None = None):
    """Build (once, then cached) the CasADi solver of a window shape.

    Parameters
    ----------
    window : Window
    method : {"sqpmethod", "ipopt"}
    mapped : bool, optional
        Formulate the steps as one CasADi function mapped over the window (MX), whose
        build time grows linearly with the number of steps, instead of one expression graph
        (SX), which evaluates faster but builds superlinearly. Default: mapped for IPOPT
        windows longer than :data:`SQP_MAX_STEPS`.

    The solver is shared: call it only from one thread, or while holding
    :data:`walklib.solvercache.CASADI_LOCK` (:func:`solve` does).
    ``build.cache_info()`` and ``build.cache_clear()`` inspect and empty the cache.

    Examples
    --------
    >>> build(Window(4)) is build(Window(4))
    True
    """
    if method not in SOLVES:
        raise ValueError(f"unknown method {method!r}: use 'sqpmethod' or 'ipopt'.")
    if mapped is None:
        mapped = _is_mapped(window, method)
    return CACHE.get((window, method, bool(mapped)), window.n,
                     lambda: new_solver(window, method, mapped))


build.cache_info = CACHE.info
build.cache_clear = CACHE.clear


def _step_residuals(v_start, impulse, vplus, v, delta, alpha):
    """One step's two shooting constraints and its time, from :mod:`walklib.stepmap`'s formulas.

    Elementwise: the same code serves one step (scalars, mapped formulation) and every step of
    a window at once (vectors). The mid-stance relation is imposed squared, so no square root
    of a negative number is ever taken.
    """
    v_minus = stepmap.pre_transition_speed(v_start, delta, alpha)
    g_post = vplus - stepmap.post_transition_speed(v_minus, impulse, alpha)
    g_mid = v ** 2 - stepmap.midstance_speed_squared(vplus, delta, alpha)
    tau = stepmap.fall_time(v_start, delta, alpha) + stepmap.rise_time(v, delta, alpha)
    return g_post, g_mid, tau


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
    up to ``budget``. This is the one expression graph (SX) that SQP solves on short
    windows; long windows map the same step constraints chunk by chunk
    (:func:`_mapped_problem`).

    Examples
    --------
    >>> form = formulate(Window(2))
    >>> form.x.size1(), form.p.size1(), form.g.size1()
    (6, 7, 6)
    >>> str(form.f)        # total push-off work, P**2/2 per step
    '@1=2, ((sq(P_0)/@1)+(sq(P_1)/@1))'
    """
    n = window.n
    P, vplus, v, delta = (ca.SX.sym(s, n) for s in ("P", "vplus", "v", "delta"))
    v0, v_end, budget, alpha, T = (ca.SX.sym(s) for s in ("v0", "v_end", "budget", "alpha", "T"))
    v_start = ca.vertcat(v0, v[:n - 1]) if n > 1 else v0  # v[:0] would be 1x0, not empty
    g_post, g_mid, tau = _step_residuals(v_start, P, vplus, v, delta, alpha)
    g = [ca.vec(ca.horzcat(g_post, g_mid).T)]  # step by step: g_post_0, g_mid_0, g_post_1, ...
    if window.end_speed:
        g.append(v[n - 1] - v_end)
    if window.total_time:
        g.append(ca.sum1(tau) - budget)
    f = ca.sum1(stepmap.pushoff_work(P)) if window.objective == "work" else ca.sumsqr(tau - T)
    return Formulation(x=ca.vertcat(P, vplus, v), p=ca.vertcat(delta, v0, v_end, budget, alpha, T),
                       f=f, g=ca.vertcat(*g), tau=tau)


def _problem(window: Window, mapped: bool) -> dict:
    """The NLP of a window: x = (P, vplus, v), p = (delta, v0, v_end, budget, alpha, T).

    SX (short windows): :func:`formulate`, the variables in blocks (all P, then all vplus,
    then all v). Mapped (long windows): :func:`_mapped_problem`, the variables step by step;
    :func:`solve` converts between the two orders.
    """
    if mapped:
        return _mapped_problem(window)
    form = formulate(window)
    return {"x": form.x, "p": form.p, "f": form.f, "g": form.g}


def _chunk(steps: int, objective: str) -> ca.Function:
    """``steps`` consecutive steps as one SX function: the unit that the mapped formulation maps.

    Inputs: the mid-stance speed before the chunk, the chunk's variables step by step
    (P, vplus, v of each step), its landing angles, alpha and T. Outputs: the shooting
    constraints step by step, the chunk's summed step time, and its cost (total push-off
    work, or summed squared step-time errors).
    """
    v_prev, alpha, T = ca.SX.sym("v_prev"), ca.SX.sym("alpha"), ca.SX.sym("T")
    x, delta = ca.SX.sym("x", 3 * steps), ca.SX.sym("delta", steps)
    P, vplus, v = x[0::3], x[1::3], x[2::3]
    v_start = ca.vertcat(v_prev, v[:steps - 1]) if steps > 1 else v_prev
    g_post, g_mid, tau = _step_residuals(v_start, P, vplus, v, delta, alpha)
    cost = ca.sum1(stepmap.pushoff_work(P)) if objective == "work" else ca.sumsqr(tau - T)
    return ca.Function(f"chunk{steps}", [v_prev, x, delta, alpha, T],
                       [ca.vec(ca.horzcat(g_post, g_mid).T), ca.sum1(tau), cost])


def _mapped_problem(window: Window) -> dict:
    """The window as chunks of :data:`CHUNK_STEPS` steps, one SX function mapped over them (MX).

    Build time grows linearly with the number of steps (CasADi differentiates one chunk, not
    the whole window), and the variables go step by step (P_0, vplus_0, v_0, P_1, ...), which
    keeps IPOPT's sparse factorizations narrow.
    """
    n = window.n
    q, r = divmod(n, CHUNK_STEPS)
    x, delta = ca.MX.sym("x", 3 * n), ca.MX.sym("delta", n)
    v0, v_end, budget, alpha, T = (ca.MX.sym(s) for s in ("v0", "v_end", "budget", "alpha", "T"))
    g, tau, cost, v_prev = [], [], [], v0
    if q:
        X = ca.reshape(x[:3 * CHUNK_STEPS * q], 3 * CHUNK_STEPS, q)   # one column per chunk
        D = ca.reshape(delta[:CHUNK_STEPS * q], CHUNK_STEPS, q)
        v_last = X[3 * CHUNK_STEPS - 1, :]                             # each chunk's last speed
        starts = ca.horzcat(v0, v_last[:, :q - 1]) if q > 1 else v0
        G, tau_q, cost_q = _chunk(CHUNK_STEPS, window.objective).map(q)(starts, X, D, alpha, T)
        g, tau, cost, v_prev = [ca.vec(G)], [ca.sum2(tau_q)], [ca.sum2(cost_q)], v_last[q - 1]
    if r:
        G, tau_r, cost_r = _chunk(r, window.objective)(v_prev, x[3 * CHUNK_STEPS * q:],
                                                        delta[CHUNK_STEPS * q:], alpha, T)
        g, tau, cost = g + [G], tau + [tau_r], cost + [cost_r]
    if window.end_speed:
        g.append(x[3 * n - 1] - v_end)
    if window.total_time:
        g.append(sum(tau[1:], tau[0]) - budget)
    return {"x": x, "p": ca.vertcat(delta, v0, v_end, budget, alpha, T),
            "f": sum(cost[1:], cost[0]), "g": ca.vertcat(*g)}


def _is_mapped(window: Window, method: str) -> bool:
    return method == "ipopt" and window.n > SQP_MAX_STEPS


def new_solver(window: Window, method: str = "sqpmethod", mapped: bool | None = None):
    """A freshly built solver of a window shape, bypassing the cache of :func:`build`.

    For timing a build, or for a solver of one's own; :func:`build` returns the cached one.

    Examples
    --------
    >>> new_solver(Window(4)) is not new_solver(Window(4))
    True
    """
    if method not in SOLVES:
        raise ValueError(f"unknown method {method!r}: use 'sqpmethod' or 'ipopt'.")
    mapped = _is_mapped(window, method) if mapped is None else bool(mapped)
    with CASADI_LOCK:
        options = (_SQP_OPTIONS if method == "sqpmethod" else
                   _IPOPT_MAPPED_OPTIONS if mapped else _IPOPT_OPTIONS)
        name = f"window{window.n}_{window.objective}_{method}" + ("_mapped" if mapped else "")
        return ca.nlpsol(name, method, _problem(window, mapped), options)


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
    return np.concatenate([np.zeros(n), walker.alpha + delta + RISE_MARGIN,
                           np.full(n, MIN_MIDSTANCE_SPEED)])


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


def _same(x, n):
    return x


def _step_by_step(x, n):
    """Blocks (all P, all vplus, all v) to step-by-step order (P_0, vplus_0, v_0, P_1, ...)."""
    return x.reshape(3, n).T.ravel()


def solve(window: Window, delta, walker, v0: float, v_end: float, time_budget: float,
          x0=None) -> Solution:
    """Solve one window: SQP (qrqp) first, IPOPT if SQP fails; IPOPT alone on long windows.

    Thread-safe: the solver runs while holding :data:`~walklib.solvercache.CASADI_LOCK`.
    Ctrl-C during the solve raises ``KeyboardInterrupt``.

    Raises
    ------
    PlanError
        If neither solver converges; carries the last solver status and a hint.
    """
    n = window.n
    delta = np.asarray(delta, dtype=float)
    if delta.shape != (n,):
        raise ValueError(f"a window of {n} steps needs {n} landing angles, "
                         f"got shape {delta.shape}.")
    for end, speed in (("start", v0), ("end", v_end)):
        if not speed >= MIN_MIDSTANCE_SPEED:
            raise PlanError(f"the {end} mid-stance speed {speed!r} sqrt(gL) is below the "
                            f"optimizer's smallest, {MIN_MIDSTANCE_SPEED}", status="speed too low",
                            hint="use a walker with a higher mid-stance speed")
    lbx = lower_bounds(delta, walker)
    x0 = initial_guess(n, walker) if x0 is None else np.asarray(x0, dtype=float)
    x0 = np.maximum(x0, lbx + 1e-9)
    p = parameters(delta, walker, v0, v_end, time_budget)
    status = ""
    for method in methods(n):
        order = _step_by_step if _is_mapped(window, method) else _same
        with CASADI_LOCK, casadi_interrupts():
            solver = build(window, method)
            result = solver(x0=order(x0, n), p=p, lbx=order(lbx, n), ubx=np.inf, lbg=0, ubg=0)
            stats = solver.stats()
            x = np.array(result["x"], dtype=float).ravel()
            del result, solver  # CasADi objects die while the lock is held
            SOLVES[method] += 1
        if order is _step_by_step:
            x = x.reshape(n, 3).T.ravel()  # back to blocks: all P, all vplus, all v
        status = str(stats.get("return_status", "unknown"))
        if stats.get("success", False):
            return Solution(impulses=x[:n].copy(), x=x, status=status)
    raise PlanError(
        f"the optimizer found no {window.objective}-optimal plan over {n} steps", status=status,
        hint="check that the terrain is walkable (smaller height changes), give it more level "
             "steps before and after the uneven ones (pad=..., on the command line --pad), use a "
             "longer horizon, or a walker with a higher mid-stance speed")
