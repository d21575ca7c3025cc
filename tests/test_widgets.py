"""The explorers' contract: every control re-plans as walklib.plan would, the figure shows that
plan, and a setting that cannot be planned shows its message and keeps the last good plot."""
from __future__ import annotations

import re

import ipywidgets
import numpy as np
import pytest
from matplotlib.figure import Figure
from scipy import stats as st

import walklib
from walklib import PlanError, Terrain, Walker, plan
from walklib.model import units
from walklib.io.datasets import human_matrix
from walklib.plotting.explorers import PLAN_COLUMNS, SWEEP_SPEED, line
from walklib.human.model_vs_human import model_human_correlation
from walklib.widgets import DataExplorer, HorizonExplorer, TerrainExplorer
from walklib.widgets.terrain_explorer import parse_heights

#: The contract of issue 9: these control names, on these explorers.
CONTRACT = {TerrainExplorer: {"strategy", "horizon", "speed", "step_length"},
            HorizonExplorer: {"horizon"},
            DataExplorer: {"terrain", "subject"}}
IMPULSE_TOL = 1e-12


def assert_same_plan(got, expected):
    np.testing.assert_allclose(got.steps.pushoff_impulse, expected.steps.pushoff_impulse, rtol=0,
                               atol=IMPULSE_TOL)
    assert got.terrain.heights == expected.terrain.heights
    assert (got.strategy, got.horizon, got.walker) == (expected.strategy, expected.horizon,
                                                       expected.walker)


def assert_figure_shows(explorer: TerrainExplorer, p):
    """The terrain explorer's lines hold this plan's columns and terrain."""
    axes = explorer.figure.axes
    terrain = line(axes[0], "terrain")
    np.testing.assert_array_equal(terrain.get_xdata(), p.terrain.i)
    np.testing.assert_array_equal(terrain.get_ydata(), p.terrain.heights)
    for ax, column in zip(axes[1:], PLAN_COLUMNS):
        drawn = line(ax, "plan")
        np.testing.assert_array_equal(drawn.get_xdata(), p.steps.i)
        np.testing.assert_array_equal(drawn.get_ydata(), p.steps[column])
        low, high = ax.get_ylim()
        assert low <= p.steps[column].min() and p.steps[column].max() <= high, (
            f"{column} off the axes")


def si_walker(explorer) -> Walker:
    c = explorer.controls
    return Walker.from_si(c["speed"].value, 1.0, c["step_length"].value)


@pytest.fixture(scope="module")
def terrain_explorer():
    return TerrainExplorer("U")


@pytest.mark.parametrize("kind", list(CONTRACT))
def test_contract_names_and_types(kind, data_dir):
    explorer = kind()
    assert isinstance(explorer, ipywidgets.Box)
    assert CONTRACT[kind] <= set(explorer.controls), CONTRACT[kind] - set(explorer.controls)
    assert all(isinstance(w, ipywidgets.ValueWidget) for w in explorer.controls.values())
    assert isinstance(explorer.plan, walklib.Plan) and isinstance(explorer.figure, Figure)
    assert explorer.image.widget.value.startswith("<img src=\"data:image/png;base64,")
    assert "alt=" in explorer.image.widget.value and explorer.message.value == ""


def test_terrain_explorer_defaults_are_the_paper_plan():
    explorer = TerrainExplorer()
    assert explorer.walker() == Walker()        # the sliders' SI defaults give the paper's gait
    assert_same_plan(explorer.plan, plan("P"))
    assert_figure_shows(explorer, explorer.plan)
    assert f"{plan('P').work_change_percent:+.2f} %" in explorer.summary.value


