"""Matplotlib figures of walklib's results: terrains, plans, stance motion and horizon sweeps.

Every function draws into the Axes it is given (or makes new ones) and returns
them; none calls ``plt.show()``. Per-step quantities are plotted against the
paper's step index ``i`` (0 = first uneven footfall, marked by a dashed line).

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from walklib import plan
>>> axes = plot_plan(plan("U"))
>>> len(axes)
3
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import ListedColormap, Normalize

from . import stepmap
from .walker import Walker

#: Axis labels (with units) of the per-step columns of a plan.
LABELS = {
    "height": "height $b_i$ ($L$)",
    "delta": r"landing angle $\delta_i$ (rad)",
    "pushoff_impulse": r"push-off impulse ($\sqrt{gL}$)",
    "pushoff_work": "push-off work ($MgL$)",
    "collision_work": "collision work ($MgL$)",
    "step_time": r"step time ($\sqrt{L/g}$)",
    "midstance_speed": r"mid-stance speed $v_i$ ($\sqrt{gL}$)",
    "stride_speed": r"stride speed ($\sqrt{gL}$)",
    "time_gain": r"time gain ($\sqrt{L/g}$)",
}
_FIRST_UNEVEN = "first-uneven"  # gid of the dashed i = 0 line, so it is drawn once per Axes
#: Horizon colours, light (short) to dark (long): the upper 70 % of matplotlib's Blues.
HORIZON_CMAP = ListedColormap(plt.cm.Blues(np.linspace(0.3, 1.0, 256)), name="horizons")


def _axes(ax, **figure):
    return plt.subplots(**figure)[1] if ax is None else ax


def _per_step(ax, plan, column, **style):
    """One plan's column against step index i, dots joined by lines; marks i = 0 once."""
    style = {"marker": "o", "markersize": 3, **style}
    (line,) = ax.plot(plan.steps.i, plan.steps[column], **style)
    if not any(child.get_gid() == _FIRST_UNEVEN for child in ax.lines):
        ax.axvline(0, color="0.6", linestyle="--", linewidth=0.8, gid=_FIRST_UNEVEN)
    ax.set_ylabel(LABELS.get(column, column))
    return line


def plot_terrain(terrain, ax=None, **style):
    """Footfall heights of a terrain as steps against the step index i.

    Examples
    --------
    >>> from walklib import Terrain
    >>> ax = plot_terrain(Terrain.named("P"))
    >>> ax.get_ylabel()
    'height $b_i$ ($L$)'
    """
    ax = _axes(ax)
    ax.step(terrain.i, terrain.heights, where="mid", **{"color": "0.3", **style})
    ax.set(xlabel="step $i$", ylabel=LABELS["height"], title=terrain.name)
    return ax


def plot_plan(plan, what=("midstance_speed", "time_gain", "pushoff_work"), axes=None, **style):
    """Stacked panels of per-step quantities of a plan against step i (like the paper's Fig. 2).

    Parameters
    ----------
    plan : walklib.Plan
    what : sequence of str
        Columns of ``plan.steps``, one panel each, top to bottom.
    axes : sequence of Axes, optional
        One per column; pass the returned axes again to overlay another plan.
    **style
        Passed to ``Axes.plot`` (for example ``label``, ``color``).

    Returns
    -------
    numpy.ndarray of Axes

    Examples
    --------
    >>> from walklib import plan
    >>> axes = plot_plan(plan("P"), what=("midstance_speed",))
    >>> axes[0].get_xlabel()
    'step $i$'
    """
    if axes is None:
        _, axes = plt.subplots(len(what), 1, sharex=True, figsize=(6, 1.8 * len(what) + 0.6), squeeze=False)
    axes = np.ravel(axes)
    for ax, column in zip(axes, what):
        _per_step(ax, plan, column, **style)
    axes[-1].set_xlabel("step $i$")
    return axes


def plot_strategies(plans, what=("midstance_speed", "time_gain", "pushoff_work"), axes=None):
    """Several plans overlaid on the same panels, labelled with strategy (or horizon) and work change.

    Examples
    --------
    >>> from walklib import plan
    >>> axes = plot_strategies([plan("U"), plan("U", strategy="reactive")], what=("pushoff_work",))
    >>> [t.get_text() for t in axes[0].get_legend().get_texts()]
    ['min-work (+9.8% work)', 'reactive (+16.4% work)']
    """
    for p in plans:
        name = p.strategy if p.horizon is None else f"horizon m={p.horizon}"
        axes = plot_plan(p, what, axes, label=f"{name} ({p.work_change_percent:+.1f}% work)")
    axes[0].legend(fontsize="small")
    return axes


