"""Terrains: the ground height under each footfall."""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .walker import Walker

# Height increment of the experiment's terrain, in leg lengths (7.5 cm for L = 1 m; paper Methods).
HEIGHT_UNIT = 0.075
# Level steps padded before and after the uneven footfalls (paper Methods: "a padding of six steps").
PAD = 6

# Height *changes* per uneven footfall, in units of HEIGHT_UNIT (data README, "Terrain profiles").
_F = Fraction
PROFILES: dict[str, tuple] = {
    "level": (),
    "U": (1,),
    "D": (-1,),
    "UD": (1, -1),
    "D&UD": (-1, 0, _F(5, 3), _F(-5, 3)),
    "P": (1, 1, 1, 0, 0, 0, -1, -1, -1),
    "C1": tuple(_F(x, 3) for x in (3, 2, -3, 2, -1, 3, 1, -3, -2, 3, -1, -2, -1, 3, -2, -2)),
    "C2": tuple(_F(x, 3) for x in (2, 2, -3, 1, 2, 1, -3, 2, 3, -1, -3, 1, -2, 3, -2, -3)),
}
ALIASES = {"DUD": "D&UD"}
TERRAIN_NAMES = tuple(n for n in PROFILES if n != "level")  # the paper's seven uneven terrains


@dataclass(frozen=True)
class Terrain:
    """Ground heights (in leg lengths) of every footfall of a walk, padded with level steps.

    Footfall k is where step k lands; ``i = k - pad`` is the paper's step index
    (0 = the first uneven footfall). Heights are relative to the level ground the
    walk starts on. Build one with :meth:`named` or :meth:`from_heights`.

    Examples
    --------
    >>> t = Terrain.named("U")
    >>> len(t), t.heights[5], t.heights[6], t.heights[-1]
    (13, 0.0, 0.075, 0.075)
    >>> int(t.i[0]), int(t.i[-1])
    (-6, 6)
    """

    name: str
    heights: tuple
    pad: int

    def __post_init__(self):
        h = np.asarray(self.heights, dtype=float)
        if h.size == 0:
            raise ValueError(f"terrain {self.name!r} has no footfalls: give at least one height.")
        if not np.all(np.isfinite(h)):
            bad = int(np.flatnonzero(~np.isfinite(h))[0]) - self.pad
            raise ValueError(f"terrain {self.name!r} has a non-finite height at step i={bad}: "
                             "every height must be a finite number (in leg lengths).")
        db = np.diff(np.concatenate([[0.0], h]))
        if np.any(np.abs(db) >= 1.0):
            k = int(np.flatnonzero(np.abs(db) >= 1.0)[0])
            raise ValueError(
                f"terrain {self.name!r}: the height change of {db[k]:+.4g} L at step i={k - self.pad} is a "
                "leg length or more; no inverted pendulum can step that far. Heights are in leg lengths.")
        object.__setattr__(self, "heights", tuple(float(x) for x in h))

    # --- constructors ------------------------------------------------------
    @classmethod
    def named(cls, name: str, pad: int = PAD) -> "Terrain":
        """One of the paper's terrains: "level", "U", "D", "UD", "D&UD" (alias "DUD"), "P", "C1", "C2".

        "level" has one level footfall between the paddings, so it has the same
        13 steps as "U" and "D".

        Examples
        --------
        >>> [len(Terrain.named(n)) for n in ("level", "U", "UD", "D&UD", "P", "C1")]
        [13, 13, 14, 16, 21, 28]
        """
        key = ALIASES.get(name, name)
        if key not in PROFILES:
            known = ", ".join(list(PROFILES) + list(ALIASES))
            raise ValueError(f"unknown terrain {name!r}: choose one of {known}, or give heights.")
        changes = PROFILES[key] or (0,)
        heights = np.cumsum([float(c) for c in changes]) * HEIGHT_UNIT
        return cls._padded(key, heights, pad)

    @classmethod
    def from_heights(cls, heights, pad: int = PAD, name: str = "custom") -> "Terrain":
        """A terrain from the absolute heights (L) of its uneven footfalls.

        Heights are relative to the starting level; ``pad`` level footfalls come
        before (at height 0) and after (at the last height).

        Examples
        --------
        >>> t = Terrain.from_heights([0.05, 0.1, 0.0], pad=2)
        >>> t.heights
        (0.0, 0.0, 0.05, 0.1, 0.0, 0.0, 0.0)
        """
        try:
            h = np.asarray(heights, dtype=float).ravel()
        except (TypeError, ValueError):
            raise ValueError(f"terrain heights must be numbers (in leg lengths), got {heights!r}.") from None
        return cls._padded(name, h, pad)

    @classmethod
    def _padded(cls, name, heights, pad):
        if isinstance(pad, bool) or not isinstance(pad, (int, np.integer)) or pad < 0:
            raise ValueError(f"pad must be a whole number of level steps >= 0, got {pad!r}.")
        heights = np.asarray(heights, dtype=float)
        if heights.size == 0:
            raise ValueError(f"terrain {name!r} has no uneven footfalls: give at least one height.")
        last = heights[-1] if np.isfinite(heights[-1]) else 0.0
        full = np.concatenate([np.zeros(pad), heights, np.full(pad, last)])
        return cls(name=name, heights=tuple(full), pad=int(pad))

    # --- geometry ------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.heights)

    @property
    def i(self) -> np.ndarray:
        """The paper's step index of each footfall (0 = first uneven footfall)."""
        return np.arange(len(self)) - self.pad

    def height_changes(self, walker: Walker | None = None) -> np.ndarray:
        """Height change ``b_k - b_(k-1)`` at each footfall (L), checked against the walker's step length.

        The walker (default: the paper's) is needed because whether a terrain can
        be walked depends on its step length and ``alpha``.
        """
        walker = walker or Walker()
        h = np.asarray(self.heights, dtype=float)
        db = np.diff(np.concatenate([[0.0], h]))
        too_big = np.abs(db) >= walker.step_length
        if np.any(too_big):
            k = int(np.flatnonzero(too_big)[0])
            raise ValueError(
                f"terrain {self.name!r}: the height change of {db[k]:+.4g} L at step i={k - self.pad} is "
                f"larger than the step length {walker.step_length:.4g} L; no pendulum can step that far "
                "up or down. Use smaller height changes.")
        return db

    def deltas(self, walker: Walker | None = None) -> np.ndarray:
        """Landing angle of every footfall (rad), paper eq 2: ``asin((b_k - b_(k-1)) / S)``.

        Raises ValueError if a landing angle reaches ``alpha``: the foot would
        strike the step before mid-stance and the pendulum model no longer applies.

        Examples
        --------
        >>> d = Terrain.named("U").deltas()
        >>> round(float(d[6]), 4), float(d[5])
        (0.0942, 0.0)
        """
        walker = walker or Walker()
        delta = np.arcsin(self.height_changes(walker) / walker.step_length)
        bad = np.abs(delta) >= walker.alpha
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            limit = walker.step_length * math.sin(walker.alpha)
            raise ValueError(
                f"terrain {self.name!r}: the height change at step i={k - self.pad} needs a landing angle "
                f"of {delta[k]:+.3f} rad, beyond the walker's alpha={walker.alpha:.3f} rad; the inverted "
                f"pendulum cannot take it. Keep each height change below {limit:.3f} L.")
        return delta

    def horizontal_step_lengths(self, walker: Walker | None = None) -> np.ndarray:
        """Horizontal distance covered by each step (L): ``S cos(delta)``."""
        walker = walker or Walker()
        return walker.step_length * np.cos(self.deltas(walker))

    def __repr__(self) -> str:
        return f"Terrain({self.name!r}, steps={len(self)}, pad={self.pad})"
