"""Matplotlib figures of walklib's results, used by the book's chapters.

Every function draws into the Axes it is given (or makes new ones) and returns
them; none calls ``plt.show()``.

- :mod:`walklib.plotting.model`: terrains, plans, the step map, stance motion, horizon sweeps.
- :mod:`walklib.plotting.human`: the human data (Fig. 5).
- :mod:`walklib.plotting.comparison`: the model against the human data (Figs 7-8).
- :mod:`walklib.plotting.colors`: one colour per terrain, book-wide.
- :mod:`walklib.plotting.transition`: the task, the model and the transition (Fig. 2A-C), cobwebs.
- :mod:`walklib.plotting.animation`: the walker walking (poses, HTML/JS animation).
- :mod:`walklib.plotting.momentum`: momentum persistence and the speed deficit after a step.
"""
from .colors import LEVEL_COLOR, TERRAIN_COLORS, terrain_color
from .comparison import (demeaned_speeds, mean_horizon_correlation, plot_correlation_bars,
                         plot_fluctuation_scatter, plot_horizon_correlations, plot_log_likelihood_null,
                         plot_model_vs_human)
from .human import HUMAN_CREDIT, HUMAN_LABELS, human_speed_profile, plot_human_speeds, plot_human_subjects, \
    plot_human_terrains
from .animation import WalkerAnimation, plot_walker_poses, walker_poses
from .momentum import plot_persistence, plot_speed_deficit, plot_walks
from .transition import (plot_cobweb, plot_model, plot_step_outcomes, plot_task,
                         plot_transition_velocities)
from .model import (HORIZON_CMAP, LABELS, plot_horizon_sweep, plot_plan, plot_stance, plot_step_map,
                    plot_strategies, plot_terrain)

__all__ = ["LABELS", "HORIZON_CMAP", "plot_terrain", "plot_plan", "plot_strategies", "plot_step_map",
           "plot_stance", "plot_horizon_sweep", "HUMAN_LABELS", "HUMAN_CREDIT", "human_speed_profile",
           "plot_human_subjects", "plot_human_speeds", "plot_human_terrains", "TERRAIN_COLORS", "LEVEL_COLOR",
           "terrain_color",           "demeaned_speeds", "plot_model_vs_human", "plot_fluctuation_scatter", "plot_correlation_bars",
           "plot_log_likelihood_null", "mean_horizon_correlation", "plot_horizon_correlations",
           "plot_task", "plot_model", "plot_transition_velocities", "plot_cobweb", "plot_step_outcomes",
           "WalkerAnimation", "plot_walker_poses", "walker_poses", "plot_persistence",
           "plot_speed_deficit", "plot_walks"]