def plot_step_map(walker=None, impulses=None, deltas=(0.0,), ax=None, speeds=None):
    """The step-to-step map: next mid-stance speed against this one, for push-offs and landing angles.

    Draws one curve per (impulse, delta) pair and the identity line; a curve
    crosses the identity at a fixed point (a steady gait). Curves stop where
    the walker falls back before mid-stance.

    Examples
    --------
    >>> ax = plot_step_map(impulses=[0.2, 0.26], deltas=[0.0])
    >>> len(ax.lines)          # two curves and the identity
    3
    """
    walker = walker or Walker()
    impulses = [walker.pushoff_impulse] if impulses is None else impulses
    speeds = np.linspace(0.05, 0.8, 200) if speeds is None else np.asarray(speeds)
    ax = _axes(ax)
    for impulse in impulses:
        for delta in deltas:
            nxt = stepmap.step(speeds, impulse, delta, walker.alpha).next_midstance_speed
            ax.plot(speeds, nxt, label=f"$P$ = {impulse:.3f}, $\\delta$ = {delta:+.3f}")
    ax.plot(speeds, speeds, color="0.6", linestyle=":", label="$v_{i+1} = v_i$")
    ax.set(xlabel=r"mid-stance speed $v_i$ ($\sqrt{gL}$)", ylabel=r"next mid-stance speed $v_{i+1}$ ($\sqrt{gL}$)")
    ax.legend(fontsize="small")
    return ax


def plot_stance(trajectory, ax=None, legs_every=6):
    """Centre-of-mass path and stance legs of a :func:`walklib.stance.stance_trajectory`, over the ground.

    The feet are recovered from the COM and the leg angle (the leg has unit
    length); the ground is drawn as a level tread under each footfall.

    Examples
    --------
    >>> from walklib import plan
    >>> from walklib.stance import stance_trajectory
    >>> ax = plot_stance(stance_trajectory(plan("U")))
    >>> ax.get_aspect()
    1.0
    """
    ax = _axes(ax, figsize=(9, 2.6))
    x, y, theta = (trajectory[c].to_numpy() for c in ("com_x", "com_y", "leg_angle"))
    foot_x, foot_y = x - np.sin(theta), y - np.cos(theta)
    feet = np.unique(np.round(np.column_stack([foot_x, foot_y]), 9), axis=0)
    half = np.mean(np.diff(feet[:, 0])) / 2 if len(feet) > 1 else 0.4  # tread half-width beyond the end feet
    ground_x = np.concatenate([[feet[0, 0] - half], feet[:, 0], [feet[-1, 0] + half]])
    ground_y = np.concatenate([feet[:1, 1], feet[:, 1], feet[-1:, 1]])
    ax.step(ground_x, ground_y, where="mid", color="0.3", label="ground")
    for k in range(0, len(x), legs_every):
        ax.plot([foot_x[k], x[k]], [foot_y[k], y[k]], color="tab:blue", alpha=0.25, linewidth=0.8)
    ax.plot(x, y, color="tab:red", label="centre of mass")
    ax.set(xlabel="forward position ($L$)", ylabel="height ($L$)", aspect="equal")
    ax.legend(fontsize="small", loc="lower right")
    return ax


def _vs_horizon(ax, table, column, reference=None, reference_label=None):
    ax.plot(table.horizon, table[column], marker="o", color="k")
    if reference is not None:
        ax.axhline(reference, color="0.6", linestyle="--", label=reference_label)
        ax.legend(fontsize="small")
    ax.set_xlabel("horizon $m$ (steps)")


