"""Figures of the interactive explorers (:mod:`walklib.widgets`), drawn once and updated in place.

Each figure is drawn by the book's own plotting functions (:func:`~walklib.plotting.plot_terrain`,
:func:`~walklib.plotting.plot_plan`, :func:`~walklib.plotting.plot_horizon_sweep`); the
``update_*`` functions then move the data of the lines they drew, so that a change of setting
costs one redraw and no new artists. Lines an explorer updates carry a ``gid``:

- ``"plan"``: a column of the current plan against step i, in its terrain's colour;
- ``"terrain"``: the footfall heights;
- ``"nominal"``: the nominal gait's value of that column (dashed);
- ``"chosen"``: the chosen horizon in the Fig. 4 panels.

Examples
--------
>>> from walklib import plan
>>> axes = plot_plan_panels(plan("U"))
>>> [ax.get_ylabel() for ax in axes][1:]
['stride speed ($\\\\sqrt{gL}$)', 'push-off work ($MgL$)', 'time gain ($\\\\sqrt{L/g}$)']
>>> update_plan_panels(axes, plan("P"))
>>> len(line(axes[1], "plan").get_xdata())        # P has 21 footfalls
21
"""
from __future__ import annotations

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from .colors import TERRAIN_COLORS
from matplotlib.colors import Normalize

from .model import HORIZON_CMAP, _per_step, plot_horizon_sweep, plot_plan, plot_terrain

#: The per-step columns of the terrain explorer's panels, below the terrain, top to bottom.
PLAN_COLUMNS = ("stride_speed", "pushoff_work", "time_gain")
#: Colour of the chosen horizon over the sweep's light-to-dark blues.
CHOSEN_COLOR = "tab:red"
#: The speed of the horizon explorer's panel A (plot_horizon_sweep's default, as in the book).
SWEEP_SPEED = "midstance_speed"
#: A column whose values all stay this close to the nominal gait's (relative to the nominal
#: value, or absolute for the time gain, whose nominal is 0) is rounding noise: its panel says
#: "no change" instead of plotting it (a level terrain, the tight strategy's time gain).
NO_CHANGE_TOL = 1e-9


def line(ax, gid):
    """The (first) line of ``ax`` with this ``gid``.

    Raises
    ------
    LookupError
        If ``ax`` has no such line.
    """
    for artist in ax.lines:
        if artist.get_gid() == gid:
            return artist
    raise LookupError(f"no line with gid {gid!r} in {ax}")


def _nominal(plan, column) -> float:
    """The nominal gait's value of a per-step column (0 time gain)."""
    return {"stride_speed": plan.walker.stride_speed, "pushoff_work": plan.walker.pushoff_work,
            "time_gain": 0.0}[column]


def plot_plan_panels(plan, axes=None):
    """A plan as the terrain explorer shows it: the terrain above its stride speed, push-off work
    and time gain per step, each with the nominal gait dashed. Limits are rounded to tick values.

    Parameters
    ----------
    plan : walklib.Plan
    axes : sequence of 4 Axes, optional
        Top to bottom; default a new figure.

    Returns
    -------
    numpy.ndarray of Axes
        ``[terrain, *PLAN_COLUMNS]``: lines ``gid="terrain"`` (heights, L), ``gid="plan"``
        (the columns, in the units of :data:`walklib.planning.simulate.STEP_COLUMNS`) and
        ``gid="nominal"``; texts ``gid="no-change"`` (see :func:`no_change`).

    Examples
    --------
    >>> from walklib import plan
    >>> axes = plot_plan_panels(plan("U"))
    >>> round(float(line(axes[2], "nominal").get_ydata()[0]), 4)   # nominal push-off work (MgL)
    0.0342
    """
    if axes is None:
        _, axes = plt.subplots(4, 1, sharex=True, figsize=(7, 7), constrained_layout=True)
    axes = np.ravel(axes)
    plot_terrain(plan.terrain, ax=axes[0], gid="terrain")
    axes[0].set_xlabel("")
    plot_plan(plan, PLAN_COLUMNS, axes=axes[1:], gid="plan", color=plan_color(plan))
    for ax, column in zip(axes[1:], PLAN_COLUMNS):
        ax.axhline(_nominal(plan, column), color="0.5", linestyle="--", linewidth=0.9,
                   gid="nominal", label="nominal")
        ax.text(0.5, 0.5, "", transform=ax.transAxes, ha="center", va="center", fontsize=10,
                color="0.3", gid="no-change")
    _mark_no_change(axes, plan)
    _rescale(axes)
    return axes


