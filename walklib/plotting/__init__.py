"""Matplotlib figures of walklib's results, used by the book's chapters.

Every function draws into the Axes it is given (or makes new ones) and returns
them; none calls ``plt.show()``.

- :mod:`walklib.plotting.model`: terrains, plans, the step map, stance motion, horizon sweeps.
- :mod:`walklib.plotting.human`: the human data (Fig. 5).
- :mod:`walklib.plotting.walkstats`: the walking statistics of the human data (Fig. 6 A-F).
- :mod:`walklib.plotting.comparison`: the model against the human data (Figs 7-8).
- :mod:`walklib.plotting.colors`: one colour per terrain, book-wide.
"""
from .colors import LEVEL_COLOR, TERRAIN_COLORS, terrain_color
from .comparison import (demeaned_speeds, mean_horizon_correlation, plot_correlation_bars,
                         plot_fluctuation_scatter, plot_horizon_correlations, plot_log_likelihood_null,
                         plot_model_vs_human)
from .human import HUMAN_CREDIT, HUMAN_LABELS, human_speed_profile, plot_human_speeds, plot_human_subjects, \
    plot_human_terrains
from .model import (HORIZON_CMAP, LABELS, plot_horizon_sweep, plot_plan, plot_stance, plot_step_map,
                    plot_strategies, plot_terrain)

__all__ = ["LABELS", "HORIZON_CMAP", "plot_terrain", "plot_plan", "plot_strategies", "plot_step_map",
           "plot_stance", "plot_horizon_sweep", "HUMAN_LABELS", "HUMAN_CREDIT", "human_speed_profile",
           "plot_human_subjects", "plot_human_speeds", "plot_human_terrains", "TERRAIN_COLORS", "LEVEL_COLOR",
           "terrain_color",           "demeaned_speeds", "plot_model_vs_human", "plot_fluctuation_scatter", "plot_correlation_bars",
           "plot_log_likelihood_null", "mean_horizon_correlation", "plot_horizon_correlations"]

# The human-data chapters (Figs 6-8): Fig. 6 panels, Fig. 7 grids, scaled Fig. 8A, the model's misses.
from .comparison import (plot_fluctuation_scatters, plot_low_pass, plot_model_vs_human_terrains,  # noqa: E402
                         plot_step_residuals, scaled_fluctuations)
from .walkstats import plot_fig6, plot_fig6_panel  # noqa: E402

__all__ += ["plot_model_vs_human_terrains", "scaled_fluctuations", "plot_fluctuation_scatters",
            "plot_step_residuals", "plot_low_pass", "plot_fig6_panel", "plot_fig6"]
