"""Figures of the model against the human data (paper Figs 7-8).

Data: O. Darici and A. D. Kuo, kuo-lab/uneventerrainexperiment (PNAS 2023, Datasets S1-S2),
CC BY 4.0.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ._common import axes_or_new, mark_first_uneven
from .colors import TERRAIN_COLORS


def demeaned_speeds(model, speeds):
    """Model and human speed fluctuations about their own means, as correlated in the paper.

    Parameters
    ----------
    model : array_like
        Model speed per footfall, shape (steps,) (any unit, e.g. sqrt(gL)).
    speeds : array_like
        Human speeds, steps x subjects (e.g. m/s, from :func:`walklib.datasets.human_matrix`).

    Returns
    -------
    model : numpy.ndarray
        ``model - model.mean()``, shape (steps,).
    human : numpy.ndarray
        Each subject's speeds minus that subject's own mean, steps x subjects.

    Examples
    --------
    >>> m, h = demeaned_speeds([1.0, 2.0, 3.0], [[1.0, 10.0], [1.5, 11.0], [2.0, 12.0]])
    >>> m.tolist(), h[:, 1].tolist()
    ([-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0])
    """
    model, speeds = np.asarray(model, float), np.asarray(speeds, float)
    if speeds.ndim != 2 or len(model) != len(speeds):
        raise ValueError(f"model has {len(model)} steps, speeds shape {speeds.shape}: need steps x subjects "
                         "with one row per model step.")
    return model - model.mean(), speeds - speeds.mean(axis=0)


def _rho_text(correlation):
    """``ρ = 0.53 ± 0.11*``: half the 95 % CI, and * when P < 0.05 (the paper's Fig. 7 titles)."""
    half = (correlation.ci95[1] - correlation.ci95[0]) / 2
    return f"ρ = {correlation.rho:.2f} ± {half:.2f}" + ("*" if correlation.p < 0.05 else "")


def plot_model_vs_human(model, speeds, i=None, correlation=None, title=None, axes=None, color="k"):
    """One terrain of the paper's Fig. 7: model speeds (top) against the human mean ± 1 s.d. (bottom).

    Parameters
    ----------
    model : array_like
        Model stride speed per footfall (sqrt(gL)), shape (steps,).
    speeds : array_like
        Human speeds, steps x subjects (m/s), on the same footfalls.
    i : array_like, optional
        Step index of each footfall (0 = first uneven footfall); default ``0 .. steps - 1``.
    correlation : walklib.stats.Correlation, optional
        Shown in the title as rho ± half the 95 % CI, with * when P < 0.05.
    title : str, optional
        Terrain name, put before the correlation.
    axes : pair of Axes, optional
        (top, bottom); default a new figure.
    color : color
        Of the human mean and band.

    Returns
    -------
    numpy.ndarray of Axes
        ``[top, bottom]``. Top: the model per step and its mean (solid line). Bottom:
        the across-subject mean speed, a band of ±1 s.d. across subjects of each
        subject's speed minus that subject's own mean (the fluctuations the model is
        correlated with), and the overall mean speed (solid line).

    Examples
    --------
    >>> axes = plot_model_vs_human([0.47, 0.50, 0.46], [[1.4, 1.3], [1.5, 1.4], [1.3, 1.2]], i=[-1, 0, 1],
    ...                            title="toy")
    >>> axes[0].get_title(), axes[1].get_ylabel()
    ('toy', 'human speed (m/s)')
    """
    model, speeds = np.asarray(model, float), np.asarray(speeds, float)
    _, fluctuation = demeaned_speeds(model, speeds)
    i = np.arange(len(model)) if i is None else np.asarray(i)
    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True, figsize=(4, 4), constrained_layout=True)
    top, bottom = axes
    top.plot(i, model, color="tab:blue", marker="o", markersize=3, label="model")
    top.axhline(model.mean(), color="tab:blue", linewidth=0.8, alpha=0.6)
    mean, sd = speeds.mean(axis=1), fluctuation.std(axis=1, ddof=1)
    bottom.fill_between(i, mean - sd, mean + sd, color=color, alpha=0.25, linewidth=0, label="±1 s.d.")
    bottom.plot(i, mean, color=color, marker="o", markersize=3, label="human mean")
    bottom.axhline(speeds.mean(), color=color, linewidth=0.8, alpha=0.6)
    for ax in axes:
        mark_first_uneven(ax)
    text = [t for t in (title, None if correlation is None else _rho_text(correlation)) if t]
    top.set(ylabel=r"model ($\sqrt{gL}$)", title="  ".join(text))
    top.tick_params(labelbottom=False)
    bottom.set(xlabel="step $i$", ylabel="human speed (m/s)", xlim=top.get_xlim())
    return np.asarray(axes)


