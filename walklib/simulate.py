"""Walk a terrain with given push-offs: the step map applied step after step."""
from __future__ import annotations

import numpy as np
import pandas as pd

from . import stepmap
from .errors import PlanError
from .terrain import Terrain
from .walker import Walker

#: Columns of a plan's per-step table, and their units (dimensionless: M = g = L = 1).
STEP_COLUMNS = {
    "i": "step index, 0 = first uneven footfall",
    "height": "ground height of the footfall the step lands on (L)",
    "delta": "landing angle, eq 2 (rad)",
    "pushoff_impulse": "push-off impulse P (sqrt(gL))",
    "pushoff_work": "push-off work P^2/2 (MgL)",
    "collision_work": "heel-strike collision work, negative (MgL)",
    "step_time": "mid-stance to mid-stance time (sqrt(L/g))",
    "midstance_speed": "speed at the mid-stance that ends the step (sqrt(gL))",
    "stride_speed": "stride length / stride time ending at this footfall (sqrt(gL))",
    "time_gain": "nominal minus actual elapsed time at the end of the step (sqrt(L/g))",
    "step_length": "foot-to-foot step length 2 sin(alpha_k) of the step (L)",
}


def simulate(terrain: Terrain, impulses, walker: Walker | None = None,
             v0: float | None = None) -> pd.DataFrame:
    """Walk ``terrain`` with one push-off impulse per step, from the nominal mid-stance speed.

    Each step follows the walker's model: its pendulum, and, for a speed-dependent step
    length, that step's own ``alpha_k`` and landing angle ``delta_k`` from the
    mid-stance speed at its start (:mod:`walklib.steplength`).

    Returns the per-step table (columns :data:`STEP_COLUMNS`; ``table.attrs["units"]``
    describes each column and its unit).

    Raises
    ------
    PlanError
        If the walker cannot reach mid-stance on some step (it falls back), or, with a
        speed-dependent step length, if a step is too short for its height change.

    Examples
    --------
    Nominal push-offs on level ground keep the nominal gait:

    >>> w = Walker()
    >>> steps = simulate(Terrain.named("level"), [w.pushoff_impulse] * 13, w)
    >>> bool(np.allclose(steps.midstance_speed, w.midstance_speed))
    True
    """
    walker = walker or Walker()
    deltas = terrain.deltas(walker)  # at the nominal step length; also validates the terrain
    impulses = np.asarray(impulses, dtype=float)
    if impulses.shape != deltas.shape:
        raise ValueError(f"need one push-off per step: {len(deltas)} steps, got {impulses.size} impulses.")
    n = len(deltas)
    rows = {c: np.empty(n) for c in ("midstance_speed", "step_time", "pushoff_work",
                                     "collision_work", "delta", "step_length")}
    v = walker.midstance_speed if v0 is None else v0
    for k in range(n):
        alpha, delta = walker.step_geometry(v, deltas[k])
        if not abs(delta) < alpha:
            raise PlanError(
                f"the step onto footfall i={k - terrain.pad} of terrain {terrain.name!r}, taken at "
                f"mid-stance speed {v:.3f}, is {2 * np.sin(alpha):.3f} L long: too short for its "
                f"height change of {walker.step_length * np.sin(deltas[k]):+.3f} L",
                status="step too short",
                hint="walk faster before the step (strategy 'min-work'), or lower the step")
        s = stepmap.step(v, impulses[k], delta, alpha, walker.pendulum)
        rows["delta"][k], rows["step_length"][k] = delta, 2 * np.sin(alpha)
        if not np.isfinite(s.next_midstance_speed):
            raise PlanError(
                f"the walker cannot reach mid-stance after footfall i={k - terrain.pad} of terrain "
                f"{terrain.name!r}: its post-transition speed {float(s.post_transition_speed):.3f} does not "
                f"carry it past the landing angle (it falls back)", status="fell back",
                hint="push off harder before the step (strategy 'min-work'), or lower the step")
        v = s.next_midstance_speed
        rows["midstance_speed"][k], rows["step_time"][k] = v, s.step_time
        rows["pushoff_work"][k], rows["collision_work"][k] = s.pushoff_work, s.collision_work
    if walker.fixed_step_length:
        rows["step_length"][:] = walker.step_length
    lengths = rows["step_length"] * np.cos(rows["delta"])  # horizontal distance of each step
    tau = rows["step_time"]
    # Stride speed ending at footfall k: the step before the walk counts as nominal.
    prev_len = np.concatenate([[walker.step_length], lengths[:-1]])
    prev_tau = np.concatenate([[walker.step_time], tau[:-1]])
    table = pd.DataFrame({
        "i": terrain.i, "height": np.asarray(terrain.heights), "delta": rows["delta"],
        "pushoff_impulse": impulses, "pushoff_work": rows["pushoff_work"],
        "collision_work": rows["collision_work"], "step_time": tau,
        "midstance_speed": rows["midstance_speed"],
        "stride_speed": (lengths + prev_len) / (tau + prev_tau),
        "time_gain": walker.step_time * np.arange(1, n + 1) - np.cumsum(tau),
        "step_length": rows["step_length"],
    })
    table.attrs["units"] = dict(STEP_COLUMNS)
    return table
