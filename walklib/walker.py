"""The walker's parameters and its nominal (steady, level) gait."""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from . import stepmap
from .units import GRAVITY

# Paper, Methods ("Nominal model parameters"): half inter-leg angle and mid-stance speed.
ALPHA = 0.41
MIDSTANCE_SPEED = 0.44


@dataclass(frozen=True)
class Walker:
    """An inverted-pendulum walker with fixed step length (dimensionless, M = g = L = 1).

    Parameters
    ----------
    alpha : float
        Half the inter-leg angle at the step-to-step transition (rad). Paper: 0.41.
    midstance_speed : float
        Nominal forward speed at mid-stance (sqrt(gL)). Paper: 0.44.

    The nominal gait is derived from these two numbers: push-off impulse and
    work, step time, pre- and post-collision speed, step length and stride speed.
    Make variants with :func:`dataclasses.replace`.

    Examples
    --------
    >>> w = Walker()
    >>> round(w.pushoff_work, 4), round(w.step_time, 3), round(w.pre_transition_speed, 3)
    (0.0342, 1.665, 0.601)
    >>> round(w.step_length, 4), round(w.stride_speed, 4)
    (0.7972, 0.4789)
    >>> from dataclasses import replace
    >>> replace(w, midstance_speed=0.3).step_time > w.step_time
    True
    """

    alpha: float = ALPHA
    midstance_speed: float = MIDSTANCE_SPEED

    def __post_init__(self):
        for name in ("alpha", "midstance_speed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value <= 0:
                raise ValueError(f"Walker {name} must be a positive finite number, got {value!r}.")
        if self.alpha >= math.pi / 4:
            raise ValueError(f"Walker alpha must be below pi/4 (legs at most 90 degrees apart), got {self.alpha!r}.")

    @classmethod
    def from_si(cls, speed: float, leg_length: float = 1.0, step_length: float | None = None,
                gravity: float = GRAVITY) -> "Walker":
        """Build a walker from a walking speed (m/s), leg length (m) and step length (m).

        The step length fixes ``alpha = asin(S / 2L)``; the mid-stance speed is then
        the one whose nominal stride speed ``2 sin(alpha) / T`` equals ``speed``.
        With no step length, the paper's nominal ``alpha`` is kept.

        Examples
        --------
        The authors' nominal gait (1.5 m/s, L = 1 m, step 0.7975 m, file modelNominalVals.mat):

        >>> w = Walker.from_si(1.5, 1.0, 0.7975)
        >>> round(w.step_time, 4), round(w.pushoff_work, 5)
        (1.6652, 0.0342)
        """
        for name, value in (("speed", speed), ("leg_length", leg_length), ("gravity", gravity)):
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be positive (SI units), got {value!r}.")
        if step_length is None:
            alpha = ALPHA
        else:
            if not math.isfinite(step_length) or not 0 < step_length < 2 * leg_length * math.sin(math.pi / 4):
                raise ValueError(
                    f"step_length must be between 0 and {2 * leg_length * math.sin(math.pi / 4):.3f} m "
                    f"for a {leg_length} m leg, got {step_length!r}.")
            alpha = math.asin(step_length / (2 * leg_length))
        stride_speed = speed / math.sqrt(gravity * leg_length)
        step_time = 2 * math.sin(alpha) / stride_speed
        return cls(alpha=alpha, midstance_speed=alpha / math.sinh(step_time / 2))

    # --- the nominal gait -------------------------------------------------
    @property
    def pre_transition_speed(self) -> float:
        """Nominal speed just before the transition (paper: 0.601 sqrt(gL))."""
        return float(stepmap.pre_transition_speed(self.midstance_speed, 0.0, self.alpha))

    @property
    def post_transition_speed(self) -> float:
        """Nominal speed just after the transition; equal to the pre-transition speed."""
        return float(stepmap.post_transition_speed(self.pre_transition_speed, self.pushoff_impulse, self.alpha))

    @property
    def pushoff_impulse(self) -> float:
        """Nominal push-off impulse P (sqrt(gL))."""
        return float(stepmap.nominal_impulse(self.pre_transition_speed, self.alpha))

    @property
    def pushoff_work(self) -> float:
        """Nominal push-off work per step (paper: 0.0342 MgL)."""
        return float(stepmap.pushoff_work(self.pushoff_impulse))

    @property
    def step_time(self) -> float:
        """Nominal step time, mid-stance to mid-stance (paper: 1.665 sqrt(L/g))."""
        return float(stepmap.fall_time(self.midstance_speed, 0.0, self.alpha)
                     + stepmap.rise_time(self.midstance_speed, 0.0, self.alpha))

    @property
    def step_length(self) -> float:
        """Step length 2 sin(alpha) between the feet (L)."""
        return 2 * math.sin(self.alpha)

    @property
    def stride_speed(self) -> float:
        """Nominal average speed, step length over step time (paper: 0.4789 sqrt(gL))."""
        return self.step_length / self.step_time

    def nominal(self) -> dict:
        """The nominal gait as a dict (dimensionless units).

        Examples
        --------
        >>> sorted(Walker().nominal())[:3]
        ['midstance_speed', 'post_transition_speed', 'pre_transition_speed']
        """
        return {name: getattr(self, name) for name in (
            "midstance_speed", "post_transition_speed", "pre_transition_speed", "pushoff_impulse",
            "pushoff_work", "step_length", "step_time", "stride_speed")}
