"""Finite horizons on every terrain, and the persistence that explains them (the book's Fig. 4 extras).

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from walklib.horizon_thresholds import carried_energy
>>> ax = plot_carried_energy(carried_energy(n_steps=10))
>>> ax.get_yscale()
'log'
"""
from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.ticker import MaxNLocator

from ._common import axes_or_new
from .colors import terrain_color

#: gid of the threshold lines, so tests and readers can find them.
THRESHOLD = "threshold"


def plot_horizon_terrains(sweeps, rho_threshold=0.9, axes=None):
    """Every terrain's finite horizons against the full horizon: correlation and excess work vs m.

    Parameters
    ----------
    sweeps : walklib.horizon_thresholds.TerrainSweeps
    rho_threshold : float
        Drawn as a dashed line (``gid="threshold"``) in the correlation panel.
    axes : (Axes, Axes), optional

    Returns
    -------
    (Axes, Axes)
        Correlation with the full horizon, and work above the full-horizon optimum (%, log
        scale), against the horizon m: one line per terrain, in the order of the tables.

    Examples
    --------
    >>> from walklib.horizon_thresholds import terrain_sweeps
    >>> left, right = plot_horizon_terrains(terrain_sweeps(("U",), horizons=[2, 3, 4]))
    >>> [line.get_label() for line in right.lines]
    ['U']
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(8.8, 3.4), layout="constrained")
    corr_ax, work_ax = axes
    for name in sweeps.corr.index:
        style = dict(color=terrain_color(name), marker="o", markersize=3, linewidth=1.2, label=name)
        corr_ax.plot(sweeps.corr.columns, sweeps.corr.loc[name].to_numpy(), **style)
        excess = sweeps.excess_percent.loc[name]
        keep = excess.to_numpy() > 0  # a horizon that sees the whole walk has no excess to draw
        work_ax.plot(excess.index[keep], excess.to_numpy()[keep], **style)
    corr_ax.axhline(rho_threshold, color="0.5", linestyle="--", linewidth=1, gid=THRESHOLD)
    corr_ax.set(xlabel="horizon $m$ (steps)", ylabel=r"correlation $\rho$ with full horizon",
                ylim=(-1.05, 1.05))
    work_ax.set_yscale("log")
    work_ax.set(xlabel="horizon $m$ (steps)", ylabel="work above full horizon (%)")
    for ax in axes:
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    corr_ax.legend(fontsize="small", ncol=2, loc="lower right")
    return corr_ax, work_ax


def plot_carried_energy(table, threshold=0.01, ax=None):
    """Momentum persistence: the fractions of a speed perturbation's momentum and energy left after n steps.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`walklib.horizon_thresholds.carried_energy` (``step``, ``momentum``, ``energy``).
    threshold : float
        Energy fraction drawn as a dashed line (``gid="threshold"``).

    Returns
    -------
    matplotlib.axes.Axes
        Lines: momentum fraction, energy fraction, then the threshold.
    """
    ax = axes_or_new(ax, figsize=(5, 3.2))
    ax.plot(table.step, table.momentum, marker="o", markersize=3, color="k", label="momentum $c^n$")
    ax.plot(table.step, table.energy, marker="s", markersize=3, color="tab:red",
            label=r"energy $c^{2n}$ of $\Delta v$")
    ax.axhline(threshold, color="0.5", linestyle="--", linewidth=1, gid=THRESHOLD,
               label=f"{100 * threshold:g} %")
    ax.set_yscale("log")
    ax.set(xlabel="steps after the perturbation $n$", ylabel="fraction left")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.legend(fontsize="small")
    return ax
