"""TerrainExplorer: edit a terrain, pick a strategy and a gait, and see the plan change live."""
from __future__ import annotations

import html
import math

import ipywidgets as widgets
import numpy as np

from ..model import units
from ..planning.plan import STRATEGIES, plan
from ..plotting.explorers import line, plot_plan_panels, update_plan_panels
from ..model.terrain import PAD, Terrain
from ..model.walker import Walker
from ._base import SETTING_ERRORS, Explorer, from_browser, new_figure
from .sliders import ExactFloatSlider

#: The terrains the ``terrain`` control offers; "custom" is any other list of heights.
PRESETS = ("U", "D", "UD", "D&UD", "P", "C1", "C2", "level")
CUSTOM = "custom"
#: Default resolution of the per-step height sliders (L; 5 mm for a 1 m leg): the presets'
#: heights (multiples of 0.025 L) are on its grid, which runs from ``-height_limit`` (a multiple
#: of the step), so the sliders show them exactly.
HEIGHT_STEP = 0.005
#: Terrains up to this many footfalls are planned with every strategy when the explorer is made
#: (their solvers built, so that the first change is quick); longer ones only as first shown.
WARM_UP_STEPS = 40
#: Range of the gait controls (SI, for a 1 m leg, as :meth:`walklib.Walker.from_si`).
SPEED_LIMITS, STEP_LENGTH_LIMITS = (0.8, 2.0), (0.5, 1.1)
#: Leg length (m) of the SI controls: heights in leg lengths are then metres.
LEG_LENGTH = 1.0


def parse_heights(text: str) -> list[float]:
    """Heights (L) from text: numbers separated by commas or spaces.

    Raises
    ------
    ValueError
        Naming the first entry that is not a number, or if there is none.

    Examples
    --------
    >>> parse_heights("0.05, 0.1 0.05,0")
    [0.05, 0.1, 0.05, 0.0]
    >>> parse_heights("0.05, up")
    Traceback (most recent call last):
    ...
    ValueError: could not read 'up' as a height: give the heights in leg lengths (metres for a
    1 m leg), separated by commas, e.g. 0.05, 0.1, 0.
    """
    entries = text.replace(",", " ").split()
    if not entries:
        raise ValueError("no heights given: type at least one height in leg lengths, e.g. 0.05.")
    heights = []
    for entry in entries:
        try:
            value = float(entry)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise ValueError(f"could not read {entry!r} as a height: give the heights in leg "
                             "lengths (metres for a 1 m leg), separated by commas, e.g. "
                             "0.05, 0.1, 0.")
        heights.append(value)
    return heights


def format_heights(heights) -> str:
    """The text of the ``heights`` control.

    Examples
    --------
    >>> format_heights([0.075, 0.15000000000000002, 0.0])
    '0.075, 0.15, 0'
    """
    return ", ".join(f"{h:.6g}" for h in heights)


def uneven_heights(terrain: Terrain) -> list[float]:
    """The heights (L) of a terrain's footfalls between its level paddings.

    Examples
    --------
    >>> uneven_heights(Terrain.named("UD"))
    [0.075, 0.0]
    """
    return list(terrain.heights[terrain.pad:len(terrain) - terrain.pad])


def height_limit(walker: Walker, step: float = HEIGHT_STEP) -> float:
    """Largest height (L) a height slider offers: the largest step the walker's inverted pendulum
    can take, ``step_length * sin(alpha)``, rounded down to the slider's ``step``.

    Each step's height change must stay below that; a setting whose neighbours make it larger
    is refused with the planner's message.

    Examples
    --------
    >>> round(height_limit(Walker()), 3), round(height_limit(Walker(), 0.05), 2)
    (0.315, 0.3)
    """
    return math.floor(walker.step_length * math.sin(walker.alpha) / step + 1e-9) * step


def summary_text(p) -> str:
    """The work summary of a plan against the nominal gait (HTML).

    Examples
    --------
    >>> from walklib import plan
    >>> print(summary_text(plan("U")))  # doctest: +ELLIPSIS
    <b>U</b>, min-work: push-off work <b>0.4876</b> MgL over 13 steps, nominal 0.4441 MgL:
    <b>+9.80 %</b>...
    """
    name = p.strategy if p.horizon is None else f"{p.strategy} (m = {p.horizon})"
    late = units.to_si_time(p.total_time - p.nominal_time, LEG_LENGTH)
    return (f"<b>{html.escape(p.terrain_name)}</b>, {name}: push-off work "
            f"<b>{p.total_work:.4f}</b> MgL over {len(p.steps)} steps, nominal "
            f"{p.nominal_work:.4f} MgL: "
            f"<b>{p.work_change_percent:+.2f} %</b>. Time {p.total_time:.3f} √(L/g) against "
            f"{p.nominal_time:.3f} nominal ({late:+.3f} s for a 1 m leg).")


