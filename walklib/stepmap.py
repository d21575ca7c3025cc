"""The step-to-step map of the inverted-pendulum walker (paper eqs 1-6).

Every formula of the model lives here exactly once. Each function works on
Python floats (evaluated with :mod:`math`, the fast path), NumPy arrays and
CasADi symbols alike, so the same expressions drive the simulation, the plots
and the optimizer. :func:`walk` applies the map step after step.

Units are dimensionless (M = g = L = 1): speeds in sqrt(gL), times in
sqrt(L/g), work in MgL. The pendulum is linearized (theta'' = theta), as in
the paper's eqs 3-6, so along a stance phase the quantity
``speed**2 - angle**2`` is conserved.

One *step* runs from one mid-stance (stance leg vertical) to the next:

1. the stance leg falls from vertical to the pre-transition angle
   ``alpha - delta`` (``fall_time``), reaching ``pre_transition_speed``;
2. push-off impulse then heel-strike collision (eq 1), giving
   ``post_transition_speed``;
3. the new stance leg starts at ``alpha + delta`` behind vertical and rises to
   the next mid-stance (``rise_time``), where the speed squared is
   ``midstance_speed_squared`` (eqs 5-6).

``delta`` is the landing angle of eq 2 (positive for an up-step).
"""
from __future__ import annotations

import math
from types import SimpleNamespace
from typing import NamedTuple

import numpy as np

try:  # CasADi is a hard dependency of walklib, but keep the map importable without it.
    import casadi as _ca
except ImportError:  # pragma: no cover
    _ca = None


_CA_TYPES = (_ca.SX, _ca.MX, _ca.DM) if _ca is not None else ()
# The three ways to evaluate a formula: Python floats (the fast path for a walk re-simulated
# step by step), NumPy arrays, CasADi symbols. The formulas below are written once for all three.
_MATH = SimpleNamespace(sqrt=math.sqrt, asinh=math.asinh, cos=math.cos, sin=math.sin)
_NUMPY = SimpleNamespace(sqrt=np.sqrt, asinh=np.arcsinh, cos=np.cos, sin=np.sin)
_CASADI = SimpleNamespace(sqrt=_ca.sqrt, asinh=_ca.asinh, cos=_ca.cos, sin=_ca.sin) if _ca else None


def _lib(*args):
    """math for plain Python floats and ints, CasADi if any argument is symbolic, else NumPy."""
    lib = _MATH
    for a in args:
        kind = type(a)
        if kind is float or kind is int:
            continue
        if isinstance(a, _CA_TYPES):
            return _CASADI
        lib = _NUMPY
    return lib


def _is_symbolic(*args) -> bool:
    return _lib(*args) is _CASADI


def _sqrt(x, *like):
    return _lib(x, *like).sqrt(x)


def _asinh(x, *like):
    return _lib(x, *like).asinh(x)


def _cos(x, *like):
    return _lib(x, *like).cos(x)


def _sin(x, *like):
    return _lib(x, *like).sin(x)


def pre_transition_speed(v, delta, alpha):
    """Speed just before the step-to-step transition, falling from mid-stance.

    The stance leg falls from vertical (speed ``v``) to the angle
    ``alpha - delta``; the linearized pendulum conserves ``v**2 - angle**2``.

    Examples
    --------
    >>> round(float(pre_transition_speed(0.44, 0.0, 0.41)), 4)   # paper: 0.601
    0.6014
    """
    return _sqrt(v**2 + (alpha - delta) ** 2, v, delta, alpha)


def post_transition_speed(v_minus, impulse, alpha):
    """Speed just after push-off and collision (paper eq 1).

    ``v+ = v- cos 2alpha + P sin 2alpha``, where ``P = sqrt(2 u)`` is the
    push-off impulse for push-off work ``u``.

    Examples
    --------
    >>> vm = pre_transition_speed(0.44, 0.0, 0.41)
    >>> round(float(post_transition_speed(vm, nominal_impulse(vm, 0.41), 0.41)), 4)
    0.6014
    """
    return v_minus * _cos(2 * alpha, v_minus, impulse) + impulse * _sin(2 * alpha, v_minus, impulse)


