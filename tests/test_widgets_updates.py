"""How the explorers meet a long terrain and a dragged slider: a first view planned alone, the
other horizons on demand (with the values the whole sweep gives), a latest-wins queue of
re-plans, and float sliders whose view's rounding does not change the paper's values."""
from __future__ import annotations

import asyncio

import ipywidgets
import numpy as np
import pandas as pd
import pytest

from walklib import Terrain, Walker, plan
from walklib.planning import sweep
from walklib.plotting.explorers import line
from walklib.widgets import HorizonExplorer, TerrainExplorer
from walklib.widgets import horizon_explorer as he
from walklib.widgets._base import COALESCE_S
from walklib.widgets.terrain_explorer import PRESETS, summary_text, uneven_heights
from test_widgets import assert_same_plan, si_walker

LONG = Terrain.from_heights([0.05] * 100)       # N = 112 footfalls: a sweep of ~43,000 steps


@pytest.fixture
def horizon_plans(monkeypatch):
    """The horizons planned through walklib.planning.sweep (what the explorer calls)."""
    planned = []
    original = sweep.plan

    def counting(*args, **kwargs):
        if kwargs.get("strategy") == "horizon":
            planned.append(kwargs["horizon"])
        return original(*args, **kwargs)

    monkeypatch.setattr(sweep, "plan", counting)
    return planned


def test_a_long_terrain_opens_with_its_first_view_only(horizon_plans):
    assert sweep.sweep_cost(len(LONG), range(2, 31)).steps > he.EAGER_SWEEP_STEPS
    explorer = HorizonExplorer(LONG, horizon=8)
    assert len(horizon_plans) <= he.FIRST_VIEW_HORIZONS
    assert sorted(horizon_plans) == [2, 4, 8, 16, 30]
    assert explorer.controls["horizon"].max == he.DEFAULT_MAX_HORIZON
    assert explorer.plan.horizon == 8 and explorer.all_button.layout.display == ""
    assert "5 of 29 horizons planned" in explorer.summary.value
    # panels C and D show the horizons planned, no more
    assert list(explorer.figure.axes[2].lines[0].get_xdata()) == [2, 4, 8, 16, 30]


def test_max_horizon_is_capped_at_the_length_and_still_opens_small(horizon_plans):
    explorer = HorizonExplorer(LONG, max_horizon=10**6)
    assert explorer.controls["horizon"].max == len(LONG)
    assert len(horizon_plans) < he.FIRST_VIEW_HORIZONS     # m = N is the full plan, not planned
    assert len(LONG) in explorer.plans


def test_lazily_planned_horizons_equal_the_whole_sweep(monkeypatch, horizon_plans):
    monkeypatch.setattr(he, "EAGER_SWEEP_STEPS", 0)   # the Pyramid treated as a long terrain
    explorer = HorizonExplorer("P", horizon=5)
    last = explorer.controls["horizon"].max
    first = len(horizon_plans)
    assert first <= he.FIRST_VIEW_HORIZONS < last - 1
    explorer.controls["horizon"].value = 7                 # planned on demand
    assert explorer.plan.horizon == 7 and 7 in horizon_plans
    assert list(explorer.figure.axes[2].lines[0].get_xdata()) == sorted(
        m for m in explorer.plans if m != "full")
    explorer.plan_every_horizon()                          # the button: the rest
    assert explorer.all_button.layout.display == "none"
    assert "horizons planned so far" not in explorer.summary.value
    assert len(horizon_plans) == len(set(horizon_plans))   # none planned twice
    table, plans = sweep.horizon_sweep("P", range(2, last + 1), return_plans=True,
                                       progress=False)
    pd.testing.assert_frame_equal(explorer.table, table, rtol=1e-10, atol=1e-12)
    for m in range(2, last + 1):
        np.testing.assert_allclose(explorer.plans[m].steps.pushoff_impulse,
                                   plans[m].steps.pushoff_impulse, rtol=0, atol=1e-12)
    chosen = line(explorer.figure.axes[1], "chosen")
    np.testing.assert_allclose(chosen.get_ydata(), plans[7].steps.pushoff_work, atol=1e-12)


def test_plan_every_horizon_shows_a_horizon_that_cannot_be_planned_and_keeps_working(
        monkeypatch):
    from walklib import PlanError
    explorer = HorizonExplorer(LONG)
    original = sweep.horizon_plan

    def refusing(full, m):
        if m == 3:
            raise PlanError("the 3-step horizon plan falls back at step i=5",
                            status="fell back", hint="use a longer horizon")
        return original(full, m)

    monkeypatch.setattr(sweep, "horizon_plan", refusing)
    explorer.plan_every_horizon()
    assert "m = 3: the 3-step horizon plan falls back" in explorer.message.value
    assert 3 not in explorer.plans and len(explorer.plans) - 1 == 28
    assert list(explorer.figure.axes[2].lines[0].get_xdata()) == [2, *range(4, 31)]
    explorer.controls["horizon"].value = 20              # planned already: no message
    assert explorer.plan.horizon == 20 and explorer.message.value == explorer.status.value == ""