class TerrainExplorer(Explorer):
    """Plan a terrain with any strategy and gait, and watch speed, work and time gain change.

    Parameters
    ----------
    terrain : str, Terrain or sequence of float
        A preset name (:data:`PRESETS`), a :class:`~walklib.Terrain` (e.g. from
        :meth:`Terrain.from_heights`, its padding and name kept), or the heights (L) of the uneven
        footfalls.
    strategy : str
        One of :data:`walklib.STRATEGIES`.
    horizon : int
        Look-ahead (steps) of strategy "horizon" (capped at the terrain's length).
    height_step : float
        Resolution of the height sliders (L), default :data:`HEIGHT_STEP`.

    Controls
    --------
    ``terrain`` (a preset, the terrain given by name, or "custom"), ``heights`` (text, L),
    ``height_0``, ``height_1``, ... (one slider per uneven footfall i = 0, 1, ..., within
    :func:`height_limit`), ``strategy``, ``horizon`` (steps; shown for "horizon" only),
    ``speed`` (m/s) and ``step_length`` (m), the gait of
    ``Walker.from_si(speed, 1.0, step_length)``. The defaults are the paper's nominal gait.
    Editing the heights makes the terrain "custom" (so its title and summary say); choosing a
    terrain by name in ``terrain`` restores it. Every slider re-plans while it is dragged
    (through the explorer's latest-wins queue: the figure ends on the value let go); the float
    sliders keep the values the explorer sets (the paper's gait, the terrain's heights) against
    their view's rounding (:class:`~walklib.widgets.sliders.ExactFloatSlider`).

    Examples
    --------
    >>> from walklib import Walker, plan
    >>> explorer = TerrainExplorer("U")
    >>> explorer.controls["strategy"].value = "reactive"
    >>> explorer.plan.strategy, round(explorer.plan.work_change_percent, 1)   # paper: +16 %
    ('reactive', 16.4)
    >>> explorer.controls["heights"].value = "0.05, 0.1, 0.05, 0"
    >>> explorer.controls["terrain"].value, explorer.plan.terrain_name, len(explorer.plan.steps)
    ('custom', 'custom', 16)
    >>> explorer.controls["heights"].value = "0.5"        # far too high a step: refused
    >>> "Cannot plan this setting" in explorer.message.value, explorer.controls["heights"].value
    (True, '0.05, 0.1, 0.05, 0')
    """

    def __init__(self, terrain="P", strategy: str = "min-work", horizon: int = 8,
                 height_step: float = HEIGHT_STEP):
        super().__init__(new_figure(7.2, 6.6))
        nominal = Walker()
        first = self._terrain_from(terrain)
        if not (isinstance(height_step, (int, float)) and 0 < height_step <= 0.1):
            raise ValueError(f"height_step must be a number of leg lengths in (0, 0.1], got "
                             f"{height_step!r}.")
        self._step = float(height_step)
        self._pad = first.pad
        self._own = None           # the terrain given, if it has a name of its own
        if first.name in PRESETS and first.pad == PAD:
            choice = first.name
        elif first.name and first.name != CUSTOM:
            self._own, choice = first, first.name
        else:
            choice = CUSTOM
        self._choice = choice
        heights = uneven_heights(first)
        self._heights = heights
        wide = {"description_width": "initial"}
        options = [*PRESETS, *([self._own.name] if self._own else []), CUSTOM]
        self._observe("terrain", widgets.Dropdown(options=options, value=choice,
                                                  description="terrain", style=wide))
        self._observe("heights", widgets.Text(value=format_heights(heights),
                                              continuous_update=False,
                                              description="heights (L)", style=wide,
                                              layout=widgets.Layout(width="98%")))
        self._observe("strategy", widgets.Dropdown(options=list(STRATEGIES), value=strategy,
                                                   description="strategy", style=wide))
        self._observe("horizon", widgets.IntSlider(
            value=min(horizon, len(first)), min=1, max=len(first),
            description="horizon m (steps)", continuous_update=True, style=wide,
            disabled=strategy != "horizon",
            layout=widgets.Layout(visibility="visible" if strategy == "horizon" else "hidden")))
        self._observe("speed", ExactFloatSlider(
            value=units.to_si_speed(nominal.stride_speed, LEG_LENGTH), min=SPEED_LIMITS[0],
            max=SPEED_LIMITS[1], step=0.01, readout_format=".2f", continuous_update=True,
            description="speed (m/s)", style=wide, layout=widgets.Layout(width="22em")))
        self._observe("step_length", ExactFloatSlider(
            value=nominal.step_length * LEG_LENGTH, min=STEP_LENGTH_LIMITS[0],
            max=STEP_LENGTH_LIMITS[1], step=0.01, readout_format=".2f", continuous_update=True,
            description="step length (m)", style=wide, layout=widgets.Layout(width="22em")))
        self.controls["strategy"].observe(self._strategy_changed, names="value")
        self.controls["terrain"].observe(self._preset_chosen, names="value")
        self.controls["heights"].observe(self._heights_typed, names="value")
        # one row of sliders that scrolls sideways (60 heights keep the figure in view)
        self._sliders = widgets.HBox(layout=widgets.Layout(
            flex_flow="row nowrap", overflow="auto hidden", width="98%", min_height="200px"))
        self._sliders.add_class("walklib-heights")
        self._build_sliders(heights)

        self._warm_up()
        self.plan = self._compute()
        self._axes = plot_plan_panels(self.plan, self.figure.subplots(4, 1, sharex=True))
        self._redraw()
        c = self.controls
        wrap = widgets.Layout(flex_flow="row wrap", align_items="center")
        self.children = [
            self.notice,
            widgets.HBox([c["terrain"], c["strategy"], c["horizon"], self.reset_button,
                          self.status], layout=wrap),
            c["heights"], self._sliders,
            widgets.HBox([c["speed"], c["step_length"]], layout=wrap),
            self.message, self.image.widget, self.summary]
        self._ready()

    # --- the terrain ------------------------------------------------------------
    @staticmethod
    def _terrain_from(terrain) -> Terrain:
        if isinstance(terrain, Terrain):
            return terrain
        if isinstance(terrain, str):
            return Terrain.named(terrain)
        return Terrain.from_heights(terrain, name=CUSTOM)

    def terrain(self) -> Terrain:
        """The terrain the controls describe."""
        if self._choice in PRESETS:
            return Terrain.named(self._choice)
        if self._own is not None and self._choice == self._own.name:
            return self._own
        return Terrain.from_heights(self._heights, pad=self._pad, name=CUSTOM)

    def walker(self) -> Walker:
        """The walker of the ``speed`` and ``step_length`` controls (SI, 1 m leg)."""
        c = self.controls
        return Walker.from_si(c["speed"].value, LEG_LENGTH, c["step_length"].value)

    def _slider_limit(self, heights) -> float:
        """The sliders' range (L): what the nominal walker can step, or the terrain's own
        heights if they reach further (a given terrain is shown as it is)."""
        limit = height_limit(Walker(), self._step)
        reach = max((abs(h) for h in heights), default=0.0)
        return max(limit, math.ceil(reach / self._step - 1e-9) * self._step)

    def _build_sliders(self, heights) -> None:
        """One vertical slider per uneven footfall: reuse the ones there are, close the rest."""
        sliders = list(self._sliders.children)
        for slider in sliders[len(heights):]:
            self.controls.pop(slider.description.split()[0].replace("i=", "height_"))
            slider.unobserve(self._slider_moved, names="value")
            slider.close()
        sliders = sliders[:len(heights)]
        for k in range(len(sliders), len(heights)):
            slider = ExactFloatSlider(
                step=self._step, orientation="vertical", description=f"i={k} (L)",
                readout_format=".3f", continuous_update=True,
                layout=widgets.Layout(height="170px", width="64px", min_width="64px"))
            slider.observe(self._slider_moved, names="value")
            self.controls[f"height_{k}"] = slider
            sliders.append(slider)
        limit = self._slider_limit(heights)
        with self.holding():
            for slider, h in zip(sliders, heights):
                slider.min, slider.max = -limit, limit   # (both within the old range or not)
                slider.min, slider.max = -limit, limit
                slider.value = float(h)
        self._sliders.children = sliders

    def _set_heights(self, heights, choice=CUSTOM) -> None:
        """Show ``heights`` in the text field and the sliders, without re-planning."""
        with self.holding():
            self._heights, self._choice = list(heights), choice
            self.controls["terrain"].value = choice
            self.controls["heights"].value = format_heights(heights)
            self._build_sliders(heights)
            n = len(self.terrain())
            horizon = self.controls["horizon"]
            horizon.max = max(n, 1)

    # --- state (snap back, reset) ------------------------------------------------
    def _state(self) -> dict:
        c = self.controls
        return {"choice": self._choice, "heights": list(self._heights),
                **{name: c[name].value for name in ("strategy", "horizon", "speed",
                                                     "step_length")}}

    def _restore(self, state: dict) -> None:
        with self.holding():
            self._set_heights(state["heights"], state["choice"])
            for name in ("strategy", "horizon", "speed", "step_length"):
                self.controls[name].value = state[name]
            self._strategy_changed({"new": state["strategy"]})

    # --- callbacks ----------------------------------------------------------------
    def _preset_chosen(self, change) -> None:
        if self._holding:
            return
        name = change["new"]
        if name in PRESETS:
            self._set_heights(uneven_heights(Terrain.named(name)), choice=name)
        elif self._own is not None and name == self._own.name:
            self._set_heights(uneven_heights(self._own), choice=name)
        else:                         # "custom" (or None): the same heights, as your own terrain
            self._set_heights(self._heights)
            if name is None:
                self.refuse(ValueError("no terrain chosen: choose one of the list."))
                return
        self._request(deferred=from_browser(change))

    def _heights_typed(self, change) -> None:
        if self._holding:
            return
        try:
            if not isinstance(change["new"], str):
                raise TypeError(f"the heights must be text, got {change['new']!r}.")
            heights = parse_heights(change["new"])
        except SETTING_ERRORS as error:
            self.refuse(error)
            return
        self._set_heights(heights)
        self._request(deferred=from_browser(change))

    def _slider_moved(self, change) -> None:
        if self._holding:
            return
        heights = [self.controls[f"height_{k}"].value for k in range(len(self._sliders.children))]
        if not all(isinstance(h, (int, float)) and math.isfinite(h) for h in heights):
            self.refuse(ValueError(f"a height must be a number, got {change['new']!r}."))
            return
        self._set_heights(heights)
        self._request(deferred=from_browser(change))

    def _strategy_changed(self, change) -> None:
        horizon = self.controls["horizon"]
        horizon.disabled = change["new"] != "horizon"
        horizon.layout.visibility = "hidden" if horizon.disabled else "visible"  # Tab skips it

    def _changed(self, change=None) -> None:
        # terrain and heights have their own callbacks (which re-plan once)
        own = (self.controls["terrain"], self.controls["heights"])
        if change is not None and change["owner"] in own:
            return
        super()._changed(change)

    # --- planning and drawing -------------------------------------------------------
    def _warm_up(self) -> None:
        """Plan a short terrain (:data:`WARM_UP_STEPS`) once with the strategies not first shown,
        so that their solvers are built now (10-30 ms each, once per process) and not at the
        reader's first change. Longer terrains are planned only as first shown: the other
        strategies cost their solver build at their first use."""
        terrain, walker = self.terrain(), self.walker()
        if len(terrain) > WARM_UP_STEPS:
            return
        shown = self.controls["strategy"].value
        for strategy in STRATEGIES:
            if strategy in (shown, "horizon"):
                continue
            try:
                plan(terrain, walker, strategy=strategy)
            except SETTING_ERRORS:
                pass

    def _compute(self):
        strategy = self.controls["strategy"].value
        if strategy not in STRATEGIES:
            raise ValueError(f"unknown strategy {strategy!r}: choose one of "
                             f"{', '.join(STRATEGIES)}.")
        horizon = self.controls["horizon"].value if strategy == "horizon" else None
        return plan(self.terrain(), self.walker(), strategy=strategy, horizon=horizon)

    def _redraw(self) -> None:
        if not hasattr(self, "_axes"):
            return
        update_plan_panels(self._axes, self.plan)
        p = self.plan
        changing = [line(self._axes[0], "terrain")] + [
            line(ax, gid) for ax in self._axes[1:] for gid in ("nominal", "plan")] + [
            t for ax in self._axes[1:] for t in ax.texts if t.get_gid() == "no-change"]
        self.image.show(f"Terrain {p.terrain_name} walked with the {p.strategy} strategy: footfall "
                        f"heights, then stride speed, push-off work and time gain at each step i, "
                        f"with the nominal gait dashed; work {p.work_change_percent:+.1f} % "
                        "vs nominal.",
                        changing)
        self.summary.value = summary_text(p) + " Dashed lines: the nominal gait."
