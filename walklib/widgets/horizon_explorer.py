"""HorizonExplorer: slide the planning horizon and watch the paper's Fig. 4 panels follow."""
from __future__ import annotations

import html

import ipywidgets as widgets

from ..model.terrain import TERRAIN_NAMES, Terrain
from ..planning import sweep
from ..planning.horizon import check_horizon
from ..planning.plan import plan
from ..plotting.explorers import (add_horizon, line, plot_horizon_explorer,
                                  update_horizon_explorer)
from ._base import SETTING_ERRORS, Explorer, from_browser, new_figure

#: Default longest horizon of the sweep: the whole walk, up to this many steps (a sweep plans
#: every horizon up to it, each receding over the whole walk; beyond, horizons gain nothing).
DEFAULT_MAX_HORIZON = 30
#: A sweep of at most this many window steps (:func:`~walklib.planning.sweep.sweep_cost`; about
#: 0.5 s here) is made whole when the explorer opens: every paper terrain. A longer one opens
#: with :data:`FIRST_VIEW_HORIZONS` horizons only, and plans the others on demand.
EAGER_SWEEP_STEPS = 20_000
#: How many horizons a long terrain's first view plans: the one shown, the shortest, the
#: longest, and then 4, 8, 16, ... steps while they fit.
FIRST_VIEW_HORIZONS = 5


def first_view_horizons(shown: int, last: int, count: int = FIRST_VIEW_HORIZONS) -> list[int]:
    """The horizons a long terrain's first view plans, in order: ``shown``, 2, ``last``, then
    4, 8, 16, ... up to ``count`` of them (the colour scale then spans 2 .. ``last`` at once).

    Examples
    --------
    >>> first_view_horizons(8, 30)
    [8, 2, 30, 4, 16]
    >>> first_view_horizons(3, 3)
    [3, 2]
    """
    order = [shown, 2, last] + [2 ** k for k in range(2, max(2, last.bit_length()))]
    chosen: list[int] = []
    for m in order:
        if 2 <= m <= last and m not in chosen and len(chosen) < count:
            chosen.append(m)
    return chosen


def summary_text(table, plans, m: int) -> str:
    """What horizon ``m`` costs against the full horizon, and how alike their speeds are (HTML).

    Examples
    --------
    >>> from walklib.planning.sweep import horizon_sweep
    >>> table, plans = horizon_sweep("P", horizons=[8], return_plans=True, progress=False)
    >>> print(summary_text(table, plans, 8))  # doctest: +ELLIPSIS
    Horizon <b>m = 8</b> on P: work per step <b>0.0363</b> MgL, +0.16 % above the full
    horizon's 0.0363 MgL; ... <b>ρ = 0.961</b>.
    """
    row = table.loc[table.horizon == m].iloc[0]
    full = plans["full"]
    per_step = full.total_work / len(full.steps)
    n = len(full.steps)
    note = f" (m &ge; {n} = N steps is the full horizon)" if m >= n else ""
    return (f"Horizon <b>m = {m}</b> on {html.escape(str(full.terrain_name))}: work per step "
            f"<b>{row.work_per_step:.4f}</b> MgL, {100 * (row.work_per_step / per_step - 1):+.2f} "
            "% above the full horizon's "
            f"{per_step:.4f} MgL; correlation of its speeds with the full horizon "
            f"<b>ρ = {row.corr_full:.3f}</b>{note}.")