def plot_horizon_sweep(table, plans=None, horizons=None, speed="midstance_speed", axes=None):
    """The paper's Fig. 4: finite-horizon plans compared with the full horizon.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`walklib.sweep.horizon_sweep`.
    plans : dict, optional
        ``{m: Plan, "full": Plan}`` from ``horizon_sweep(..., return_plans=True)``.
        With plans, panels A and B show speed and push-off work per step for
        each horizon (light to dark) and the full horizon (gray).
    horizons : sequence of int, optional
        Which horizons to draw in panels A and B; default all in ``plans``.
    speed : str
        The speed column of panel A.

    Returns
    -------
    numpy.ndarray of Axes
        ``[A, B, C, D]`` with plans, ``[C, D]`` without: C is work per step
        against m, D the correlation of the speeds with the full horizon.

    Examples
    --------
    >>> from walklib.sweep import horizon_sweep
    >>> table = horizon_sweep("U", horizons=[2, 4], progress=False)
    >>> len(plot_horizon_sweep(table))
    2
    """
    n_panels = 2 if plans is None else 4
    if axes is None:
        _, axes = plt.subplots(n_panels // 2, 2, figsize=(9, 3.2 * n_panels // 2), squeeze=False,
                               constrained_layout=True)
    axes = np.ravel(axes)
    full = None if plans is None else plans.get("full")
    if plans is not None:
        horizons = sorted(m for m in plans if m != "full") if horizons is None else list(horizons)
        norm = Normalize(min(horizons), max(horizons))
        for column, ax in zip((speed, "pushoff_work"), axes[:2]):
            if full is not None:
                _per_step(ax, full, column, color="0.6", linewidth=3, label="full horizon")
            for m in horizons:
                _per_step(ax, plans[m], column, color=HORIZON_CMAP(norm(m)), label=f"$m$ = {m}")
            ax.set_xlabel("step $i$")
        axes[0].figure.colorbar(ScalarMappable(norm, HORIZON_CMAP), ax=list(axes[:2]), label="horizon $m$")
    ref = None if full is None else full.total_work / len(full.steps)
    _vs_horizon(axes[-2], table, "work_per_step", ref, "full horizon")
    axes[-2].set_ylabel("work per step ($MgL$)")
    _vs_horizon(axes[-1], table, "corr_full", 0.9, r"$\rho = 0.9$")
    axes[-1].set_ylabel("correlation with full horizon")
    for ax, letter in zip(axes, "ABCD" if plans is not None else "CD"):
        ax.set_title(letter, loc="left", fontweight="bold")
    return axes


#: Axis labels (with units) of the columns of :func:`walklib.datasets.load_human`.
HUMAN_LABELS = {"time_s": "time $t$ (s)", "i": "step $i$", "speed_mps": "speed (m/s)"}
#: The credit that every figure of the human data must carry (CC BY 4.0).
HUMAN_CREDIT = "Data: O. Darici and A. D. Kuo, kuo-lab/uneventerrainexperiment (CC BY 4.0)"
_CONTROL_TITLES = {"control1": "Control (set 1)", "control2": "Control (set 2)", "control3": "Control (set 3)"}


def _human_terrain(human, terrain):
    """The rows of one terrain of a :func:`walklib.datasets.load_human` table; an error if there are none."""
    rows = human[human.terrain == terrain]
    if rows.empty:
        raise ValueError(f"No rows for terrain {terrain!r}; the table has {sorted(human.terrain.unique())}.")
    return rows


def _mark_first_uneven(ax):
    if not any(child.get_gid() == _FIRST_UNEVEN for child in ax.lines):
        ax.axvline(0, color="0.6", linestyle="--", linewidth=0.8, gid=_FIRST_UNEVEN)


def human_speed_profile(human, terrain):
    """Across-subject statistics per step of one terrain, as drawn by :func:`plot_human_speeds`.

    Parameters
    ----------
    human : pandas.DataFrame
        From :func:`walklib.datasets.load_human`.
    terrain : str
        A value of its ``terrain`` column, e.g. ``"U"`` or ``"control1"``.

    Returns
    -------
    pandas.DataFrame
        Indexed by step ``i``, columns ``time_s`` (mean footfall time, s),
        ``mean`` (mean speed across subjects, m/s), ``sd_total`` (s.d. across
        subjects of the speeds, m/s), ``sd_fluctuation`` (s.d. across subjects
        of each subject's speed minus that subject's mean speed over the
        terrain's steps, m/s) and ``subjects`` (how many).

    Examples
    --------
    >>> from walklib.datasets import load_human
    >>> profile = human_speed_profile(load_human(), "U")
    >>> list(profile.columns), int(profile.subjects.iloc[0])
    (['time_s', 'mean', 'sd_total', 'sd_fluctuation', 'subjects'], 12)
    """
    rows = _human_terrain(human, terrain)
    fluctuation = rows.speed_mps - rows.groupby("subject").speed_mps.transform("mean")
    by_step = rows.assign(fluctuation=fluctuation).groupby("i")
    return by_step.agg(time_s=("time_s", "mean"), mean=("speed_mps", "mean"), sd_total=("speed_mps", "std"),
                       sd_fluctuation=("fluctuation", "std"), subjects=("subject", "nunique"))