def no_change(plan, column) -> bool:
    """Whether the plan's ``column`` stays at the nominal value to :data:`NO_CHANGE_TOL`
    everywhere (what is left is rounding noise, not worth a panel).

    Examples
    --------
    >>> from walklib import plan
    >>> no_change(plan("level"), "stride_speed"), no_change(plan("U"), "stride_speed")
    (True, False)
    >>> no_change(plan("level", strategy="tight"), "time_gain")
    True
    """
    nominal = _nominal(plan, column)
    scale = abs(nominal) if nominal else 1.0
    return bool(np.all(np.abs(plan.steps[column].to_numpy(float) - nominal)
                       <= NO_CHANGE_TOL * scale))


def _mark_no_change(axes, plan) -> None:
    """Write "no change" on the panels whose column is rounding noise, and hide its line."""
    for ax, column in zip(axes[1:], PLAN_COLUMNS):
        label = next(t for t in ax.texts if t.get_gid() == "no-change")
        flat = no_change(plan, column)
        label.set_text(f"no change: {column.replace('_', ' ')} stays at the nominal "
                       f"{_nominal(plan, column):.4g}" if flat else "")
        line(ax, "plan").set_visible(not flat)


def _rescale(axes) -> None:
    """Autoscale y to round tick values, so that a small change of the data keeps the limits.
    A panel that says "no change" keeps a fixed span around the nominal value."""
    for ax in axes:
        ax.relim(visible_only=True)
        ax.set_autoscaley_on(True)      # (a "no change" panel's fixed limits turned it off)
        ax.autoscale_view(scaley=False)
    with matplotlib.rc_context({"axes.autolimit_mode": "round_numbers"}):
        for ax in axes:
            ax.autoscale_view(scalex=False)
    for ax in axes[1:]:
        if not line(ax, "plan").get_visible():
            value = line(ax, "nominal").get_ydata()[0]
            span = 0.1 * abs(value) if value else 0.1
            ax.set_ylim(value - span, value + span)


def plan_color(plan):
    """The plan's colour: its terrain's (:data:`~walklib.plotting.TERRAIN_COLORS`), black otherwise.

    Examples
    --------
    >>> from walklib import plan
    >>> plan_color(plan("P")) == TERRAIN_COLORS["P"], plan_color(plan("level"))
    (True, 'k')
    """
    return TERRAIN_COLORS.get(plan.terrain_name, "k")


def update_plan_panels(axes, plan) -> None:
    """Move the lines of :func:`plot_plan_panels` to another plan and rescale the axes (to round
    tick values: a small change of the plan keeps the limits, and the figure can be blitted).

    Examples
    --------
    >>> from walklib import plan
    >>> axes = plot_plan_panels(plan("U"))
    >>> p = plan("D", strategy="reactive")
    >>> update_plan_panels(axes, p)
    >>> bool((line(axes[3], "plan").get_ydata() == p.steps.time_gain).all())
    True
    """
    steps = plan.steps
    line(axes[0], "terrain").set_data(plan.terrain.i, plan.terrain.heights)
    axes[0].set_title(plan.terrain.name)
    for ax, column in zip(axes[1:], PLAN_COLUMNS):
        drawn = line(ax, "plan")
        drawn.set_data(steps.i.to_numpy(), steps[column].to_numpy())
        drawn.set_color(plan_color(plan))
        line(ax, "nominal").set_ydata([_nominal(plan, column)] * 2)
    _mark_no_change(axes, plan)
    _rescale(axes)


