"""Finite horizons on every terrain, and persistence: the drawn data are the sweeps' and the decay's."""
import matplotlib
import numpy as np

from walklib.horizon_thresholds import carried_energy, terrain_sweeps
from walklib.plotting import TERRAIN_COLORS, plot_carried_energy, plot_horizon_terrains


def test_horizon_terrains_draws_every_terrain_in_its_colour():
    sweeps = terrain_sweeps(("U", "P"), horizons=range(2, 14))
    corr_ax, work_ax = plot_horizon_terrains(sweeps)
    corr_lines = [ln for ln in corr_ax.lines if ln.get_gid() != "threshold"]
    for line, name in zip(corr_lines, ("U", "P")):
        np.testing.assert_allclose(line.get_ydata(), sweeps.corr.loc[name])
        assert np.allclose(matplotlib.colors.to_rgb(line.get_color()), TERRAIN_COLORS[name])
    (threshold,) = [ln for ln in corr_ax.lines if ln.get_gid() == "threshold"]
    assert threshold.get_ydata()[0] == 0.9
    # excess work: only where it is positive (m = 13 sees U's whole walk and is exactly optimal)
    u_work = work_ax.lines[0]
    assert 13 not in u_work.get_xdata()
    assert np.all(np.asarray(u_work.get_ydata()) > 0)
    np.testing.assert_allclose(work_ax.lines[1].get_ydata(), sweeps.excess_percent.loc["P"])


def test_carried_energy_falls_twice_as_fast_as_momentum_in_log_scale():
    table = carried_energy(n_steps=8)
    ax = plot_carried_energy(table, threshold=0.01)
    momentum, energy, threshold = ax.lines
    np.testing.assert_allclose(np.log(energy.get_ydata()), 2 * np.log(momentum.get_ydata()))
    assert threshold.get_ydata()[0] == 0.01