@pytest.mark.parametrize("strategy", list(walklib.STRATEGIES))
def test_strategy_control(terrain_explorer, strategy):
    terrain_explorer.controls["strategy"].value = strategy
    horizon = terrain_explorer.controls["horizon"].value if strategy == "horizon" else None
    expected = plan("U", si_walker(terrain_explorer), strategy=strategy, horizon=horizon)
    assert_same_plan(terrain_explorer.plan, expected)
    assert_figure_shows(terrain_explorer, expected)
    assert terrain_explorer.controls["horizon"].disabled == (strategy != "horizon")
    assert f"{expected.total_work:.4f}" in terrain_explorer.summary.value


@pytest.mark.parametrize("m", [1, 4, 13])
def test_horizon_control(m):
    explorer = TerrainExplorer("U", strategy="horizon")
    explorer.controls["horizon"].value = m
    expected = plan("U", strategy="horizon", horizon=m)
    assert_same_plan(explorer.plan, expected)
    assert_figure_shows(explorer, expected)


@pytest.mark.parametrize("name, value", [("speed", 1.2), ("speed", 1.8), ("step_length", 0.65),
                                         ("step_length", 0.9)])
def test_gait_controls(terrain_explorer, name, value):
    terrain_explorer.controls["strategy"].value = "min-work"
    terrain_explorer.controls[name].value = value
    walker = si_walker(terrain_explorer)
    if name == "step_length":
        assert walker.step_length == pytest.approx(value)
    else:
        assert walker.stride_speed == pytest.approx(units.from_si_speed(value))
    expected = plan("U", walker)
    assert_same_plan(terrain_explorer.plan, expected)
    assert_figure_shows(terrain_explorer, expected)
    nominal = line(terrain_explorer.figure.axes[2], "nominal").get_ydata()[0]
    assert nominal == pytest.approx(walker.pushoff_work)   # the dashed line moves with the gait


@pytest.mark.parametrize("preset", ["C1", "level", "D&UD"])
def test_terrain_presets(preset):
    explorer = TerrainExplorer("U")
    explorer.controls["terrain"].value = preset
    expected = plan(preset)
    assert_same_plan(explorer.plan, expected)
    assert_figure_shows(explorer, expected)
    uneven = len(expected.steps) - 2 * Terrain.named(preset).pad
    assert len([n for n in explorer.controls if n.startswith("height_")]) == uneven
    assert parse_heights(explorer.controls["heights"].value) == pytest.approx(
        list(expected.terrain.heights[6:-6]))
    assert explorer.controls["horizon"].max == len(expected.steps)


def test_heights_text_and_sliders():
    explorer = TerrainExplorer("P")
    explorer.controls["heights"].value = "0.05, 0.1, 0.05, 0"
    expected = plan(Terrain.from_heights([0.05, 0.1, 0.05, 0.0]))
    assert_same_plan(explorer.plan, expected)
    assert_figure_shows(explorer, expected)
    assert explorer.controls["terrain"].value == "custom"
    assert [explorer.controls[f"height_{k}"].value for k in range(4)] == [0.05, 0.1, 0.05, 0.0]
    assert "height_4" not in explorer.controls

    explorer.controls["height_1"].value = 0.12
    expected = plan(Terrain.from_heights([0.05, 0.12, 0.05, 0.0]))
    assert_same_plan(explorer.plan, expected)
    assert_figure_shows(explorer, expected)
    assert parse_heights(explorer.controls["heights"].value) == [0.05, 0.12, 0.05, 0.0]


def test_sliders_are_reused_and_surplus_ones_closed():
    explorer = TerrainExplorer("C1")                      # 16 uneven footfalls
    first, last = explorer.controls["height_0"], explorer.controls["height_15"]
    explorer.controls["terrain"].value = "UD"              # 2
    assert explorer.controls["height_0"] is first
    assert last.comm is None and "height_15" not in explorer.controls   # closed, not leaked
    assert len(explorer._sliders.children) == 2
    assert [explorer.controls[f"height_{k}"].value for k in range(2)] == [0.075, 0.0]


