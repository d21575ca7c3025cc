"""Tests of walklib.plotting: the figures draw the numbers they claim to draw."""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from walklib import Terrain, Walker, plan, stepmap  # noqa: E402
from walklib.plotting import (plot_horizon_sweep, plot_plan, plot_stance, plot_step_map,  # noqa: E402
                              plot_strategies, plot_terrain)
from walklib.stance import stance_trajectory  # noqa: E402
from walklib.sweep import horizon_sweep  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def pyramid():
    return plan("P")


def _data_lines(ax):
    """The lines of an Axes other than the dashed i = 0 marker."""
    return [line for line in ax.lines if line.get_gid() != "first-uneven"]


def test_plot_terrain_draws_the_footfall_heights():
    t = Terrain.named("C1")
    (line,) = plot_terrain(t).lines
    np.testing.assert_array_equal(line.get_xdata(), t.i)
    np.testing.assert_allclose(line.get_ydata(), t.heights)


def test_plot_plan_draws_one_line_per_panel_equal_to_the_plan_columns(pyramid):
    what = ("midstance_speed", "time_gain", "pushoff_work", "step_time")
    axes = plot_plan(pyramid, what=what)
    assert len(axes) == len(what)
    for ax, column in zip(axes, what):
        (line,) = _data_lines(ax)
        np.testing.assert_array_equal(line.get_xdata(), pyramid.steps.i)
        np.testing.assert_allclose(line.get_ydata(), pyramid.steps[column])
        # the first uneven footfall is marked once per panel, at i = 0
        (marker,) = [ln for ln in ax.lines if ln.get_gid() == "first-uneven"]
        assert np.all(np.asarray(marker.get_xdata()) == 0)


def test_plot_strategies_overlays_every_plan_with_its_work_change(pyramid):
    plans = [pyramid, plan("P", strategy="reactive"), plan("P", strategy="tight")]
    axes = plot_strategies(plans, what=("pushoff_work",))
    lines = _data_lines(axes[0])
    assert len(lines) == 3
    assert len([ln for ln in axes[0].lines if ln.get_gid() == "first-uneven"]) == 1
    for line, p in zip(lines, plans):
        np.testing.assert_allclose(line.get_ydata(), p.steps.pushoff_work)
        assert f"{p.work_change_percent:+.1f}%" in line.get_label()
    # the paper's Pyramid numbers appear in the legend
    labels = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert labels == ["min-work (+6.2% work)", "reactive (+12.1% work)", "tight (+9.2% work)"]


def test_plot_step_map_crosses_the_identity_at_the_nominal_fixed_point():
    w = Walker()
    ax = plot_step_map(w, impulses=[w.pushoff_impulse], speeds=np.linspace(0.3, 0.6, 301))
    curve, identity = ax.lines
    gap = np.asarray(curve.get_ydata()) - np.asarray(identity.get_ydata())
    crossing = np.asarray(curve.get_xdata())[np.argmin(np.abs(gap))]
    assert crossing == pytest.approx(w.midstance_speed, abs=1e-3)


def test_plot_step_map_curves_follow_the_step_map():
    w = Walker()
    ax = plot_step_map(w, impulses=[0.3], deltas=[0.05])
    x, y = (np.asarray(d) for d in ax.lines[0].get_data())
    np.testing.assert_allclose(y, stepmap.step(x, 0.3, 0.05, w.alpha).next_midstance_speed)


def test_plot_stance_puts_the_com_one_leg_length_above_the_ground():
    traj = stance_trajectory(plan("U"))
    ax = plot_stance(traj)
    ground = ax.lines[0]
    com = ax.lines[-1]
    np.testing.assert_allclose(com.get_xdata(), traj.com_x)
    np.testing.assert_allclose(com.get_ydata(), traj.com_y)
    # one tread per footfall (the start foot plus one per step), plus an end point on each side
    assert len(ground.get_xdata()) == len(plan("U").steps) + 3
    assert ground.get_ydata()[0] == 0.0
    assert ground.get_ydata()[-1] == pytest.approx(Terrain.named("U").heights[-1])
    # each drawn leg is one leg length long
    for leg in ax.lines[1:-1]:
        (x0, x1), (y0, y1) = leg.get_data()
        assert np.hypot(x1 - x0, y1 - y0) == pytest.approx(1.0)


def test_plot_horizon_sweep_draws_the_table_and_one_line_per_horizon():
    table, plans = horizon_sweep("U", horizons=[2, 4, 8], return_plans=True, progress=False)
    axes = plot_horizon_sweep(table, plans)
    assert len(axes) == 4
    speed, work, per_step, corr = axes
    assert len(_data_lines(speed)) == 1 + 3  # full horizon plus three horizons
    np.testing.assert_allclose(_data_lines(work)[0].get_ydata(), plans["full"].steps.pushoff_work)
    np.testing.assert_allclose(per_step.lines[0].get_ydata(), table.work_per_step)
    np.testing.assert_allclose(corr.lines[0].get_ydata(), table.corr_full)
    # reference lines: the full-horizon work per step, and rho = 0.9
    assert per_step.lines[1].get_ydata()[0] == pytest.approx(plans["full"].total_work / 13)
    assert corr.lines[1].get_ydata()[0] == 0.9