def plot_horizon_explorer(table, plans, chosen, axes=None):
    """The paper's Fig. 4 (:func:`~walklib.plotting.plot_horizon_sweep`) with one horizon marked.

    Parameters
    ----------
    table, plans
        From ``horizon_sweep(..., return_plans=True)``.
    chosen : int
        The horizon to mark: its plan drawn in :data:`CHOSEN_COLOR` over panels A and B, and a
        dot at ``m = chosen`` in panels C and D.
    axes : 2 x 2 Axes, optional

    Returns
    -------
    numpy.ndarray of Axes
        ``[A, B, C, D]``; the marks are the lines with ``gid="chosen"``.

    Examples
    --------
    >>> from walklib.planning.sweep import horizon_sweep
    >>> table, plans = horizon_sweep("U", horizons=[2, 4, 8], return_plans=True, progress=False)
    >>> axes = plot_horizon_explorer(table, plans, 4)
    >>> list(line(axes[2], "chosen").get_xdata())
    [4]
    """
    axes = plot_horizon_sweep(table, plans, speed=SWEEP_SPEED, axes=axes)
    style = {"color": CHOSEN_COLOR, "gid": "chosen", "zorder": 5}
    for ax in axes[:2]:
        ax.plot([], [], linewidth=2.2, marker="o", markersize=3.5, label="chosen $m$", **style)
    for ax in axes[2:]:
        ax.plot([], [], linestyle="none", marker="o", markersize=9, markerfacecolor="none",
                markeredgewidth=2, **style)
    update_horizon_explorer(axes, table, plans, chosen)
    return axes


def add_horizon(axes, table, plans, m) -> None:
    """Add horizon ``m``, planned after :func:`plot_horizon_explorer` drew the others, to its
    axes: its speeds and push-off works in panels A and B (coloured by its place between the
    table's shortest and longest horizons, as the colour bar), and panels C and D drawn again
    from ``table``; the limits follow.

    Examples
    --------
    >>> from walklib.planning.sweep import horizon_sweep
    >>> table, plans = horizon_sweep("U", horizons=[2, 8], return_plans=True, progress=False)
    >>> axes = plot_horizon_explorer(table, plans, 8)
    >>> table, plans = horizon_sweep("U", horizons=[2, 4, 8], return_plans=True, progress=False)
    >>> add_horizon(axes, table, plans, 4)
    >>> list(axes[2].lines[0].get_xdata())
    [2, 4, 8]
    >>> [ln.get_label() for ln in axes[0].lines if ln.get_label().startswith("$m$")]
    ['$m$ = 2', '$m$ = 8', '$m$ = 4']
    """
    norm = Normalize(table.horizon.min(), table.horizon.max())
    for ax, column in zip(axes[:2], (SWEEP_SPEED, "pushoff_work")):
        _per_step(ax, plans[m], column, color=HORIZON_CMAP(norm(m)), label=f"$m$ = {m}")
    for ax, column in zip(axes[2:], ("work_per_step", "corr_full")):
        ax.lines[0].set_data(table.horizon, table[column])
    for ax in axes:
        ax.relim()
        ax.autoscale_view()


def update_horizon_explorer(axes, table, plans, chosen) -> None:
    """Mark another horizon on the axes of :func:`plot_horizon_explorer` (limits are kept).

    Examples
    --------
    >>> from walklib.planning.sweep import horizon_sweep
    >>> table, plans = horizon_sweep("U", horizons=[2, 4, 8], return_plans=True, progress=False)
    >>> axes = plot_horizon_explorer(table, plans, 4)
    >>> update_horizon_explorer(axes, table, plans, 8)
    >>> list(line(axes[3], "chosen").get_xdata())
    [8]
    """
    steps = plans[chosen].steps
    for ax, name in zip(axes[:2], (SWEEP_SPEED, "pushoff_work")):
        line(ax, "chosen").set_data(steps.i.to_numpy(), steps[name].to_numpy())
    row = table.loc[table.horizon == chosen].iloc[0]
    for ax, name in zip(axes[2:], ("work_per_step", "corr_full")):
        line(ax, "chosen").set_data([chosen], [row[name]])