def test_custom_terrain_keeps_its_name_and_padding():
    hill = Terrain.from_heights([0.03, 0.06, 0.03, 0.0], pad=3, name="hill")
    explorer = TerrainExplorer(hill, strategy="reactive")
    assert_same_plan(explorer.plan, plan(hill, strategy="reactive"))
    assert explorer.plan.terrain_name == "hill" and len(explorer.plan.steps) == 10


def test_one_change_plans_once(monkeypatch):
    explorer = TerrainExplorer("U")
    calls = []
    compute = explorer._compute
    monkeypatch.setattr(explorer, "_compute", lambda: calls.append(1) or compute())
    explorer.controls["terrain"].value = "C2"        # heights, sliders and horizon all change
    explorer.controls["heights"].value = "0.02, 0.04"
    explorer.controls["height_0"].value = 0.01
    assert len(calls) == 3


def test_an_infeasible_setting_shows_its_message_and_keeps_the_last_plot():
    explorer = TerrainExplorer("P")
    good, png = explorer.plan, explorer.image.png
    with pytest.raises(PlanError) as expected:
        plan("P", strategy="none")                    # nominal push-offs fall back on the Pyramid
    explorer.controls["strategy"].value = "none"
    assert str(expected.value).replace("'", "&#x27;") in explorer.message.value
    assert "Traceback" not in explorer.message.value
    assert explorer.plan is good and explorer.image.png == png
    assert_figure_shows(explorer, good)

    explorer.controls["strategy"].value = "tight"   # a good setting clears the message
    assert explorer.message.value == ""
    assert_same_plan(explorer.plan, plan("P", strategy="tight"))
    assert explorer.image.png != png


@pytest.mark.parametrize("text, needle", [
    ("0.5", "beyond the walker's alpha"),          # a step far too high for the pendulum
    ("0.05, up", "could not read 'up' as a height"),
    ("", "no heights given"),
])
def test_bad_heights_show_the_error(text, needle):
    explorer = TerrainExplorer("U")
    good, png = explorer.plan, explorer.image.png
    explorer.controls["heights"].value = text
    assert needle.replace("'", "&#x27;") in explorer.message.value
    assert explorer.plan is good and explorer.image.png == png
    assert_figure_shows(explorer, good)


def test_blitted_image_matches_a_full_redraw():
    explorer = TerrainExplorer("P")
    explorer.controls["height_4"].value = 0.22            # P becomes "custom": a new title
    draws = explorer.image.full_draws
    explorer.controls["height_4"].value = 0.215           # a tiny change: limits stay
    assert explorer.image.full_draws == draws, "a tiny change should only redraw the lines"
    blitted = np.asarray(explorer.figure.canvas.buffer_rgba()).copy()
    explorer.figure.canvas.draw()
    full = np.asarray(explorer.figure.canvas.buffer_rgba())
    differ = np.any(blitted != full, axis=-1).mean()
    assert differ < 0.005, f"{differ:.2%} of the pixels differ from a full redraw"


@pytest.fixture(scope="module")
def horizon_explorer():
    return HorizonExplorer("P", horizon=8)


@pytest.mark.parametrize("m", [2, 5, 8, 21])
def test_horizon_explorer(horizon_explorer, m):
    horizon_explorer.controls["horizon"].value = m
    expected = plan("P", strategy="horizon", horizon=m)
    assert_same_plan(horizon_explorer.plan, expected)
    full = plan("P")
    a, b, c, d = horizon_explorer.figure.axes[:4]
    np.testing.assert_array_equal(line(a, "chosen").get_ydata(), expected.steps[SWEEP_SPEED])
    np.testing.assert_array_equal(line(b, "chosen").get_ydata(), expected.steps.pushoff_work)
    per_step = expected.total_work / len(expected.steps)
    assert line(c, "chosen").get_ydata()[0] == pytest.approx(per_step)
    rho = np.corrcoef(expected.steps.stride_speed, full.steps.stride_speed)[0, 1]
    assert line(d, "chosen").get_ydata()[0] == pytest.approx(rho)
    assert f"ρ = {rho:.3f}" in horizon_explorer.summary.value