class HorizonExplorer(Explorer):
    """The paper's Fig. 4 for one terrain, with a terrain choice and a slider for the horizon m.

    When the explorer is made (and when another terrain is chosen) it plans the terrain once
    for every horizon 2 .. ``max_horizon`` (as :func:`~walklib.planning.sweep.horizon_sweep`,
    about 0.1 s for the Pyramid) and draws the four panels; moving the slider picks that
    horizon's plan and redraws only its marks. A long terrain, whose sweep would cost more
    than :data:`EAGER_SWEEP_STEPS` window steps (n = 400 footfalls: about 5 s), opens with
    :data:`FIRST_VIEW_HORIZONS` horizons planned (:func:`first_view_horizons`); a horizon the
    slider reaches is planned then (the busy sign shows), and the "plan every horizon" button
    plans the rest. Each horizon's plan is the one the whole sweep makes.

    Parameters
    ----------
    terrain : str or Terrain
        One of the paper's terrains (:data:`walklib.TERRAIN_NAMES`) or a terrain of your own (it
        joins the ``terrain`` choice under its name).
    horizon : int
        The horizon first shown (steps).
    max_horizon : int, optional
        Longest horizon of the sweep and the slider, capped at N, the terrain's length (the
        full horizon); default N up to :data:`DEFAULT_MAX_HORIZON`.

    Controls
    --------
    ``terrain`` and ``horizon`` (the horizon m, steps). ``plan`` is the receding-horizon plan
    with that m, ``walklib.plan(terrain, strategy="horizon", horizon=m)``.

    Examples
    --------
    >>> explorer = HorizonExplorer("U", horizon=4)
    >>> explorer.controls["horizon"].value = 13
    >>> explorer.plan.horizon, explorer.controls["horizon"].max
    (13, 13)
    >>> HorizonExplorer("U", max_horizon=10**6).controls["horizon"].max    # N = 13
    13
    >>> from walklib import Terrain
    >>> long = HorizonExplorer(Terrain.from_heights([0.05] * 400))        # N = 412
    >>> sorted(m for m in long.plans if m != "full")
    [2, 4, 8, 16, 30]
    >>> long.controls["horizon"].value = 12                             # planned now
    >>> long.plan.horizon, len(long.table)
    (12, 6)
    """

    def __init__(self, terrain="P", horizon: int = 8, max_horizon: int | None = None):
        super().__init__(new_figure(8.4, 6.2))
        terrain = Terrain.named(terrain) if isinstance(terrain, str) else terrain
        if not isinstance(terrain, Terrain):
            raise TypeError(f"terrain must be a terrain's name or a Terrain, got {terrain!r}.")
        self._max_horizon = None if max_horizon is None else check_horizon(max_horizon)
        check_horizon(horizon)
        self._own = terrain if terrain.name not in TERRAIN_NAMES else None
        names = list(TERRAIN_NAMES) + ([terrain.name] if self._own is not None else [])
        wide = {"description_width": "initial"}
        self._observe("terrain", widgets.Dropdown(options=names, value=terrain.name,
                                                  description="terrain", style=wide))
        self._observe("horizon", widgets.IntSlider(
            value=2, min=2, max=2, continuous_update=True,
            description="horizon m (steps)", style=wide,
            layout=widgets.Layout(width="28em", max_width="100%")))
        self.all_button = widgets.Button(description="plan every horizon",
                                         layout=widgets.Layout(width="auto"))
        self.all_button.add_class("walklib-plan-all")
        self.all_button.on_click(lambda _: self._request(self.plan_every_horizon))
        self._sweep(terrain, horizon)
        self.children = [
            self.notice,
            widgets.HBox([self.controls["terrain"], self.controls["horizon"], self.reset_button,
                          self.all_button, self.status],
                         layout=widgets.Layout(flex_flow="row wrap", align_items="center")),
            self.message, self.image.widget, self.summary]
        self._ready()

    def _last(self, terrain: Terrain) -> int:
        n = len(terrain)
        last = min(n, DEFAULT_MAX_HORIZON) if self._max_horizon is None else min(
            self._max_horizon, n)
        if last < 2:
            raise ValueError(f"max_horizon must be at least 2 steps, got {self._max_horizon!r}.")
        return last

    def _sweep(self, terrain: Terrain, horizon: int) -> None:
        """Plan the horizons of the first view on ``terrain`` (all of them if the sweep is
        short) and draw the figure anew (new axes)."""
        last = self._last(terrain)
        shown = min(max(horizon, 2), last)
        every = range(2, last + 1)
        if sweep.sweep_cost(len(terrain), every).steps <= EAGER_SWEEP_STEPS:
            horizons = list(every)
        else:
            horizons = first_view_horizons(shown, last)
        self._full = plan(terrain)
        self.plans, self._rows = {"full": self._full}, {}
        for m in horizons:
            self._add_horizon(m)
        slider = self.controls["horizon"]
        with self.holding():
            slider.max = max(last, slider.min)
            slider.value = shown
        self._replot()

    def _add_horizon(self, m: int) -> None:
        """Plan horizon ``m`` (as the whole sweep does) and add it to ``plans`` and ``table``."""
        self.plans[m] = sweep.horizon_plan(self._full, m)
        self._rows[m] = sweep.sweep_row(self.plans[m], self._full)
        self.table = sweep.sweep_table(self._rows[k] for k in sorted(self._rows))

    def _missing(self) -> list[int]:
        """The horizons of the slider not planned yet."""
        return [m for m in range(2, self.controls["horizon"].max + 1) if m not in self.plans]

    def _replot(self) -> None:
        """Draw the four panels anew for the horizons planned (new axes), and the plan shown."""
        self.figure.clear()
        self.image.relayout()
        m = self.controls["horizon"].value
        self._axes = plot_horizon_explorer(self.table, self.plans, m, self.figure.subplots(2, 2))
        self._marks = [line(ax, "chosen") for ax in self._axes]
        self._drawn = set(self._rows)
        self.plan = self._compute()
        self._redraw()

    def plan_every_horizon(self) -> None:
        """Plan the horizons not planned yet (the "plan every horizon" button) and redraw."""
        missing = self._missing()
        if not missing:
            return
        cost = sweep.sweep_cost(len(self._full.terrain), missing)
        if cost.steps > sweep.MAX_SWEEP_STEPS:
            self.show_error(ValueError(
                f"planning the {len(missing):,} other horizons needs {cost.describe()}, more "
                "than the explorer plans at once: move the slider to the horizons you want, "
                "or make the explorer with a smaller max_horizon"))
            return
        self.status.value = (f"&#x23F3; planning {len(missing)} horizons "
                             f"({html.escape(cost.describe())})&hellip;")
        refused = []
        try:
            for m in missing:
                try:
                    self._add_horizon(m)
                except SETTING_ERRORS as error:     # e.g. a short horizon that falls back
                    refused.append(f"m = {m}: {error}")
            self._replot()
        finally:
            self.status.value = ""
        if refused:
            self.show_error(ValueError("these horizons cannot be planned, the panels leave "
                                       "them out: " + "; ".join(refused)))

    def terrain(self) -> Terrain:
        """The terrain of the ``terrain`` control."""
        name = self.controls["terrain"].value
        if self._own is not None and name == self._own.name:
            return self._own
        if name not in TERRAIN_NAMES:
            raise ValueError(f"unknown terrain {name!r}: choose one of the list.")
        return Terrain.named(name)

    def _changed(self, change=None) -> None:
        if self._holding:
            return
        if change is not None and change["owner"] is self.controls["terrain"]:
            self._request(self._new_terrain, deferred=from_browser(change))
            return
        super()._changed(change)

    def _new_terrain(self) -> None:
        """Plan the first view of the terrain the ``terrain`` control names."""
        self.status.value = "&#x23F3; planning the horizons&hellip;"
        try:
            self._sweep(self.terrain(), self.controls["horizon"].value)
            self.message.value = ""
            self._good = self._state()
        except SETTING_ERRORS as error:
            self.refuse(error)
        finally:
            self.status.value = ""

    def _restore(self, state: dict) -> None:
        if state["terrain"] != self.controls["terrain"].value:
            with self.holding():
                self.controls["terrain"].value = state["terrain"]
            self._sweep(self.terrain(), state["horizon"])
        super()._restore(state)

    def _compute(self):
        m = self.controls["horizon"].value
        last = self.controls["horizon"].max
        if not (isinstance(m, int) and 2 <= m <= last):
            raise ValueError(f"horizon must be a whole number of steps from 2 to {last}, "
                             f"got {m!r}.")
        if m not in self.plans:          # a long terrain: planned when first shown
            self._add_horizon(m)
        return self.plans[m]

    def _redraw(self) -> None:
        for added in sorted(set(self._rows) - self._drawn):   # planned since the last draw
            add_horizon(self._axes, self.table, self.plans, added)
            self._drawn.add(added)
        m = self.controls["horizon"].value
        update_horizon_explorer(self._axes, self.table, self.plans, m)
        self.image.show((
            f"The paper's Fig. 4 for terrain {self.plan.terrain_name} with horizon m = {m} in red: "
            "A mid-stance speed and B push-off work per step for every horizon (light to dark "
            "blue) and the full horizon (gray); C work per step and D correlation with the full "
            "horizon, against m."), self._marks)
        missing = self._missing()
        self.all_button.layout.display = "" if missing else "none"
        self.summary.value = summary_text(self.table, self.plans, m) + (
            f" A long terrain: {len(self.plans) - 1} of {len(self.plans) - 1 + len(missing)} "
            "horizons planned so far (a horizon is planned when the slider reaches it; "
            f"&ldquo;plan every horizon&rdquo;: {len(missing)} more, "
            f"{sweep.sweep_cost(len(self._full.terrain), missing).describe()})."
            if missing else "")