def plot_human_subjects(human, terrain, ax=None, x="time_s", **style):
    """Each subject's speed per footfall on one terrain (mean over the subject's trials), one line each.

    Like the upper panels of the paper's Fig. 5. Subjects walk at their own
    self-selected speeds, so the lines are offset from each other.

    Parameters
    ----------
    human : pandas.DataFrame
        From :func:`walklib.datasets.load_human`.
    terrain : str
        A value of its ``terrain`` column.
    x : {"time_s", "i"}
        Plot against time (s, 0 at the first uneven footfall), or step index.
    **style
        Passed to ``Axes.plot``.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> from walklib.datasets import load_human
    >>> ax = plot_human_subjects(load_human(), "D&UD")
    >>> len([line for line in ax.lines if line.get_gid() != "first-uneven"])  # 11 subjects in the files
    11
    """
    ax = _axes(ax)
    style = {"marker": "o", "markersize": 2, "linewidth": 0.8, "alpha": 0.8, **style}
    for subject, rows in _human_terrain(human, terrain).groupby("subject"):
        rows = rows.sort_values("i")
        ax.plot(rows[x], rows.speed_mps, label=f"subject {subject}", **style)
    _mark_first_uneven(ax)
    ax.set(xlabel=HUMAN_LABELS[x], ylabel=HUMAN_LABELS["speed_mps"], title=_CONTROL_TITLES.get(terrain, terrain))
    return ax


def plot_human_speeds(human, terrain, ax=None, x="time_s", color="k"):
    """Across-subject mean speed per footfall on one terrain, with two ±1 s.d. bands.

    Like the lower panels of the paper's Fig. 5: the light band is the s.d.
    across subjects of the speeds themselves (total variability, including
    the subjects' different overall speeds), the dark band the s.d. of the
    fluctuations about each subject's own mean speed. Both are centred on the
    mean; the numbers are those of :func:`human_speed_profile`.

    Parameters
    ----------
    human : pandas.DataFrame
        From :func:`walklib.datasets.load_human`.
    terrain : str
        A value of its ``terrain`` column.
    x : {"time_s", "i"}
        Plot against mean footfall time (s), or step index.
    color : color
        Of the mean line and both bands.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> from walklib.datasets import load_human
    >>> ax = plot_human_speeds(load_human(), "P", x="i")
    >>> [c.get_label() for c in ax.collections]
    ['±1 s.d. (speeds)', '±1 s.d. (fluctuations)']
    """
    ax = _axes(ax)
    profile = human_speed_profile(human, terrain)
    where = profile.index.to_numpy() if x == "i" else profile[x].to_numpy()
    for sd, alpha, label in ((profile.sd_total, 0.15, "±1 s.d. (speeds)"),
                             (profile.sd_fluctuation, 0.35, "±1 s.d. (fluctuations)")):
        ax.fill_between(where, profile["mean"] - sd, profile["mean"] + sd, color=color, alpha=alpha,
                        linewidth=0, label=label)
    ax.plot(where, profile["mean"], color=color, marker="o", markersize=3, label="mean")
    _mark_first_uneven(ax)
    ax.set(xlabel=HUMAN_LABELS[x], ylabel=HUMAN_LABELS["speed_mps"], title=_CONTROL_TITLES.get(terrain, terrain))
    return ax


def plot_human_terrains(human, terrains, x="time_s", axes=None):
    """The paper's Fig. 5 for several terrains: subjects above, mean ± s.d. below, one column each.

    Parameters
    ----------
    human : pandas.DataFrame
        From :func:`walklib.datasets.load_human`.
    terrains : sequence of str
        Values of its ``terrain`` column, one column of panels each.
    x : {"time_s", "i"}
    axes : array of Axes, optional
        Shape ``(2, len(terrains))``.

    Returns
    -------
    numpy.ndarray of Axes
        Shape ``(2, len(terrains))``: row 0 from :func:`plot_human_subjects`,
        row 1 from :func:`plot_human_speeds`. Each row shares its speed axis.

    Examples
    --------
    >>> from walklib.datasets import load_human
    >>> plot_human_terrains(load_human(), ["control2", "P"]).shape
    (2, 2)
    """
    if axes is None:
        _, axes = plt.subplots(2, len(terrains), figsize=(2.6 * len(terrains) + 1, 5), squeeze=False,
                               sharey="row", constrained_layout=True)
    axes = np.asarray(axes).reshape(2, len(terrains))
    for column, terrain in enumerate(terrains):
        plot_human_subjects(human, terrain, ax=axes[0, column], x=x)
        plot_human_speeds(human, terrain, ax=axes[1, column], x=x)
        axes[0, column].set_xlabel("")
        axes[1, column].set_title("")
        if column:
            axes[0, column].set_ylabel("")
            axes[1, column].set_ylabel("")
    return axes


# --- The model against the human data (paper Figs 7-8) -----------------------------------------

#: One colour per terrain, shared by the figures of the model against the human data (Fig. 8).
TERRAIN_COLORS = dict(zip(("U", "D", "P", "UD", "D&UD", "C1", "C2"), plt.cm.tab10.colors))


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
        _mark_first_uneven(ax)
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
    ax = _axes(ax)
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
    ax = _axes(ax, figsize=(5, 3.2))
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
    ax = _axes(ax, figsize=(5, 3.2))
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
    ax = _axes(ax, figsize=(6, 3.6))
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