def test_horizon_slider_spans_the_sweep():
    explorer = HorizonExplorer("U", horizon=30)
    assert (explorer.controls["horizon"].min, explorer.controls["horizon"].max) == (2, 13)
    assert explorer.plan.horizon == 13
    assert explorer.table.horizon.tolist() == list(range(2, 14))


@pytest.fixture(scope="module")
def data_explorer(data_dir):
    return DataExplorer()


def drawn(ax, label):
    return next(a for a in ax.lines if a.get_label() == label)


@pytest.mark.parametrize("terrain", ["U", "P", "C2"])
def test_data_explorer_terrain(data_explorer, terrain):
    data_explorer.controls["subject"].value = "all"
    data_explorer.controls["terrain"].value = terrain
    assert_same_plan(data_explorer.plan, plan(terrain))
    expected = model_human_correlation(terrain)
    assert data_explorer.correlation.rho == pytest.approx(expected.rho, abs=1e-12)
    assert data_explorer.correlation.ci95 == pytest.approx(expected.ci95, abs=1e-12)
    speeds, i = human_matrix(terrain)
    top, bottom = data_explorer.figure.axes[:2]
    np.testing.assert_array_equal(drawn(top, "model").get_ydata(), plan(terrain).steps.stride_speed)
    np.testing.assert_allclose(drawn(bottom, "human mean").get_ydata(), speeds.mean(axis=1))
    np.testing.assert_array_equal(drawn(bottom, "human mean").get_xdata(), i)
    assert f"ρ = {expected.rho:.3f}" in data_explorer.summary.value


@pytest.mark.parametrize("subject", [1, 11])
def test_data_explorer_subject(data_explorer, subject):
    data_explorer.controls["terrain"].value = "D&UD"
    data_explorer.controls["subject"].value = subject
    speeds, _ = human_matrix("D&UD")
    model = plan("D&UD").steps.stride_speed.to_numpy()
    r = st.pearsonr(model, speeds[:, subject - 1])          # one subject's own trajectory
    assert data_explorer.correlation.rho == pytest.approx(r.statistic, abs=1e-12)
    assert data_explorer.correlation.n == len(model)
    bottom = data_explorer.figure.axes[1]
    np.testing.assert_allclose(drawn(bottom, "human mean").get_ydata(), speeds[:, subject - 1])


def test_data_explorer_keeps_a_subject_only_where_it_exists(data_explorer):
    data_explorer.controls["terrain"].value = "U"           # 12 subjects
    data_explorer.controls["subject"].value = 12
    data_explorer.controls["terrain"].value = "P"           # 11 subjects: back to all
    assert data_explorer.controls["subject"].value == "all"
    assert len(data_explorer.controls["subject"].options) == 12
    assert data_explorer.correlation.n == 21 * 11


def test_data_explorer_credits_the_data(data_explorer):
    text = " ".join(w.value for w in data_explorer.children if isinstance(w, ipywidgets.HTML))
    assert "Darici" in text and "Kuo" in text and "creativecommons.org/licenses/by/4.0" in text


# --- issue 15: the explorers as a student expects them -----------------------------------------
from walklib.widgets._base import BUSY, ON_LOAD, STATIC_NOTICE  # noqa: E402
from walklib.widgets.terrain_explorer import HEIGHT_STEP, height_limit  # noqa: E402


def controls_of(explorer) -> dict:
    return {name: w.value for name, w in explorer.controls.items()}


