"""The step-to-step map of the inverted-pendulum walker (paper eqs 1-6).

Every formula of the model lives here exactly once. Each function works on
Python floats, NumPy arrays and CasADi symbols alike, so the same expressions
drive the simulation, the plots and the optimizer.

Units are dimensionless (M = g = L = 1): speeds in sqrt(gL), times in
sqrt(L/g), work in MgL. By default the pendulum is linearized (theta'' = theta),
as in the paper's eqs 3-6, so along a stance phase the quantity
``speed**2 - angle**2`` is conserved. With ``pendulum="nonlinear"`` the stance
follows the exact pendulum theta'' = sin(theta), which conserves
``speed**2 - 2 (1 - cos angle)``; its step times are the elliptic integrals of
:mod:`walklib.pendulum`. The transition (eq 1), the landing angle (eq 2) and the
push-off work are the same for both.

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

from typing import NamedTuple

import numpy as np

from . import pendulum as _exact

#: The two stance models: the paper's linearized pendulum and the exact one.
PENDULUMS = ("linear", "nonlinear")

try:  # CasADi is a hard dependency of walklib, but keep the map importable without it.
    import casadi as _ca
except ImportError:  # pragma: no cover
    _ca = None


def _is_symbolic(*args) -> bool:
    return _ca is not None and any(isinstance(a, (_ca.SX, _ca.MX, _ca.DM)) for a in args)


def _sqrt(x, *like):
    return _ca.sqrt(x) if _is_symbolic(x, *like) else np.sqrt(x)


def _asinh(x, *like):
    return _ca.asinh(x) if _is_symbolic(x, *like) else np.arcsinh(x)


def _cos(x, *like):
    return _ca.cos(x) if _is_symbolic(x, *like) else np.cos(x)


def _sin(x, *like):
    return _ca.sin(x) if _is_symbolic(x, *like) else np.sin(x)


def check_pendulum(pendulum: str) -> str:
    """Validate a pendulum model name.

    Examples
    --------
    >>> check_pendulum("nonlinear")
    'nonlinear'
    >>> check_pendulum("exact")
    Traceback (most recent call last):
    ...
    ValueError: unknown pendulum 'exact': use 'linear' (the paper's) or 'nonlinear' (exact).
    """
    if pendulum not in PENDULUMS:
        raise ValueError(f"unknown pendulum {pendulum!r}: use 'linear' (the paper's) or "
                         "'nonlinear' (exact).")
    return pendulum


def angle_term(angle, pendulum="linear"):
    """Speed squared a stance leg trades for swinging from vertical to ``angle``.

    ``angle**2`` for the linear pendulum, ``2 (1 - cos angle)`` for the exact one.

    Examples
    --------
    >>> round(float(angle_term(0.41)), 6), round(float(angle_term(0.41, "nonlinear")), 6)
    (0.1681, 0.165758)
    """
    if check_pendulum(pendulum) == "linear":
        return angle**2
    return _exact.energy_angle_term(angle)


def _stance_time(v, angle, pendulum):
    if check_pendulum(pendulum) == "linear":
        return _asinh(angle / v, v, angle)
    return _exact.stance_time(v, angle)


def pre_transition_speed(v, delta, alpha, pendulum="linear"):
    """Speed just before the step-to-step transition, falling from mid-stance.

    The stance leg falls from vertical (speed ``v``) to the angle
    ``alpha - delta``; the linearized pendulum conserves ``v**2 - angle**2``,
    the exact one (``pendulum="nonlinear"``) ``v**2 - 2 (1 - cos angle)``.

    Examples
    --------
    >>> round(float(pre_transition_speed(0.44, 0.0, 0.41)), 4)   # paper: 0.601
    0.6014
    >>> round(float(pre_transition_speed(0.44, 0.0, 0.41, "nonlinear")), 4)
    0.5995
    """
    return _sqrt(v**2 + angle_term(alpha - delta, pendulum), v, delta, alpha)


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


def midstance_speed_squared(v_plus, delta, alpha, pendulum="linear"):
    """Mid-stance speed squared after rising from a landing at angle ``alpha + delta``.

    Negative means the walker cannot reach mid-stance: it falls back.

    Examples
    --------
    >>> round(float(midstance_speed_squared(0.6014149981501957, 0.0, 0.41)), 4)  # 0.44**2
    0.1936
    """
    return v_plus**2 - angle_term(alpha + delta, pendulum)


def rise_threshold(delta, alpha, pendulum="linear"):
    """Least post-transition speed that carries the new leg from ``alpha + delta`` to vertical.

    ``alpha + delta`` for the linear pendulum, ``2 sin((alpha + delta) / 2)`` for the exact one:
    the speed whose square equals :func:`angle_term` of the landing angle.

    Examples
    --------
    >>> rise_threshold(0.0, 0.41), round(float(rise_threshold(0.0, 0.41, "nonlinear")), 4)
    (0.41, 0.4071)
    """
    if check_pendulum(pendulum) == "linear":
        return alpha + delta
    half = (alpha + delta) / 2
    return 2 * (_ca.sin(half) if _is_symbolic(half) else np.sin(half))


def fall_time(v, delta, alpha, pendulum="linear"):
    """Time from mid-stance (speed ``v`` > 0) to the transition at angle ``alpha - delta``.

    Linear pendulum: ``asinh((alpha - delta) / v)``; exact pendulum: the elliptic
    integral :func:`walklib.pendulum.stance_time`, which is longer.

    Examples
    --------
    >>> round(float(fall_time(0.44, 0.0, 0.41)), 4)     # half the nominal step time
    0.8323
    >>> round(float(fall_time(0.44, 0.0, 0.41, "nonlinear")), 4)
    0.8329
    """
    return _stance_time(v, alpha - delta, pendulum)


def rise_time(v_next, delta, alpha, pendulum="linear"):
    """Time from the transition (leg at ``alpha + delta``) up to mid-stance at speed ``v_next`` > 0.

    Equivalent to the paper's eq 6, written with ``asinh`` so that it never
    takes the log of a negative number; for the exact pendulum the same
    elliptic integral as :func:`fall_time` (motion is time-reversible).

    Examples
    --------
    >>> round(float(rise_time(0.44, 0.0, 0.41)), 4)
    0.8323
    """
    return _stance_time(v_next, alpha + delta, pendulum)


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


def step(v, impulse, delta, alpha, pendulum="linear"):
    """Take one step from mid-stance speed ``v`` with push-off ``impulse`` onto a landing angle ``delta``.

    Parameters
    ----------
    v : float, array or CasADi symbol
        Mid-stance speed at the start of the step (sqrt(gL)), > 0.
    impulse : float, array or CasADi symbol
        Push-off impulse P (sqrt(gL)); the push-off work is P**2/2.
    delta : float, array or CasADi symbol
        Landing angle of eq 2 (rad), positive for an up-step.
    alpha : float, array or CasADi symbol
        Half the inter-leg angle of this step (rad).
    pendulum : {"linear", "nonlinear"}
        The paper's linearized stance pendulum, or the exact one.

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

    So is the exact pendulum's, with the same push-off rule ``P = v- tan(alpha)``:

    >>> vm = pre_transition_speed(0.44, 0.0, 0.41, "nonlinear")
    >>> s = step(0.44, nominal_impulse(vm, 0.41), 0.0, 0.41, "nonlinear")
    >>> round(float(s.next_midstance_speed), 6), round(float(s.step_time), 4)
    (0.44, 1.6658)
    """
    v_minus = pre_transition_speed(v, delta, alpha, pendulum)
    v_plus = post_transition_speed(v_minus, impulse, alpha)
    energy = midstance_speed_squared(v_plus, delta, alpha, pendulum)
    if _is_symbolic(v, impulse, delta, alpha):
        v_next = _sqrt(energy, energy)
    else:
        # The walker reaches mid-stance only if it rises past the landing angle.
        reaches = np.asarray(v_plus > rise_threshold(delta, alpha, pendulum))
        v_next = np.sqrt(np.where(reaches, np.asarray(energy, dtype=float), np.nan))
        if v_next.ndim == 0:
            v_next = float(v_next)
    tau = fall_time(v, delta, alpha, pendulum) + rise_time(v_next, delta, alpha, pendulum)
    return Step(v_next, tau, v_minus, v_plus, pushoff_work(impulse),
                collision_work(v_minus, impulse, v_plus))
