"""Helpers shared by the plotting modules."""
from __future__ import annotations

import matplotlib.pyplot as plt

FIRST_UNEVEN = "first-uneven"  # gid of the dashed i = 0 line, so it is drawn once per Axes


def axes_or_new(ax, **figure):
    """``ax`` itself, or the Axes of a new figure."""
    return plt.subplots(**figure)[1] if ax is None else ax


def mark_first_uneven(ax):
    """Dashed vertical line at i = 0 (or t = 0), once per Axes."""
    if not any(child.get_gid() == FIRST_UNEVEN for child in ax.lines):
        ax.axvline(0, color="0.6", linestyle="--", linewidth=0.8, gid=FIRST_UNEVEN)
