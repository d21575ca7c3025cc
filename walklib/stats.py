"""Statistics of the human data and of the model against it (paper Results 1-4, Figs 6-8).

Every number is computed from the data files (:mod:`walklib.datasets`) and, for the
model side, from walklib's own plans (:func:`walklib.plan`), never from the authors'
model files. The definitions below are the ones that reproduce the paper's numbers;
each function says which reading of the paper it implements. The walking statistics
(Fig. 6) live in :mod:`walklib.walkstats` and are re-exported here.

Conventions
-----------
- *Analysed window*: the paper's Methods analyse "the terrain plus six steps before and
  after"; that is the ``humanData`` / ``humanAllSpeeds`` window (``i = -6 ... N-7``),
  the same footfalls as the model. Everything uses it unless ``source="trials"``
  (the trial files, one more level step before and several after).
- Speeds are m/s for humans, sqrt(gL) for the model; fluctuations are percent.
- Subjects are paired across the terrains of a set by their number in the files.
  Caution: D&UD has 11 subjects against 12 for the rest of set 1, and its subjects'
  overall speeds do not track the set's control (correlation -0.13 across subjects,
  against 0.90-0.94 for U, D and UD), so its numbering probably differs from set 1's:
  paired tests of D&UD against control1 pair subjects 1-11 as numbered.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats as st

from . import validation
from .datasets import human_matrix
from .plan import plan
from .walkstats import *  # noqa: F401,F403  (walking statistics, Fig. 6)
from .walkstats import __all__ as _walk_all

__all__ = ["Correlation", "OPPOSITES", "model_speeds", "model_human_correlation",
           "inter_subject_correlation", "horizon_correlations", "peak_horizon", *_walk_all]

# Pairs the paper correlates "individual responses on A vs the average of B" (Results 2).
OPPOSITES = (("U", "D"), ("D", "U"), ("UD", "D&UD"), ("D&UD", "UD"))


@dataclass(frozen=True)
class Correlation:
    """A Pearson correlation with its Fisher-z 95 % confidence interval.

    Attributes
    ----------
    rho : float
        Pearson correlation coefficient.
    ci95 : tuple of float
        (low, high), Fisher z transform (scipy's ``confidence_interval``).
    p : float
        Two-sided p-value of rho = 0.
    n : int
        Number of (model, human) pairs: steps x subjects.

    Examples
    --------
    >>> c = Correlation(0.5, (0.4, 0.6), 1e-10, 156)
    >>> c.to_dict()["ci95"]
    [0.4, 0.6]
    """

    rho: float
    ci95: tuple
    p: float
    n: int

    def to_dict(self) -> dict:
        """JSON-ready ``{"rho", "ci95": [lo, hi], "p", "n"}``."""
        return {"rho": self.rho, "ci95": list(self.ci95), "p": self.p, "n": self.n}


def model_speeds(terrain: str, **plan_options) -> np.ndarray:
    """The model's stride speed per footfall (sqrt(gL)) from walklib's own plan.

    Parameters
    ----------
    terrain : str
        A name in :data:`walklib.datasets.TERRAINS`.
    **plan_options
        Passed to :func:`walklib.plan` (e.g. ``strategy="horizon", horizon=6``).

    Examples
    --------
    >>> model_speeds("U").shape            # 6 + 1 + 6 footfalls
    (13,)
    """
    return plan(terrain, **plan_options).steps.stride_speed.to_numpy(float)


def _pearson(x, y) -> Correlation:
    r = st.pearsonr(x, y)
    ci = r.confidence_interval(0.95)  # Fisher z
    return Correlation(float(r.statistic), (float(ci.low), float(ci.high)), float(r.pvalue), len(x))


def model_human_correlation(terrain: str, model=None, subjects=None) -> Correlation:
    """Correlation of the human speed fluctuations with the model's (paper Results 3, Fig. 7).

    Each subject's speed trajectory is de-meaned; all subjects are stacked and
    correlated with the de-meaned model trajectory repeated once per subject.

    Parameters
    ----------
    terrain : str
        A name in :data:`walklib.datasets.TERRAINS`.
    model : array_like, optional
        Model speeds per footfall (any unit: correlation ignores scale); default
        :func:`model_speeds` of the full-horizon minimum-work plan.
    subjects : sequence of int, optional
        Subject numbers (1-based, as in the data files) to include; default all. One subject
        gives the correlation of that subject's own trajectory with the model (n = steps).

    Returns
    -------
    Correlation
        Paper: C1 0.35 +- 0.10, C2 0.46 +- 0.09 (95 % CI); U p = 1.5e-12.

    Examples
    --------
    >>> c = model_human_correlation("C1")
    >>> round(c.rho, 2), c.n
    (0.35, 308)
    >>> model_human_correlation("U", subjects=[3]).n    # one subject's 13 steps
    13
    """
    speeds, _ = human_matrix(terrain)
    if subjects is not None:
        speeds = speeds[:, [s - 1 for s in _subject_numbers(subjects, speeds.shape[1], terrain)]]
    model = model_speeds(terrain) if model is None else np.asarray(model, float)
    if len(model) != len(speeds):
        raise ValueError(f"model has {len(model)} steps, the human data of {terrain} {len(speeds)}.")
    human = (speeds - speeds.mean(axis=0)).T.ravel()
    return _pearson(np.tile(model - model.mean(), speeds.shape[1]), human)


def _aligned(terrain: str, reference: str):
    """Rows of both terrains' human matrices on their common step indices i."""
    a, ia = human_matrix(terrain)
    b, ib = human_matrix(reference)
    common = np.intersect1d(ia, ib)
    return a[np.searchsorted(ia, common)], b[np.searchsorted(ib, common)]


def _subject_numbers(subjects, count: int, terrain: str) -> list[int]:
    """Distinct subject numbers 1..count (a subject counted twice would double its pairs)."""
    what = f"subjects must be a list of distinct subject numbers 1 to {count} for terrain {terrain}"
    if isinstance(subjects, (str, bytes)) or not np.iterable(subjects):
        raise TypeError(f"{what}, e.g. subjects=[3], got {subjects!r}.")
    picked = [validation.whole(s, "a subject number", minimum=1, maximum=count) for s in subjects]
    if not picked or len(set(picked)) != len(picked):
        raise ValueError(f"{what}, got {list(subjects)!r}.")
    return picked


def inter_subject_correlation(terrain: str, reference: str | None = None,
                              include_self: bool = True) -> np.ndarray:
    """Each subject's correlation with the across-subject mean trajectory (Fig. 6F).

    Parameters
    ----------
    terrain : str
        Terrain or control (:data:`~walklib.datasets.CONTROLS`) of the individual trajectories.
    reference : str, optional
        Terrain whose mean trajectory is the reference (default: ``terrain`` itself).
        With another terrain (e.g. ``"D"`` for ``"U"``, Results 2) the two are aligned on
        their common step indices i (0 = first uneven footfall): UD (14 steps) against
        D&UD (16) uses i = -6..7, dropping D&UD's last two steps.
    include_self : bool
        Whether the mean includes the subject itself (True reproduces the paper:
        U 0.85 +- 0.11; leaving it out gives 0.83 +- 0.12). Unused with another ``reference``.

    Returns
    -------
    numpy.ndarray
        One Pearson rho per subject of ``terrain``; report mean +- sd (ddof 1).

    Examples
    --------
    >>> r = inter_subject_correlation("U")
    >>> len(r), round(float(r.mean()), 2)
    (12, 0.85)
    """
    speeds, ref = _aligned(terrain, reference or terrain)
    rhos = []
    for k in range(speeds.shape[1]):
        others = ref if include_self or reference not in (None, terrain) else np.delete(ref, k, axis=1)
        rhos.append(st.pearsonr(speeds[:, k], others.mean(axis=1)).statistic)
    return np.asarray(rhos, float)


def horizon_correlations(terrain: str, horizons=None, progress: bool | None = None) -> pd.Series:
    """Model-human correlation for receding-horizon plans of length m (Fig. 8C).

    Parameters
    ----------
    terrain : str
    horizons : iterable of int, optional
        Default 2 .. N (N = number of footfalls; m = N equals the full horizon).
    progress : bool, optional
        tqdm bar over the horizons (default: only in a terminal or notebook).

    Returns
    -------
    pandas.Series
        rho indexed by horizon m, named ``terrain``; ``.attrs["full"]`` holds the
        full-horizon rho.

    Examples
    --------
    >>> r = horizon_correlations("U", horizons=[2, 7], progress=False)
    >>> r.index.tolist(), bool(r[7] > r.attrs["full"])
    ([2, 7], True)
    """
    from .sweep import horizon_sweep
    _, plans = horizon_sweep(terrain, horizons, return_plans=True, progress=progress)
    rho = {m: model_human_correlation(terrain, p.steps.stride_speed.to_numpy(float)).rho
           for m, p in plans.items() if m != "full"}
    series = pd.Series(rho, name=terrain, dtype=float).rename_axis("horizon")
    series.attrs["full"] = model_human_correlation(terrain, plans["full"].steps.stride_speed).rho
    return series


def peak_horizon(rhos: pd.Series, tol: float = 0.005):
    """The horizon of peak correlation, or ``"full"`` if no finite horizon beats the full one.

    Parameters
    ----------
    rhos : pandas.Series
        From :func:`horizon_correlations` (needs ``attrs["full"]``).
    tol : float
        A finite horizon counts as a peak only if its rho exceeds the full-horizon rho by
        more than ``tol`` (default 0.005: the paper reports rho to two decimals).

    Examples
    --------
    >>> peak_horizon(horizon_correlations("U", progress=False))
    7
    """
    best = int(rhos.idxmax())
    return best if rhos[best] > rhos.attrs["full"] + tol else "full"