def midstance_speed_squared(v_plus, delta, alpha):
    """Mid-stance speed squared after rising from a landing at angle ``alpha + delta``.

    Negative means the walker cannot reach mid-stance: it falls back.

    Examples
    --------
    >>> round(float(midstance_speed_squared(0.6014149981501957, 0.0, 0.41)), 4)  # 0.44**2
    0.1936
    """
    return v_plus**2 - (alpha + delta) ** 2


def fall_time(v, delta, alpha):
    """Time from mid-stance (speed ``v`` > 0) to the transition at angle ``alpha - delta``.

    Examples
    --------
    >>> round(float(fall_time(0.44, 0.0, 0.41)), 4)     # half the nominal step time
    0.8323
    """
    return _asinh((alpha - delta) / v, v, delta, alpha)


def rise_time(v_next, delta, alpha):
    """Time from the transition (leg at ``alpha + delta``) up to mid-stance at speed ``v_next`` > 0.

    Equivalent to the paper's eq 6, written with ``asinh`` so that it never
    takes the log of a negative number.

    Examples
    --------
    >>> round(float(rise_time(0.44, 0.0, 0.41)), 4)
    0.8323
    """
    return _asinh((alpha + delta) / v_next, v_next, delta, alpha)


def pushoff_work(impulse):
    """Push-off work ``u = P**2 / 2`` of an impulse ``P`` (mass-normalized, in MgL).

    Examples
    --------
    >>> pushoff_work(0.2)
    0.020000000000000004
    """
    return impulse**2 / 2


def collision_work(v_minus, impulse, v_plus):
    """Work of the heel-strike collision (negative: it dissipates energy).

    After push-off the speed is ``sqrt(v-**2 + P**2)``; the collision removes the
    velocity component along the new leg, leaving ``v+``.

    Examples
    --------
    >>> vm = pre_transition_speed(0.44, 0.0, 0.41)
    >>> P = nominal_impulse(vm, 0.41)
    >>> bool(abs(collision_work(vm, P, post_transition_speed(vm, P, 0.41)) + pushoff_work(P)) < 1e-12)
    True
    """
    return (v_plus**2 - v_minus**2 - impulse**2) / 2


def nominal_impulse(v_minus, alpha):
    """Push-off impulse that restores the pre-transition speed on level ground.

    Level periodic gait needs ``v+ = v-``, so ``P = v- tan(alpha)``.

    Examples
    --------
    >>> round(float(pushoff_work(nominal_impulse(0.6014149981501957, 0.41))), 4)  # paper: 0.0342
    0.0342
    """
    return v_minus * (1 - _cos(2 * alpha, v_minus)) / _sin(2 * alpha, v_minus)


class Step(NamedTuple):
    """One mid-stance-to-mid-stance step (all dimensionless)."""

    next_midstance_speed: object
    step_time: object
    pre_transition_speed: object
    post_transition_speed: object
    pushoff_work: object
    collision_work: object


