"""walklib: optimal and receding-horizon walking on uneven terrain.

A Python reference implementation of the model in O. Darici and A. D. Kuo,
"Humans plan for the near future to walk economically on uneven terrain",
PNAS (2023): an inverted pendulum with a push-off and a collision at every
step-to-step transition, optimized over a full or a finite (receding) horizon.

Units are dimensionless (M = g = L = 1); see :mod:`walklib.units`.

Examples
--------
>>> import walklib
>>> p = walklib.plan(walklib.Terrain.named("U"))
>>> len(p.steps), p.strategy
(13, 'min-work')
"""
from .errors import PlanError
from .walker import Walker
from .terrain import Terrain, TERRAIN_NAMES
from .plan import Plan, plan, STRATEGIES
from .simulate import simulate
from .sweep import horizon_sweep
from .persistence import persistence
from .stance import stance_trajectory
from . import datasets, linearization, pendulum, steplength, stepmap, units

__all__ = ["Walker", "Terrain", "TERRAIN_NAMES", "Plan", "plan", "STRATEGIES", "PlanError",
           "simulate", "horizon_sweep", "persistence", "stance_trajectory", "datasets", "stepmap",
           "units", "pendulum", "steplength", "linearization"]
__version__ = "0.1.0"
