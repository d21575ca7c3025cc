"""Walking statistics of the human data (paper Results 1-2, Fig. 6).

Overall speed and segment duration (with ANOVAs within each experimental set), RMS speed
variability, the maximum speed fluctuation, and the anticipatory and recovery
fluctuations, with paired t-tests against the set's level control (Bonferroni-corrected).
Re-exported by :mod:`walklib.stats`; its conventions (analysed window, units, subject
pairing) apply here.
"""
from __future__ import annotations

import pandas as pd
from scipy import stats as st
from statsmodels.stats.anova import AnovaRM
from statsmodels.stats.multitest import multipletests

from .datasets import CONTROLS, SET_OF, TERRAINS, load_human, load_trials
from .terrain import PROFILES

__all__ = ["CONTROL_OF", "N_UNEVEN", "speed_table", "overall_speed", "segment_duration",
           "speed_variability", "trial_speed_cv", "mean_fluctuation", "max_fluctuation",
           "subject_fluctuation", "anticipation_recovery", "compare_with_control", "anova_by_set"]

CONTROL_OF = {t: CONTROLS[SET_OF[t] - 1] for t in TERRAINS}  # the level control of each set
N_UNEVEN = {t: len(PROFILES[t]) for t in TERRAINS}  # uneven footfalls, i = 0 .. N_UNEVEN - 1



def speed_table(terrain: str, source: str = "human", column: str = "speed_mps") -> pd.DataFrame:
    """One column of the human data as a steps x subjects table (index i).

    Parameters
    ----------
    terrain : str
        Terrain or control name.
    source : {"human", "trials"}
        ``"human"``: the analysed window (``load_human``); ``"trials"``: the trial files'
        longer window (``load_trials``, subject means).
    column : str
        ``speed_mps`` (m/s), or ``time_s`` / ``footfall_time_s``, etc.

    Examples
    --------
    >>> speed_table("U").shape
    (13, 12)
    """
    data = {"human": load_human, "trials": load_trials}[source]()
    return data[data.terrain == terrain].pivot(index="i", columns="subject", values=column)


def overall_speed(terrain: str) -> pd.Series:
    """Each subject's overall speed: mean of the footfall speeds in the analysed window (m/s).

    Reproduces the controls' 1.38 +- 0.10, 1.52 +- 0.13, 1.51 +- 0.12 m/s (paper
    Results, mean +- sd across subjects; the paper truncates 1.528 to 1.52). A
    time-weighted mean (distance / elapsed time) differs by < 0.002 m/s.

    Examples
    --------
    >>> round(float(overall_speed("control1").mean()), 2)
    1.38
    """
    return speed_table(terrain).mean()


def segment_duration(terrain: str) -> pd.Series:
    """Each subject's time from the first to the last footfall of the analysed window (s).

    Examples
    --------
    >>> d = segment_duration("P")
    >>> bool(d.between(9, 15).all())
    True
    """
    t = speed_table(terrain, column="time_s")
    return t.max() - t.min()


def speed_variability(terrain: str) -> pd.Series:
    """Each subject's RMS speed variability (m/s, Fig. 6B).

    Per trial, the root-mean-square deviation of the footfall speeds from that trial's
    mean over the analysed window (ddof 0); then the mean over the subject's trials.

    Examples
    --------
    >>> v = speed_variability("control1")
    >>> bool(0.02 < v.mean() < 0.04)
    True
    """
    lo, hi = speed_table(terrain).index[[0, -1]]
    trials = load_trials(per_trial=True)
    trials = trials[(trials.terrain == terrain) & trials.i.between(lo, hi)]
    rms = trials.groupby(["subject", "trial"]).speed_mps.std(ddof=0)
    return rms.groupby("subject").mean()


def trial_speed_cv(terrain: str) -> pd.Series:
    """Each subject's trial-to-trial coefficient of variation of speed (%).

    Per trial, the mean footfall speed over the analysed window; then the sd (ddof 1)
    over the subject's trials divided by their mean. Paper: 2.4-4.8 % across control
    trials (Results), 2-3 % on a terrain (Results 1).

    Examples
    --------
    >>> cv = trial_speed_cv("control3")
    >>> bool(2 < cv.mean() < 3)
    True
    """
    lo, hi = speed_table(terrain).index[[0, -1]]
    trials = load_trials(per_trial=True)
    trials = trials[(trials.terrain == terrain) & trials.i.between(lo, hi)]
    speed = trials.groupby(["subject", "trial"]).speed_mps.mean().groupby("subject")
    return 100.0 * speed.std() / speed.mean()


def mean_fluctuation(terrain: str, source: str = "human") -> pd.Series:
    """Across-subject mean speed trajectory as percent deviation from its own mean.

    This is the "speed fluctuation" whose extreme the paper reports (Fig. 6C): U +5.68 %
    at i = -1 etc. The mean is over the window of ``source`` (see :func:`speed_table`).

    Examples
    --------
    >>> f = mean_fluctuation("U")
    >>> int(f.abs().idxmax()), round(float(f[-1]), 2)
    (-1, 5.68)
    """
    mean = speed_table(terrain, source).mean(axis=1)
    return 100.0 * (mean / mean.mean() - 1.0)