def test_plot_horizon_sweep_without_plans_has_only_the_summary_panels():
    table = horizon_sweep("U", horizons=[2, 3], progress=False)
    axes = plot_horizon_sweep(table)
    assert len(axes) == 2
    assert axes[1].lines[0].get_ydata().tolist() == table.corr_full.tolist()


# --- human data (Darici & Kuo, kuo-lab/uneventerrainexperiment, CC BY 4.0) ---------------------

import pandas as pd  # noqa: E402

from walklib.datasets import load_human  # noqa: E402
from walklib.plotting import (human_speed_profile, plot_human_speeds, plot_human_subjects,  # noqa: E402
                              plot_human_terrains)


@pytest.fixture(scope="module")
def toy_human():
    """Two subjects, three steps; subject 2 is 0.2 m/s faster with the same fluctuation but doubled."""
    speed = {1: [1.0, 1.1, 0.9], 2: [1.2, 1.4, 1.0]}
    return pd.DataFrame([dict(terrain="X", set=1, subject=s, i=i, time_s=0.5 * i + 0.1 * (s - 1),
                              speed_mps=speed[s][k]) for s in (1, 2) for k, i in enumerate((-1, 0, 1))])


@pytest.fixture(scope="module")
def human():
    return load_human()


def _band_limits(collection):
    """Lowest and highest y of a fill_between band."""
    y = collection.get_paths()[0].vertices[:, 1]
    return y.min(), y.max()


def test_human_speed_profile_separates_total_and_fluctuation_spread(toy_human):
    profile = human_speed_profile(toy_human, "X")
    np.testing.assert_allclose(profile["mean"], [1.1, 1.25, 0.95])
    np.testing.assert_allclose(profile.time_s, [-0.45, 0.05, 0.55])  # mean footfall times
    np.testing.assert_allclose(profile.sd_total, np.std([[1.0, 1.2], [1.1, 1.4], [0.9, 1.0]], axis=1, ddof=1))
    # fluctuations about each subject's own mean: (0, .1, -.1) and (0, .2, -.2)
    np.testing.assert_allclose(profile.sd_fluctuation, np.std([[0, 0], [0.1, 0.2], [-0.1, -0.2]], axis=1, ddof=1))
    assert profile.subjects.tolist() == [2, 2, 2]


def test_human_speed_profile_rejects_an_unknown_terrain(toy_human):
    with pytest.raises(ValueError, match="No rows for terrain 'U'"):
        human_speed_profile(toy_human, "U")


def test_plot_human_subjects_draws_every_subject_against_its_own_times(toy_human):
    ax = plot_human_subjects(toy_human, "X")
    lines = _data_lines(ax)
    assert len(lines) == 2
    for line, (_, rows) in zip(lines, toy_human.groupby("subject")):
        np.testing.assert_allclose(line.get_xdata(), rows.time_s)
        np.testing.assert_allclose(line.get_ydata(), rows.speed_mps)
    assert ax.get_xlabel() == "time $t$ (s)"


def test_plot_human_speeds_draws_the_mean_and_both_bands(toy_human):
    ax = plot_human_speeds(toy_human, "X", x="i")
    profile = human_speed_profile(toy_human, "X")
    (mean,) = _data_lines(ax)
    np.testing.assert_array_equal(mean.get_xdata(), [-1, 0, 1])
    np.testing.assert_allclose(mean.get_ydata(), profile["mean"])
    total, fluctuation = ax.collections
    for band, sd in ((total, profile.sd_total), (fluctuation, profile.sd_fluctuation)):
        low, high = _band_limits(band)
        assert low == pytest.approx((profile["mean"] - sd).min())
        assert high == pytest.approx((profile["mean"] + sd).max())
    # the fluctuation band is narrower: the subjects' different overall speeds are removed
    assert np.all(profile.sd_fluctuation <= profile.sd_total)


def test_plot_human_speeds_on_the_data_centres_on_the_mean_of_the_subjects(human):
    ax = plot_human_speeds(human, "U")
    (mean,) = _data_lines(ax)
    up = human[human.terrain == "U"]
    np.testing.assert_allclose(mean.get_ydata(), up.groupby("i").speed_mps.mean())
    np.testing.assert_allclose(mean.get_xdata(), up.groupby("i").time_s.mean())
    assert np.asarray(mean.get_xdata())[list(up.i.unique()).index(0)] == 0.0  # t = 0 at i = 0


def test_plot_human_terrains_has_one_column_per_terrain_and_the_files_subject_counts(human):
    terrains = ["control1", "D&UD", "P"]
    axes = plot_human_terrains(human, terrains)
    assert axes.shape == (2, 3)
    assert [len(_data_lines(ax)) for ax in axes[0]] == [12, 11, 11]  # D&UD has 11 subjects in the files
    assert [len(_data_lines(ax)) for ax in axes[1]] == [1, 1, 1]
    assert [ax.get_title() for ax in axes[0]] == ["Control (set 1)", "D&UD", "P"]