def test_plan_every_horizon_refuses_a_sweep_too_long_to_wait_for(monkeypatch, horizon_plans):
    explorer = HorizonExplorer(LONG)
    first = len(horizon_plans)
    monkeypatch.setattr(sweep, "MAX_SWEEP_STEPS", 1000)
    explorer.plan_every_horizon()
    assert "24 other horizons needs" in explorer.message.value
    assert "smaller max_horizon" in explorer.message.value and len(horizon_plans) == first


def test_a_paper_terrain_still_plans_every_horizon_when_made(horizon_plans):
    explorer = HorizonExplorer("P")
    last = explorer.controls["horizon"].max
    assert sorted(m for m in explorer.plans if m != "full") == list(range(2, last + 1))
    assert explorer.all_button.layout.display == "none"


# --- the latest-wins queue ---------------------------------------------------------------------
SPEEDS = [round(1.0 + 0.01 * k, 2) for k in range(30)]


def test_a_burst_of_changes_from_the_browser_makes_fewer_plans_and_ends_on_the_last():
    explorer = TerrainExplorer("U")
    speed = explorer.controls["speed"]

    async def burst():
        before = explorer.replans
        for value in SPEEDS:       # as the kernel applies 30 queued comm messages in a row
            speed.set_state({"value": value})
        assert explorer.replans == before, "re-planned inside the message handler"
        await asyncio.sleep(3 * COALESCE_S)      # the queue runs once, after the burst
        return explorer.replans - before

    ran = asyncio.run(burst())
    assert 1 <= ran < len(SPEEDS)
    assert speed.value == SPEEDS[-1]
    expected = plan("U", si_walker(explorer))
    assert_same_plan(explorer.plan, expected)
    assert summary_text(expected) in explorer.summary.value and explorer.status.value == ""


def test_a_change_arriving_while_a_plan_runs_runs_after_it_newest_only(monkeypatch):
    explorer = TerrainExplorer("U")
    speed = explorer.controls["speed"]
    compute, arriving, computed = explorer._compute, list(SPEEDS[1:]), []

    def slow_compute():            # while the first plan runs, 29 more changes arrive
        while arriving:
            speed.value = arriving.pop(0)
        computed.append(speed.value)
        return compute()

    monkeypatch.setattr(explorer, "_compute", slow_compute)
    speed.value = SPEEDS[0]
    assert computed == [SPEEDS[-1], SPEEDS[-1]]    # the first, then once more with the newest
    assert_same_plan(explorer.plan, plan("U", si_walker(explorer)))


def test_a_change_from_python_still_replans_before_it_returns_in_a_kernel():
    explorer = TerrainExplorer("U")

    async def change():
        explorer.controls["strategy"].value = "tight"
        return explorer.plan.strategy

    assert asyncio.run(change()) == "tight"


# --- float sliders: continuous, and their view's rounding is not a change ------------------------
def view_rounding(slider, value) -> float:
    """What noUiSlider places the handle at, and sends back when drawn: the nearest grid point
    ``min + k * step`` (in floating point, as JavaScript computes it)."""
    return slider.min + round((value - slider.min) / slider.step) * slider.step


def float_sliders(explorer):
    return {name: w for name, w in explorer.controls.items()
            if isinstance(w, ipywidgets.FloatSlider)}


def test_every_slider_updates_while_dragged():
    for explorer in (TerrainExplorer("UD", strategy="horizon"), HorizonExplorer("UD")):
        sliders = [w for w in explorer.controls.values()
                   if isinstance(w, (ipywidgets.FloatSlider, ipywidgets.IntSlider))]
        assert sliders and all(w.continuous_update for w in sliders)


@pytest.mark.parametrize("preset", PRESETS)
def test_the_views_rounding_leaves_the_paper_gait_and_the_presets_heights(preset):
    explorer = TerrainExplorer(preset)
    nominal = Walker()
    before, replans = explorer.plan, explorer.replans
    sliders = float_sliders(explorer)
    assert {"speed", "step_length", "height_0"} <= set(sliders)
    exact = {name: w.value for name, w in sliders.items()}
    for slider in sliders.values():          # every view drawn, every one echoing its rounding
        slider.set_state({"value": view_rounding(slider, slider.value)})
    assert {name: w.value for name, w in sliders.items()} == exact
    assert explorer.replans == replans and explorer.plan is before
    assert si_walker(explorer) == nominal or np.isclose(
        si_walker(explorer).stride_speed, nominal.stride_speed, rtol=1e-12)
    heights = uneven_heights(Terrain.named(preset))
    for k, h in enumerate(heights):          # the presets' heights are on the sliders' grid
        slider = sliders[f"height_{k}"]
        assert abs(view_rounding(slider, h) - h) < 1e-9, (k, h)


def test_a_move_of_one_step_from_the_browser_is_taken():
    explorer = TerrainExplorer("U")
    step_length = explorer.controls["step_length"]
    moved = view_rounding(step_length, step_length.value) + step_length.step
    step_length.set_state({"value": moved})          # the handle moved one step (no kernel loop)
    assert step_length.value == pytest.approx(moved)
    assert_same_plan(explorer.plan, plan("U", si_walker(explorer)))
    height = explorer.controls["height_0"]
    height.set_state({"value": 0.075 + height.step})
    assert explorer.plan.terrain.heights[explorer.plan.terrain.pad] == pytest.approx(0.08)
