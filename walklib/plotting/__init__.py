"""Matplotlib figures of walklib's results, used by the book's chapters.

Every function draws into the Axes it is given (or makes new ones) and returns
them; none calls ``plt.show()``.

- :mod:`walklib.plotting.model`: terrains, plans, the step map, stance motion, horizon sweeps.
- :mod:`walklib.plotting.human`: the human data (Fig. 5).
- :mod:`walklib.plotting.comparison`: the model against the human data (Figs 7-8).
- :mod:`walklib.plotting.colors`: one colour per terrain, book-wide.
- :mod:`walklib.plotting.horizons`: finite horizons on every terrain; momentum persistence.
- :mod:`walklib.plotting.concept`: the conceptual Fig. 1 (horizons, trajectories, the planner).
- :mod:`walklib.plotting.optimizer`: the structure of the CasADi problem.
- :mod:`walklib.plotting.terrains`: Fig. 3 with terrain strips, and its parameter-study inset.
"""
from .colors import LEVEL_COLOR, TERRAIN_COLORS, terrain_color
from .comparison import (demeaned_speeds, mean_horizon_correlation, plot_correlation_bars,
                         plot_fluctuation_scatter, plot_horizon_correlations, plot_log_likelihood_null,
                         plot_model_vs_human)
from .human import HUMAN_CREDIT, HUMAN_LABELS, human_speed_profile, plot_human_speeds, plot_human_subjects, \
    plot_human_terrains
from .model import (HORIZON_CMAP, LABELS, plot_horizon_sweep, plot_plan, plot_stance, plot_step_map,
                    plot_strategies, plot_terrain)
from .model import STRATEGY_COLORS, step_positions, strategy_color
from .horizons import plot_carried_energy, plot_horizon_terrains
from .concept import plot_concept, plot_horizon_view, plot_planner_diagram, plot_trajectories
from .optimizer import constraint_jacobian_pattern, plot_constraint_sparsity
from .terrains import (plot_parameter_study, plot_prediction, plot_terrain_predictions, plot_terrain_strip,
                       prediction_limits, strip_limits, terrain_strip)

__all__ = ["LABELS", "HORIZON_CMAP", "plot_terrain", "plot_plan", "plot_strategies", "plot_step_map",
           "plot_stance", "plot_horizon_sweep", "HUMAN_LABELS", "HUMAN_CREDIT", "human_speed_profile",
           "plot_human_subjects", "plot_human_speeds", "plot_human_terrains", "TERRAIN_COLORS", "LEVEL_COLOR",
           "terrain_color",           "demeaned_speeds", "plot_model_vs_human", "plot_fluctuation_scatter", "plot_correlation_bars",
           "plot_log_likelihood_null", "mean_horizon_correlation", "plot_horizon_correlations",
           "STRATEGY_COLORS", "strategy_color", "step_positions", "plot_horizon_terrains", "plot_carried_energy",
           "plot_concept", "plot_horizon_view", "plot_trajectories", "plot_planner_diagram",
           "constraint_jacobian_pattern", "plot_constraint_sparsity", "terrain_strip", "plot_terrain_strip",
           "strip_limits", "plot_prediction", "prediction_limits", "plot_terrain_predictions",
           "plot_parameter_study"]