def step(v, impulse, delta, alpha):
    """Take one step from mid-stance speed ``v`` with push-off ``impulse`` onto a landing angle ``delta``.

    Parameters
    ----------
    v : float, array or CasADi symbol
        Mid-stance speed at the start of the step (sqrt(gL)), > 0.
    impulse : float, array or CasADi symbol
        Push-off impulse P (sqrt(gL)); the push-off work is P**2/2.
    delta : float, array or CasADi symbol
        Landing angle of eq 2 (rad), positive for an up-step.
    alpha : float
        Half the inter-leg angle (rad).

    Returns
    -------
    Step
        ``next_midstance_speed`` (NaN if the walker cannot reach mid-stance),
        ``step_time`` (mid-stance to mid-stance), pre- and post-transition
        speeds, push-off work and collision work.

    Examples
    --------
    The nominal gait is a fixed point of the map:

    >>> vm = pre_transition_speed(0.44, 0.0, 0.41)
    >>> s = step(0.44, nominal_impulse(vm, 0.41), 0.0, 0.41)
    >>> round(float(s.next_midstance_speed), 6), round(float(s.step_time), 4)
    (0.44, 1.6647)
    """
    v_minus = pre_transition_speed(v, delta, alpha)
    v_plus = post_transition_speed(v_minus, impulse, alpha)
    v_next = _rise_to_midstance(v_plus, delta, alpha)
    tau = fall_time(v, delta, alpha) + rise_time(v_next, delta, alpha)
    return Step(v_next, tau, v_minus, v_plus, pushoff_work(impulse),
                collision_work(v_minus, impulse, v_plus))


def _rise_to_midstance(v_plus, delta, alpha):
    """Mid-stance speed after the transition; NaN where the walker does not rise past ``delta``."""
    energy = midstance_speed_squared(v_plus, delta, alpha)
    lib = _lib(v_plus, delta, alpha)
    if lib is _CASADI:
        return _ca.sqrt(energy)
    # The walker reaches mid-stance only if it rises past the landing angle.
    if lib is _MATH:
        return math.sqrt(energy) if v_plus > alpha + delta else math.nan
    reaches = np.asarray(v_plus > alpha + delta)
    v_next = np.sqrt(np.where(reaches, np.asarray(energy, dtype=float), np.nan))
    return float(v_next) if v_next.ndim == 0 else v_next


def walk(v0, impulses, deltas, alpha) -> Step:
    """Walk step after step from mid-stance speed ``v0``: :func:`step` on each footfall in turn.

    Each step starts from the mid-stance speed the previous one ended with. The
    chain of speeds is computed with Python floats (one step is a few scalar
    operations), then every quantity of every step at once with :func:`step` on arrays.

    Parameters
    ----------
    v0 : float
        Mid-stance speed before the first step (sqrt(gL)).
    impulses, deltas : array_like
        Push-off impulse (sqrt(gL)) and landing angle (rad) of each step.
    alpha : float
        Half the inter-leg angle (rad).

    Returns
    -------
    Step
        Arrays with one entry per step. From the step on which the walker falls back
        (cannot reach mid-stance) on, ``next_midstance_speed`` and ``step_time`` are
        NaN; that step's pre- and post-transition speeds are still given.

    Examples
    --------
    >>> import numpy as np
    >>> vm = pre_transition_speed(0.44, 0.0, 0.41)
    >>> s = walk(0.44, np.full(3, nominal_impulse(vm, 0.41)), np.zeros(3), 0.41)
    >>> np.round(s.next_midstance_speed, 6).tolist(), np.round(s.step_time, 4).tolist()
    ([0.44, 0.44, 0.44], [1.6647, 1.6647, 1.6647])
    """
    impulses = np.asarray(impulses, dtype=float)
    deltas = np.asarray(deltas, dtype=float)
    if impulses.shape != deltas.shape or deltas.ndim != 1:
        raise ValueError(f"walk needs one push-off impulse per landing angle (1-D arrays), got "
                         f"shapes {impulses.shape} and {deltas.shape}.")
    alpha = float(alpha)
    pre, post, rise = pre_transition_speed, post_transition_speed, _rise_to_midstance
    starts, v = [], float(v0)
    for impulse, delta in zip(impulses.tolist(), deltas.tolist()):
        if not v > 0:  # fell back on the previous step (NaN), or no speed to start from
            break
        starts.append(v)
        v = rise(post(pre(v, delta, alpha), impulse, alpha), delta, alpha)
    starts = np.array(starts + [math.nan] * (deltas.size - len(starts)))
    with np.errstate(invalid="ignore", divide="ignore"):
        return step(starts, impulses, deltas, alpha)