def plot_fluctuation_scatter(model, speeds, ax=None, color="k", label=None):
    """The paper's Fig. 8A for one terrain: de-meaned human speeds against de-meaned model speeds.

    Each subject is one thin line through its consecutive steps, with a dot per step;
    the correlation of all the dots is the model-human rho of
    :func:`walklib.stats.model_human_correlation`.

    Parameters
    ----------
    model : array_like
        Model speed per footfall (sqrt(gL)).
    speeds : array_like
        Human speeds, steps x subjects (m/s).
    color : color
    label : str, optional
        Title of the Axes (e.g. the terrain).

    Returns
    -------
    matplotlib.axes.Axes
        One line per subject, plus gray zero lines (``gid="zero"``) through the origin.

    Examples
    --------
    >>> ax = plot_fluctuation_scatter([0.4, 0.5, 0.45], [[1.4, 1.3], [1.5, 1.4], [1.3, 1.2]])
    >>> len([line for line in ax.lines if line.get_gid() != "zero"])     # one per subject
    2
    """
    ax = axes_or_new(ax)
    x, y = demeaned_speeds(model, speeds)
    for k in range(y.shape[1]):
        ax.plot(x, y[:, k], color=color, marker="o", markersize=2.5, linewidth=0.5, alpha=0.6)
    ax.axhline(0, color="0.8", linewidth=0.6, zorder=0, gid="zero")
    ax.axvline(0, color="0.8", linewidth=0.6, zorder=0, gid="zero")
    ax.set(xlabel=r"model fluctuation ($\sqrt{gL}$)", ylabel="human fluctuation (m/s)", title=label or "")
    return ax


def plot_correlation_bars(correlations, ax=None, colors=None, mean_label=True):
    """The paper's Fig. 8B: rho per terrain with its 95 % CI, and the mean across terrains.

    Parameters
    ----------
    correlations : dict of str -> walklib.stats.Correlation
        In the order to draw (e.g. :data:`walklib.reproduce.FIG7_ORDER`).
    colors : dict of str -> color, optional
        Default :data:`TERRAIN_COLORS` (gray for other names).
    mean_label : bool
        Label the dotted mean line with its value (legend).

    Returns
    -------
    matplotlib.axes.Axes
        Bars at x = 0, 1, ... with the terrain names as tick labels, asymmetric error
        bars from ``ci95`` and a * above every bar with P < 0.05.

    Examples
    --------
    >>> from walklib.stats import Correlation
    >>> ax = plot_correlation_bars({"A": Correlation(0.4, (0.3, 0.5), 1e-6, 100),
    ...                             "B": Correlation(0.6, (0.5, 0.7), 1e-9, 100)})
    >>> [round(float(p.get_height()), 2) for p in ax.patches], round(float(ax.lines[-1].get_ydata()[0]), 2)
    ([0.4, 0.6], 0.5)
    """
    ax = axes_or_new(ax, figsize=(5, 3.2))
    colors = TERRAIN_COLORS if colors is None else colors
    names = list(correlations)
    rho = np.array([correlations[n].rho for n in names])
    low, high = (np.array([correlations[n].ci95[k] for n in names]) for k in (0, 1))
    x = np.arange(len(names))
    ax.bar(x, rho, color=[colors.get(n, "0.6") for n in names], width=0.7)
    ax.errorbar(x, rho, yerr=[rho - low, high - rho], fmt="none", ecolor="k", capsize=3, linewidth=1)
    for k, n in enumerate(names):
        if correlations[n].p < 0.05:
            ax.text(k, high[k] + 0.02, "*", ha="center", va="bottom")
    ax.axhline(rho.mean(), color="k", linestyle=":", label=f"mean ρ = {rho.mean():.2f}" if mean_label else None)
    ax.set_xticks(x, names)
    ax.set(ylabel="correlation ρ (model, human)", ylim=(0, max(1.0, high.max() + 0.1)))
    if mean_label:
        ax.legend(fontsize="small", loc="upper right")
    return ax