@pytest.mark.parametrize("name, bad, needle", [
    ("strategy", None, "unknown strategy None"),
    ("terrain", None, "no terrain chosen"),
    ("speed", float("nan"), "speed"),
    ("step_length", float("nan"), "step"),
    ("height_0", float("nan"), "a height must be a number"),
    ("heights", "0.05, 0.4, 0", "beyond the walker"),          # a step up of 0.35 L
    ("heights", "0.1, nan", "could not read 'nan'"),
])
def test_a_refused_value_snaps_back_and_the_explorer_keeps_working(name, bad, needle):
    explorer = TerrainExplorer("U")
    explorer.controls["strategy"].value = "reactive"
    good, before = explorer.plan, controls_of(explorer)
    explorer.controls[name].value = bad
    assert needle.replace("'", "&#x27;") in explorer.message.value, explorer.message.value
    assert "back at the last setting that worked" in explorer.message.value
    assert controls_of(explorer) == before, "the control did not snap back"
    assert explorer.plan is good and explorer.status.value == ""
    explorer.controls["strategy"].value = "tight"            # still working
    assert_same_plan(explorer.plan, plan("U", strategy="tight"))
    assert explorer.message.value == ""


def test_a_height_step_too_high_for_its_neighbours_snaps_back():
    explorer = TerrainExplorer([0.2, 0.0, 0.2])
    explorer.controls["height_1"].value = -0.15    # within the slider, a 0.35 L step down
    assert "Cannot plan this setting" in explorer.message.value
    assert explorer.controls["height_1"].value == pytest.approx(0.0)
    assert parse_heights(explorer.controls["heights"].value) == pytest.approx([0.2, 0.0, 0.2])


def test_height_sliders_offer_what_the_walker_can_step_with_a_settable_step():
    limit = height_limit(Walker())
    assert limit < Walker().step_length * np.sin(Walker().alpha) < limit + HEIGHT_STEP
    explorer = TerrainExplorer("U", height_step=0.01)
    slider = explorer.controls["height_0"]
    assert (slider.min, slider.max, slider.step) == pytest.approx((-0.31, 0.31, 0.01))
    with pytest.raises(ValueError, match="height_step must be"):
        TerrainExplorer("U", height_step=0)


def test_every_slider_names_its_unit():
    for explorer in (TerrainExplorer("UD"), HorizonExplorer("UD")):
        for name, widget in explorer.controls.items():
            if isinstance(widget, (ipywidgets.FloatSlider, ipywidgets.IntSlider)):
                assert re.search(r"\((L|m|m/s|steps)\)", widget.description), (
                    name, widget.description)


def test_edited_terrain_is_custom_and_its_name_restores_it():
    hill = Terrain.from_heights([0.05, 0.10, 0.05, 0.0], name="hill")
    explorer = TerrainExplorer(hill)
    assert explorer.controls["terrain"].value == "hill" and "hill" in explorer.summary.value
    explorer.controls["height_1"].value = 0.12
    assert explorer.controls["terrain"].value == "custom"
    assert explorer.plan.terrain_name == "custom"
    assert explorer.figure.axes[0].get_title() == "custom"
    assert "<b>custom</b>" in explorer.summary.value and "hill" not in explorer.summary.value
    explorer.controls["terrain"].value = "hill"
    assert_same_plan(explorer.plan, plan(hill))
    assert explorer.figure.axes[0].get_title() == "hill"
    explorer.controls["terrain"].value = "P"
    explorer.controls["terrain"].value = "hill"
    assert_same_plan(explorer.plan, plan(hill))


def test_reset_restores_the_first_setting():
    explorer = TerrainExplorer("U")
    first = controls_of(explorer)
    explorer.controls["terrain"].value = "C1"
    explorer.controls["strategy"].value = "tight"
    explorer.controls["speed"].value = 1.7
    explorer.reset_button.click()
    assert controls_of(explorer) == first
    assert_same_plan(explorer.plan, plan("U"))
    assert_figure_shows(explorer, explorer.plan)


def test_a_busy_sign_shows_while_planning():
    explorer = TerrainExplorer("U")
    seen = []
    explorer.status.observe(lambda change: seen.append(change["new"]), names="value")
    explorer.controls["strategy"].value = "tight"
    assert seen == [BUSY, ""]


