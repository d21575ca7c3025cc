"""The walker's parameters and its nominal (steady, level) gait."""
from __future__ import annotations

import math
from dataclasses import dataclass

from . import stepmap, validation
from .units import GRAVITY

# Paper, Methods ("Nominal model parameters"): half inter-leg angle and mid-stance speed.
ALPHA = 0.41
MIDSTANCE_SPEED = 0.44
_UNITS = {"alpha": "rad", "midstance_speed": "sqrt(gL)"}


@dataclass(frozen=True)
class Walker:
    """An inverted-pendulum walker with fixed step length (dimensionless, M = g = L = 1).

    Parameters
    ----------
    alpha : float
        Half the inter-leg angle at the step-to-step transition (rad). Paper: 0.41.
    midstance_speed : float
        Nominal forward speed at mid-stance (sqrt(gL)). Paper: 0.44. It must be below the
        centripetal limit at which the walker would leave the ground
        (:meth:`max_midstance_speed`: 0.865 for alpha = 0.41).

    Both are Python or NumPy numbers (stored as float); other types are a TypeError.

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
            value = validation.real(getattr(self, name), f"Walker {name}", _UNITS[name])
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"Walker {name} must be a positive finite number, got {value!r}.")
            object.__setattr__(self, name, value)  # NumPy scalars become Python floats
        if self.alpha >= math.pi / 4:
            raise ValueError(f"Walker alpha must be below pi/4 (legs at most 90 degrees apart), got {self.alpha!r}.")
        if not self.keeps_ground_contact(self.midstance_speed, self.alpha):
            limit = self.max_midstance_speed(self.alpha)
            raise ValueError(
                f"Walker midstance_speed {self.midstance_speed!r} sqrt(gL) is too fast to walk "
                f"with alpha={self.alpha!r}: by the end of the stance the centripetal acceleration "
                "v**2/L would exceed the pull of gravity along the leg, g cos(alpha), so the "
                "walker leaves the ground (centripetal limit). Use a mid-stance speed below "
                f"{validation.below(limit)} sqrt(gL).")

    @staticmethod
    def keeps_ground_contact(midstance_speed: float, alpha: float) -> bool:
        """Whether the nominal stance keeps the foot on the ground (centripetal limit).

        Along the stance the leg pushes on the ground only while the centripetal
        acceleration ``v**2 / L`` stays below gravity's component along the leg,
        ``g cos(theta)``. Falling from mid-stance the speed grows and ``cos(theta)``
        shrinks, so the tightest point is the transition at ``theta = alpha``:
        ``pre_transition_speed**2 < cos(alpha)`` (dimensionless).

        Examples
        --------
        >>> Walker.keeps_ground_contact(0.44, 0.41), Walker.keeps_ground_contact(0.9, 0.41)
        (True, False)
        """
        if not midstance_speed < 1.0:  # v**2 > g L already at mid-stance (and no overflow below)
            return False
        v_minus = stepmap.pre_transition_speed(midstance_speed, 0.0, alpha)
        return bool(v_minus**2 < math.cos(alpha))

    @staticmethod
    def max_midstance_speed(alpha: float) -> float:
        """Highest mid-stance speed (sqrt(gL)) at which a walker with this ``alpha`` keeps contact.

        Examples
        --------
        >>> round(Walker.max_midstance_speed(0.41), 4)   # sqrt(cos(0.41) - 0.41**2)
        0.8655
        """
        lo, hi = 0.0, 1.0
        for _ in range(60):  # bisection on keeps_ground_contact: the model's own stance speeds
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if Walker.keeps_ground_contact(mid, alpha) else (lo, mid)
        return lo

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
        speed = validation.positive(speed, "speed", "m/s")
        leg_length = validation.positive(leg_length, "leg_length", "m")
        gravity = validation.positive(gravity, "gravity", "m/s^2")
        if step_length is None:
            alpha = ALPHA
        else:
            step_length = validation.real(step_length, "step_length", "m")
            longest = 2 * leg_length * math.sin(math.pi / 4)
            if not math.isfinite(step_length) or not 0 < step_length < longest:
                raise ValueError(
                    f"step_length must be between 0 and {validation.below(longest, 3)} m "
                    f"for a {leg_length} m leg, got {step_length!r}.")
            alpha = math.asin(step_length / (2 * leg_length))
        stride_speed = speed / math.sqrt(gravity * leg_length)
        step_time = 2 * math.sin(alpha) / stride_speed
        if step_time > 1400:  # sinh would overflow; no one walks a step in 1400 sqrt(L/g)
            raise ValueError(f"{speed} m/s is too slow to walk with a {leg_length} m leg: a step "
                             f"would take {step_time:.4g} sqrt(L/g). Use a speed of at least "
                             "0.001 m/s.")
        midstance_speed = alpha / math.sinh(step_time / 2)
        if not cls.keeps_ground_contact(midstance_speed, alpha):
            raise ValueError(
                f"{speed} m/s is too fast to walk with a {leg_length} m leg and alpha={alpha:.4g}: "
                f"it needs a mid-stance speed of {midstance_speed:.4g} sqrt(gL), above the "
                f"centripetal limit {validation.below(cls.max_midstance_speed(alpha))} at which "
                "the walker leaves the ground. Use a lower speed (or a longer step).")
        return cls(alpha=alpha, midstance_speed=midstance_speed)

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


def as_walker(walker) -> Walker:
    """``walker`` itself, or the paper's walker for ``None``; TypeError for anything else.

    Examples
    --------
    >>> as_walker(None) == Walker()
    True
    >>> as_walker("x")
    Traceback (most recent call last):
    ...
    TypeError: walker must be a walklib.Walker (or None for the paper's walker), got 'x' of type
    str: make one with Walker(alpha=0.41, midstance_speed=0.44) or Walker.from_si(speed_m_per_s).
    """
    if walker is None:
        return Walker()
    if not isinstance(walker, Walker):
        raise TypeError(f"walker must be a walklib.Walker (or None for the paper's walker), got "
                        f"{walker!r} of type {type(walker).__name__}: make one with "
                        f"Walker(alpha={ALPHA}, midstance_speed={MIDSTANCE_SPEED}) or "
                        "Walker.from_si(speed_m_per_s).")
    return walker