def max_fluctuation(terrain: str, source: str = "human") -> dict:
    """The largest deviation of :func:`mean_fluctuation`: ``{"value": %, "step": i}``.

    Examples
    --------
    >>> max_fluctuation("D&UD")["step"]
    3
    """
    f = mean_fluctuation(terrain, source)
    step = int(f.abs().idxmax())
    return {"value": float(f[step]), "step": step}


def subject_fluctuation(terrain: str) -> pd.DataFrame:
    """Each subject's speed as percent deviation from that subject's mean (steps x subjects).

    Examples
    --------
    >>> bool(abs(subject_fluctuation("U").mean().max()) < 1e-9)
    True
    """
    speeds = speed_table(terrain)
    return 100.0 * (speeds / speeds.mean() - 1.0)


def anticipation_recovery(terrain: str, n_uneven: int) -> pd.DataFrame:
    """Mean fluctuation (%) of the two steps before and the two after the uneven section.

    Parameters
    ----------
    terrain : str
        Terrain, or a control (then give the ``n_uneven`` of the terrain it is compared with).
    n_uneven : int
        Uneven footfalls (:data:`N_UNEVEN`): anticipation is i = -2, -1; recovery
        i = n_uneven, n_uneven + 1.

    Returns
    -------
    pandas.DataFrame
        Per subject: ``anticipation`` and ``recovery`` (% of the subject's mean speed).

    Examples
    --------
    >>> ar = anticipation_recovery("U", N_UNEVEN["U"])
    >>> bool(ar.anticipation.mean() > 0)      # speeds up before an up-step
    True
    """
    f = subject_fluctuation(terrain)
    return pd.DataFrame({"anticipation": f.loc[-2:-1].mean(),
                         "recovery": f.loc[n_uneven:n_uneven + 1].mean()})


def compare_with_control(values: dict, controls: dict) -> pd.DataFrame:
    """Paired t-tests of each terrain against its control, Bonferroni-corrected.

    Parameters
    ----------
    values, controls : dict of str -> pandas.Series
        Per-subject values of each terrain and of its control (same keys), indexed by
        subject; pairs are the subjects present in both.

    Returns
    -------
    pandas.DataFrame
        Index terrain; ``mean``, ``sd`` (across subjects), ``control_mean``, ``t``, ``p``
        (``scipy.stats.ttest_rel``) and ``p_bonferroni`` (``multipletests``, over all rows).

    Examples
    --------
    >>> v = {t: speed_variability(t) for t in ("U", "D")}
    >>> c = {t: speed_variability("control1") for t in v}
    >>> compare_with_control(v, c).p_bonferroni.lt(0.05).all()
    np.True_
    """
    rows = {}
    for terrain, x in values.items():
        x, c = x.align(controls[terrain], join="inner")
        test = st.ttest_rel(x, c)
        rows[terrain] = {"mean": x.mean(), "sd": x.std(), "control_mean": c.mean(),
                         "t": test.statistic, "p": test.pvalue}
    table = pd.DataFrame.from_dict(rows, orient="index")
    table["p_bonferroni"] = multipletests(table.p, method="bonferroni")[1]
    return table


def anova_by_set(values: dict, method: str = "rm") -> dict:
    """ANOVA of a per-subject measure across the conditions of each experimental set.

    Parameters
    ----------
    values : dict of str -> pandas.Series
        Per-subject values (index subject) of terrains and controls.
    method : {"rm", "oneway"}
        ``"rm"``: repeated-measures ANOVA (statsmodels ``AnovaRM``; subjects missing a
        condition are dropped), as the paper's Results say. ``"oneway"``: between-subjects
        one-way ANOVA (``scipy.stats.f_oneway``), which is what reproduces the paper's
        P-values for sets 2 and 3.

    Returns
    -------
    dict
        ``{set: P}`` for each set 1-3 present in ``values``.

    Examples
    --------
    >>> p = anova_by_set({t: overall_speed(t) for t in ("control2", "P")}, method="oneway")
    >>> round(p[2], 2)
    0.51
    """
    out = {}
    for s in sorted({SET_OF[t] for t in values}):
        table = pd.DataFrame({t: v for t, v in values.items() if SET_OF[t] == s})
        if method == "oneway":
            out[s] = float(st.f_oneway(*[table[c].dropna() for c in table]).pvalue)
            continue
        long = table.dropna().rename_axis("subject").reset_index().melt(
            id_vars="subject", var_name="condition", value_name="y")
        fit = AnovaRM(long, "y", "subject", within=["condition"]).fit()
        out[s] = float(fit.anova_table["Pr > F"].iloc[0])
    return out
