"""One colour per terrain, shared by every figure of the book.

The seven terrains of the paper take the first seven colours of matplotlib's ``tab10`` cycle;
level walking and the three level control conditions are gray.

Examples
--------
>>> from walklib.plotting.colors import terrain_color
>>> terrain_color("P") == TERRAIN_COLORS["P"]
True
>>> terrain_color("control2")
'0.45'
"""
from __future__ import annotations

import matplotlib.pyplot as plt

#: Colour of each of the paper's seven terrains (tab10, in the order of the paper's Fig. 7).
TERRAIN_COLORS = dict(zip(("U", "D", "P", "UD", "D&UD", "C1", "C2"), plt.cm.tab10.colors))
#: Level walking (the model's "level" and the human control conditions).
LEVEL_COLOR = "0.45"


def terrain_color(name: str):
    """The colour of a terrain, ``"level"``, or a control (``"control1"`` ...); gray otherwise."""
    return TERRAIN_COLORS.get({"DUD": "D&UD"}.get(name, name), LEVEL_COLOR)
