"""The conceptual Fig. 1, drawn from the model: what it shows is the model's geometry and real plans."""
import numpy as np
import pytest

from walklib import Terrain, Walker, plan
from walklib.plotting.concept import (BLOCKS, footfall_positions, plot_concept,
                                      plot_horizon_view, plot_planner_diagram, plot_trajectories)


def _line(ax, gid):
    (line,) = [ln for ln in ax.lines if ln.get_gid() == gid]
    return line


def test_fig_1a_horizon_brackets_span_the_footfalls_ahead():
    t, w = Terrain.named("P"), Walker()
    ax = plot_horizon_view(t, w, at=-3, horizon=4)
    x = footfall_positions(t, w)
    k0 = int(np.flatnonzero(t.i == -3)[0])
    np.testing.assert_allclose(_line(ax, "finite-horizon").get_xdata(), x[k0 + 1:k0 + 5])
    np.testing.assert_allclose(_line(ax, "full-horizon").get_xdata(), x[k0 + 1:])
    assert len([ln for ln in ax.lines if ln.get_gid() == "sight"]) == 4
    # the stance leg is vertical and one leg length long, standing on its footfall's tread
    (x0, x1), (y0, y1) = _line(ax, "stance-leg").get_data()
    assert x0 == x1 == pytest.approx(x[k0]) and y1 - y0 == pytest.approx(1.0) and y0 == t.heights[k0]
    with pytest.raises(ValueError, match="does not fit"):
        plot_horizon_view(t, w, at=-3, horizon=40)


def test_fig_1a_ground_is_the_terrain():
    t = Terrain.named("C1")
    ax = plot_horizon_view(t, show=(None, None))
    ground = [p for p in ax.patches if p.get_gid() == "ground"]
    (step_patch,) = ground
    values, edges, _ = step_patch.get_data()
    np.testing.assert_allclose(values, t.heights)
    # one tread per footfall, its edges midway between neighbouring feet, each foot on its tread
    x = footfall_positions(t)
    np.testing.assert_allclose(edges[1:-1], (x[:-1] + x[1:]) / 2)
    assert np.all((edges[:-1] < x) & (x < edges[1:]))


def test_fig_1b_draws_real_plans_about_the_nominal_speed():
    plans = [plan("UD"), plan("UD", strategy="reactive"), plan("UD", strategy="horizon", horizon=3)]
    terrain_ax, speed_ax = plot_trajectories(plans)
    lines = [ln for ln in speed_ax.lines if ln.get_gid() != "first-uneven"]
    for line, p in zip(lines, plans):
        np.testing.assert_allclose(line.get_ydata(), p.steps.midstance_speed)
    v_star = lines[len(plans)]
    assert v_star.get_ydata()[0] == pytest.approx(Walker().midstance_speed)
    # the terrain stems are the footfall heights b_i
    stems = terrain_ax.containers[0]
    np.testing.assert_allclose(stems.markerline.get_ydata(), Terrain.named("UD").heights)
    low, high = terrain_ax.get_ylim()  # the highest and lowest markers are not cut by the frame
    heights = np.asarray(Terrain.named("UD").heights)
    margin = 0.15 * np.ptp(heights)
    assert high > heights.max() + margin and low < heights.min() - margin
    with pytest.raises(ValueError, match="one terrain"):
        plot_trajectories([plan("U"), plan("D")])


def test_fig_1c_blocks_are_chained_left_to_right_and_the_target_is_a_plan():
    p = plan("P")
    ax = plot_planner_diagram(p)
    boxes = {patch.get_gid(): patch for patch in ax.patches if patch.get_gid()}
    assert list(boxes) == [gid for gid, _ in BLOCKS]
    texts = " ".join(t.get_text() for t in ax.texts)
    for word in ("terrain", "planner", "target", "momentum", "controller", "time expectation"):
        assert word in texts
    arrows = {a.get_gid(): a for a in ax.texts if a.get_gid() and a.get_gid().startswith("arrow-")}
    names = [gid[4:] for gid, _ in BLOCKS]
    for a, b in zip(names, names[1:]):
        arrow = arrows[f"arrow-{a}-{b}"]
        start, end = arrow.xyann, arrow.xy   # from the right edge of one box to the left of the next
        assert start[0] == pytest.approx(boxes[f"box-{a}"].get_x() + boxes[f"box-{a}"].get_width(), abs=0.05)
        assert end[0] == pytest.approx(boxes[f"box-{b}"].get_x(), abs=0.05)
    assert "arrow-body-controller" in arrows            # feedback of the body state
    target = _line(ax.child_axes[0], "target")
    np.testing.assert_allclose(target.get_ydata(), p.steps.midstance_speed)


def test_plot_concept_puts_the_three_panels_together():
    parts = plot_concept("P", horizon=4)
    assert _line(parts["A"], "finite-horizon").get_xdata().size == 4
    assert len([ln for ln in parts["B"][1].lines if ln.get_gid() != "first-uneven"]) == 4 + 1