def plot_log_likelihood_null(ratio, ax=None, bins=30, color="0.6"):
    """Histogram of the shuffled models' log-likelihoods, with the model's own marked.

    Parameters
    ----------
    ratio : walklib.likelihood.LikelihoodRatio
        From :func:`walklib.likelihood.log_likelihood_ratio`; the shuffled (null)
        log-likelihoods are ``ratio.log_likelihood - ratio.llr``.
    bins : int
    color : color
        Of the histogram.

    Returns
    -------
    matplotlib.axes.Axes
        The histogram (one patch per bin) and a vertical line at the model's
        log-likelihood; the title gives the LLR as mean ± s.d. over the shuffles.

    Examples
    --------
    >>> from walklib.likelihood import LikelihoodRatio
    >>> ax = plot_log_likelihood_null(LikelihoodRatio("U", -20.0, np.array([30.0, 36.0, 33.0]), 13), bins=3)
    >>> float(ax.lines[0].get_xdata()[0]), ax.get_title()
    (-20.0, 'U: log-likelihood ratio 33 ± 3 (nats)')
    """
    ax = axes_or_new(ax, figsize=(5, 3.2))
    null = ratio.log_likelihood - np.asarray(ratio.llr, float)
    ax.hist(null, bins=bins, color=color, label=f"{len(null)} shuffled models")
    ax.axvline(ratio.log_likelihood, color="tab:red", linewidth=2, label="model")
    ax.set(xlabel="log-likelihood (nats)", ylabel="shuffled models",
           title=f"{ratio.terrain}: log-likelihood ratio {ratio.mean:.0f} ± {ratio.sd:.0f} (nats)")
    ax.legend(fontsize="small", loc="upper left")
    return ax


def mean_horizon_correlation(rhos):
    """Mean over terrains of the model-human rho at each horizon m (the gray line of Fig. 8C).

    A horizon m at least as long as a terrain's N footfalls is that terrain's full horizon,
    so a terrain with fewer steps contributes its full-horizon rho there (as in
    :func:`walklib.reproduce.reproduce`).

    Parameters
    ----------
    rhos : dict of str -> pandas.Series
        From :func:`walklib.stats.horizon_correlations` (index m, ``attrs["full"]``).

    Returns
    -------
    pandas.Series
        Indexed by m = 2 .. the longest terrain's N, ``attrs["full"]`` the mean full-horizon rho.

    Examples
    --------
    >>> import pandas as pd
    >>> a, b = pd.Series({2: 0.1, 3: 0.5}), pd.Series({2: 0.3})
    >>> a.attrs["full"], b.attrs["full"] = 0.5, 0.7
    >>> mean_horizon_correlation({"a": a, "b": b}).round(2).tolist()
    [0.2, 0.6]
    """
    import pandas as pd
    longest = max(int(r.index.max()) for r in rhos.values())
    mean = {m: float(np.mean([r.get(m, r.attrs["full"]) for r in rhos.values()])) for m in range(2, longest + 1)}
    series = pd.Series(mean, name="mean", dtype=float).rename_axis("horizon")
    series.attrs["full"] = float(np.mean([r.attrs["full"] for r in rhos.values()]))
    return series


def plot_horizon_correlations(rhos, ax=None, colors=None):
    """The paper's Fig. 8C: model-human correlation against the planning horizon m.

    Parameters
    ----------
    rhos : dict of str -> pandas.Series
        From :func:`walklib.stats.horizon_correlations`, one per terrain.
    colors : dict of str -> color, optional
        Default :data:`TERRAIN_COLORS`.

    Returns
    -------
    matplotlib.axes.Axes
        One line per terrain (m = 2 .. N, in the order given), then the mean across
        terrains (:func:`mean_horizon_correlation`) as a thick gray line, and a zero
        line (``gid="zero"``).

    Examples
    --------
    >>> import pandas as pd
    >>> a = pd.Series({2: 0.1, 3: 0.5}); a.attrs["full"] = 0.5
    >>> ax = plot_horizon_correlations({"U": a})
    >>> [line.get_label() for line in ax.lines if line.get_gid() != "zero"]
    ['U', 'mean']
    """
    ax = axes_or_new(ax, figsize=(6, 3.6))
    colors = TERRAIN_COLORS if colors is None else colors
    for name, r in rhos.items():
        ax.plot(r.index, r.to_numpy(), color=colors.get(name), marker="o", markersize=2.5, linewidth=1,
                label=name)
    mean = mean_horizon_correlation(rhos)
    ax.plot(mean.index, mean.to_numpy(), color="0.5", linewidth=3, alpha=0.8, label="mean")
    ax.axhline(0, color="0.8", linewidth=0.6, zorder=0, gid="zero")
    ax.set(xlabel="horizon $m$ (steps)", ylabel="correlation ρ (model, human)")
    ax.legend(fontsize="small", ncol=2, loc="lower right")
    return ax
