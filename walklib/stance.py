"""Continuous stance-phase motion between the step-to-step transitions, for plots and animation.

Along each stance the linearized pendulum angle (from vertical, positive
forward) obeys theta'' = theta. A step starts at mid-stance (theta = 0, rate v),
falls to ``alpha - delta``, transfers to the new leg at ``-(alpha + delta)`` with
rate v+, and rises back to vertical. The centre of mass sits one leg length
from the stance foot.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from . import stepmap, validation


def stance_trajectory(plan, samples_per_step: int = 25) -> pd.DataFrame:
    """Leg angle and centre-of-mass position against time along a plan.

    Parameters
    ----------
    plan : walklib.Plan
        The walk to trace.
    samples_per_step : int
        Samples per phase (fall and rise) of each step.

    Returns
    -------
    pandas.DataFrame
        Columns ``t`` (sqrt(L/g), 0 at the walk's first mid-stance), ``i`` (step),
        ``phase`` ("fall" or "rise"), ``leg_angle`` (rad from vertical, forward
        positive), ``speed`` (sqrt(gL)), ``com_x`` and ``com_y`` (L; the first
        stance foot at the origin).

    Examples
    --------
    >>> from walklib import plan
    >>> traj = stance_trajectory(plan("U"))
    >>> bool(abs(traj.t.iloc[-1] - plan("U").total_time) < 1e-9)
    True
    """
    from .plan import Plan
    if not isinstance(plan, Plan):
        raise TypeError(f"stance_trajectory needs a walklib.Plan, got {type(plan).__name__}: "
                        "pass the result of walklib.plan(...).")
    samples_per_step = validation.whole(samples_per_step, "samples_per_step", minimum=2,
                                        maximum=100_000)
    w, steps = plan.walker, plan.steps
    lengths = plan.terrain.horizontal_step_lengths(w)
    rows, t0, foot_x, foot_y, v = [], 0.0, 0.0, 0.0, w.midstance_speed
    for k, s in enumerate(steps.itertuples()):
        d = s.delta
        v_minus = stepmap.pre_transition_speed(v, d, w.alpha)
        v_plus = stepmap.post_transition_speed(v_minus, s.pushoff_impulse, w.alpha)
        t1 = stepmap.fall_time(v, d, w.alpha)
        t2 = stepmap.rise_time(s.midstance_speed, d, w.alpha)
        ta = np.linspace(0.0, t1, samples_per_step)
        fall = v * np.sinh(ta)
        tb = np.linspace(0.0, t2, samples_per_step)
        rise = -(w.alpha + d) * np.cosh(tb) + v_plus * np.sinh(tb)
        rise_rate = -(w.alpha + d) * np.sinh(tb) + v_plus * np.cosh(tb)
        next_x, next_y = foot_x + lengths[k], s.height
        for phase, tt, th, rate, fx, fy in (("fall", t0 + ta, fall, v * np.cosh(ta), foot_x, foot_y),
                                            ("rise", t0 + t1 + tb, rise, rise_rate, next_x, next_y)):
            rows.append(pd.DataFrame({"t": tt, "i": s.i, "phase": phase, "leg_angle": th, "speed": rate,
                                      "com_x": fx + np.sin(th), "com_y": fy + np.cos(th)}))
        t0 += t1 + t2
        foot_x, foot_y, v = next_x, next_y, s.midstance_speed
    return pd.concat(rows, ignore_index=True)