def test_the_horizon_slider_is_hidden_unless_used():
    explorer = TerrainExplorer("U")
    horizon = explorer.controls["horizon"]
    assert horizon.disabled and horizon.layout.visibility == "hidden"   # Tab skips it
    explorer.controls["strategy"].value = "horizon"
    assert not horizon.disabled and horizon.layout.visibility == "visible"


@pytest.mark.parametrize("terrain, strategy, flat", [
    ("level", "min-work", {"stride_speed", "pushoff_work", "time_gain"}),
    ("level", "tight", {"stride_speed", "pushoff_work", "time_gain"}),
    ("U", "tight", set()),
    ("U", "min-work", set()),
])
def test_panels_of_rounding_noise_say_no_change(terrain, strategy, flat):
    explorer = TerrainExplorer(terrain, strategy=strategy)
    for ax, column in zip(explorer.figure.axes[1:], PLAN_COLUMNS):
        text = next(t.get_text() for t in ax.texts if t.get_gid() == "no-change")
        assert text.startswith("no change") == (column in flat), (column, text)
        assert line(ax, "plan").get_visible() == (column not in flat)
        low, high = ax.get_ylim()
        assert high - low > 1e-6, f"{column}: an axis of rounding noise {low, high}"


def test_the_figure_displays_as_a_png_in_a_fresh_notebook():
    from IPython.core.formatters import DisplayFormatter
    data, _ = DisplayFormatter().format(TerrainExplorer("U").figure)
    assert data["image/png"][:4] == b"\x89PNG"


def test_text_in_html_is_escaped():
    evil = Terrain.from_heights([0.05, 0.0], name="<b onmouseover=x>hill</b>")
    for explorer in (TerrainExplorer(evil), HorizonExplorer(evil)):
        for widget in (explorer.summary, explorer.image.widget):
            assert "<b onmouseover" not in widget.value
            assert "&lt;b onmouseover=x&gt;hill" in widget.value


def test_the_page_hooks_keyboard_and_static_notice():
    explorer = TerrainExplorer("U")
    assert "data-lm-suppress-shortcuts" in ON_LOAD and "widget-state+json" in ON_LOAD
    assert 'onload="' in explorer.image.widget.value
    assert explorer.notice.value == STATIC_NOTICE and 'style="display: none;' in STATIC_NOTICE
    assert explorer.children[0] is explorer.notice
    assert "make app" in STATIC_NOTICE and "make lab" in STATIC_NOTICE


def test_sixty_heights_scroll_in_one_row():
    explorer = TerrainExplorer([0.01] * 60)
    assert len(explorer._sliders.children) == 60
    layout = explorer._sliders.layout
    assert layout.flex_flow == "row nowrap" and layout.overflow.startswith("auto")


def test_horizon_explorer_terrain_choice_and_cap():
    explorer = HorizonExplorer("U", horizon=8, max_horizon=10**6)
    assert explorer.controls["horizon"].max == 13
    explorer.controls["terrain"].value = "UD"
    assert explorer.plan.terrain_name == "UD" and explorer.controls["horizon"].max == 14
    assert_same_plan(explorer.plan, plan("UD", strategy="horizon", horizon=8))
    assert "UD" in explorer.summary.value
    explorer.controls["terrain"].value = None
    assert "unknown terrain None" in explorer.message.value
    assert explorer.controls["terrain"].value == "UD"


def test_data_explorer_refuses_none_and_resets(data_explorer):
    data_explorer.controls["terrain"].value = "P"
    data_explorer.controls["terrain"].value = None
    assert "unknown terrain None" in data_explorer.message.value
    assert data_explorer.controls["terrain"].value == "P"
    data_explorer.reset()
    assert data_explorer.controls["terrain"].value == "U"
    assert data_explorer.children[0] is data_explorer.notice
