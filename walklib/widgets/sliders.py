"""A float slider that keeps the value Python gave it, although its browser view rounds it.

ipywidgets 8's slider view (noUiSlider) places its handle on the grid ``min + k * step``, and
with ``continuous_update`` it sends that grid value back to the kernel as soon as it is drawn
(noUiSlider's "update" event fires when the handle is placed). A value off the grid, such as
the paper's nominal step length (0.7972 m on a 0.01 m slider), would then change on its own
into its rounded neighbour and re-plan. :class:`ExactFloatSlider` ignores such an echo: a value
from the browser within half a step of the current one is the view's rounding, not a move,
since a person's move (a drag or an arrow key) lands on another grid point, at least half a
step away. Nothing is sent back (sending the exact value would make the view round it again).
The explorers also choose their steps so that the values they set are on the grid where they
can (the terrains' heights), so that the readout shows them exactly.
"""
from __future__ import annotations

import math

import ipywidgets as widgets

#: Relative slack of the half-step comparison (the view's grid values carry rounding errors).
SLACK = 1e-6


def is_rounding_echo(new, current, step) -> bool:
    """Whether ``new`` (from the browser) is only ``current`` rounded to a grid of ``step``.

    Examples
    --------
    >>> is_rounding_echo(0.8, 0.7972, 0.01), is_rounding_echo(0.81, 0.7972, 0.01)
    (True, False)
    >>> is_rounding_echo(0.07500000000000001, 0.075, 0.005)   # the view's float noise
    True
    """
    numbers = (new, current, step)
    if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in numbers):
        return False
    if not all(math.isfinite(x) for x in numbers) or step <= 0:
        return False
    return abs(new - current) <= 0.5 * step * (1 + SLACK)


class ExactFloatSlider(widgets.FloatSlider):
    """An ``ipywidgets.FloatSlider`` whose value set from Python is not changed by its view's
    rounding to ``step`` (see the module's docstring); every other value from the browser,
    ``None`` included, is taken as it comes.

    Examples
    --------
    >>> slider = ExactFloatSlider(value=0.7972, min=0.5, max=1.1, step=0.01)
    >>> slider.set_state({"value": 0.8})      # the view, drawn, sends its rounded value
    >>> slider.value
    0.7972
    >>> slider.set_state({"value": 0.81})     # a person moved it one step
    >>> slider.value
    0.81
    """

    def set_state(self, sync_data):
        """Apply a state from the browser, without a ``value`` that only rounds the current one
        (:func:`is_rounding_echo`)."""
        if "value" in sync_data and is_rounding_echo(sync_data["value"], self.value, self.step):
            sync_data = {key: value for key, value in sync_data.items() if key != "value"}
        super().set_state(sync_data)
