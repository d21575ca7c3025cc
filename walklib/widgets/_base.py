"""What every explorer shares: the container and its contract, the live figure, the message area.

An explorer is an ``ipywidgets.VBox`` with three attributes (the contract tested in
``tests/test_widgets.py``):

- ``controls``: dict of control name -> widget;
- ``plan``: the latest :class:`walklib.Plan` that could be made;
- ``figure``: the live :class:`matplotlib.figure.Figure`.

Setting a control's ``.value`` from Python re-plans and redraws before it returns: the callbacks
are plain synchronous traitlets observers, with no threads. Every re-plan goes through one
"latest wins" queue (:meth:`Explorer._request`): at most one re-plan runs at a time, and a
change that arrives while one runs is remembered (only the newest: a re-plan reads the controls
as they are then) and run after it. A change from the browser (every slider updates while it is
dragged) does not re-plan inside its message's handler: the queue runs :data:`COALESCE_S` later
on the kernel's event loop, so that the changes the kernel has received meanwhile (ipykernel
handles one message per turn of its loop) make one re-plan, with the last value. ipywidgets'
front end adds its own throttle: it keeps one message per control in flight until the kernel
is idle again, and merges the values moved meanwhile into the next one.
A setting that cannot be planned (a :class:`~walklib.PlanError`, or a ``ValueError`` or
``TypeError`` such as a ``None`` value) shows its message in the explorer, puts the controls back
at the last setting that worked, and keeps that setting's plan and figure. While a change
re-plans, the explorer shows a busy sign; its Reset button restores the first setting.

In the browser, the figure's ``<img>`` runs a few lines of JavaScript when it loads
(:data:`ON_LOAD`): in JupyterLab and Notebook 7 it marks the explorer
``data-lm-suppress-shortcuts`` and keeps its ``focusin`` and ``mousedown`` events from the
notebook (which would make the cell active and take the focus), so that the arrow keys on a
focused drop-down or slider change it instead of moving the notebook's cell. The mark goes on
each focusable control too (and on those added later): Lumino matches a shortcut's selector
(Notebook 7's ``... :focus``) on the focused element itself before it looks at the element's
ancestors for the mark. And on a page
without a kernel (the book's HTML, which
embeds the widget state) it shows the explorer's "snapshot" notice and switches its controls off.

The figure is drawn with Agg outside pyplot (so the inline backend never shows it twice) and
shown as a PNG ``<img>`` in an ``ipywidgets.HTML``: the image is part of the widget state, so a
page rendered without a kernel (the book's HTML) shows the executed state.
"""
from __future__ import annotations

import asyncio
import base64
import contextlib
import html
import io

import ipywidgets as widgets
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from ..errors import PlanError

#: What a setting may raise that the explorer shows as a message instead of a traceback.
SETTING_ERRORS = (PlanError, ValueError, TypeError)
#: Run by the figure's image when it loads, in the page (see the module's docstring).
ON_LOAD = ("var e=this.closest('.walklib-explorer');if(!e)return;"
           "var keys=()=>[e,...e.querySelectorAll('select,input,textarea,button,[tabindex]')]"
           ".forEach(x=>x.setAttribute('data-lm-suppress-shortcuts','true'));keys();"
           "if(!e.dataset.walklibKeys){e.dataset.walklibKeys='1';"
           "new MutationObserver(keys).observe(e,{subtree:true,childList:true});"
           "['focusin','mousedown'].forEach(t=>e.addEventListener(t,v=>v.stopPropagation()));}"
           "if(!document.querySelector("
           "'script[type=\"application/vnd.jupyter.widget-state+json\"]'))"
           "return;e.classList.add('walklib-static');"
           "if(!document.getElementById('walklib-static-css')){"
           "var c=document.createElement('style');c.id='walklib-static-css';"
           "c.textContent='.walklib-static .walklib-notice-box{display:block!important}"
           ".walklib-static .widget-slider,.walklib-static .widget-vslider,"
           ".walklib-static select,.walklib-static input,.walklib-static button"
           "{pointer-events:none}';document.head.appendChild(c);}"
           "var off=()=>{e.querySelectorAll('input,select,button,textarea').forEach("
           "x=>{x.disabled=true;});"
           "e.querySelectorAll('.noUi-target').forEach(x=>x.setAttribute('disabled','true'));"
           "e.querySelectorAll('[tabindex]').forEach(x=>x.setAttribute('tabindex','-1'));};off();"
           "if(!e.dataset.walklibOff){e.dataset.walklibOff='1';"
           "new MutationObserver(off).observe(e,{subtree:true,childList:true});}")
#: The notice a page without a kernel shows on each explorer.
STATIC_NOTICE = (
    '<div class="walklib-notice-box" style="display: none; border-left: 4px solid #c77c00; '
    'background: #fff6e5; padding: 0.4em 0.8em;">'
    "<b>A snapshot: the controls are switched off.</b> No Python runs on this page, so the "
    "explorer shows the setting it was executed with. To play with it, open this chapter in "
    "Jupyter (<code>make lab</code>, or a launch button at the top of the page when the book "
    "has one) or run the app (<code>make app</code>).</div>")
#: How long (s) a change from the browser waits for the changes behind it before the explorer
#: re-plans (once, with the newest): the kernel dispatches a queued message in about 1 ms.
COALESCE_S = 0.02
#: The busy sign shown while a change re-plans.
BUSY = '<span style="color: #555;">&#x23F3; planning&hellip;</span>'

#: Resolution of the explorers' images (dots per inch): enough for 10-pt labels, fast to draw.
DPI = 80
#: PNG compression level (0-9): 1 makes files about 10 % larger than 9, and is faster.
PNG_COMPRESSION = 1


def from_browser(change) -> bool:
    """Whether a traitlets ``change`` of a widget's ``value`` came from the browser: ipywidgets
    sets such a value inside ``set_state``, which holds it in the widget's property lock.

    Examples
    --------
    >>> slider = widgets.IntSlider()
    >>> seen = []
    >>> slider.observe(lambda change: seen.append(from_browser(change)), names="value")
    >>> slider.value = 3                      # from Python
    >>> slider.set_state({"value": 4})        # as a message from the browser is applied
    >>> seen
    [False, True]
    """
    owner = (change or {}).get("owner")
    return "value" in getattr(owner, "_property_lock", {})


def _running_loop():
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


class ExplorerFigure(Figure):
    """A matplotlib figure that displays itself as a PNG in a notebook (``_repr_png_``), also
    where no pyplot backend is active (it is drawn outside pyplot)."""

    def _repr_png_(self) -> bytes:
        out = io.BytesIO()
        self.savefig(out, format="png")
        return out.getvalue()


def new_figure(width: float, height: float) -> Figure:
    """A figure of ``width`` x ``height`` inches drawn by Agg, outside pyplot.

    Examples
    --------
    >>> fig = new_figure(3, 2)
    >>> fig.canvas.get_width_height(), fig._repr_png_()[:4]
    ((240, 160), b'\\x89PNG')
    """
    figure = ExplorerFigure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


class FigureImage:
    """A matplotlib figure shown as a PNG image in an ``ipywidgets.HTML`` (``.widget``).

    The first :meth:`show` lays the figure out (constrained layout); the layout is then frozen so
    that later draws only redraw. :meth:`show` can be told which ``artists`` changed: if every
    Axes keeps its limits, title and labels since the last full draw, only those artists are
    drawn again, over that draw's saved background (blitting); otherwise the figure is drawn
    whole and the background saved again.

    Examples
    --------
    >>> fig = new_figure(3, 2)
    >>> (falling,) = fig.subplots().plot([0, 1], [1, 0])
    >>> image = FigureImage(fig)
    >>> image.show("a falling line", [falling])
    >>> image.png[:4], 'alt="a falling line"' in image.widget.value, image.full_draws
    (b'\\x89PNG', True, 1)
    >>> falling.set_ydata([0.9, 0.1])           # same limits: only the line is drawn again
    >>> image.show("a falling line", [falling])
    >>> image.full_draws
    1
    """

    def __init__(self, figure: Figure):
        self.figure = figure
        self.widget = widgets.HTML(layout=widgets.Layout(width="auto"))
        self.widget.add_class("walklib-figure")
        self.png = b""
        #: How many times the whole figure was drawn (the rest were blits).
        self.full_draws = 0
        self._background = None
        self._key = None

    def relayout(self) -> None:
        """Lay the figure out again at the next :meth:`show` (after its axes were replaced)."""
        self.figure.set_layout_engine("constrained")
        self.full_draws = 0
        self._background = self._key = None

    def _layout_key(self):
        return tuple((ax.get_xlim(), ax.get_ylim(), ax.get_title(), ax.get_title("left"),
                      ax.get_xlabel(), ax.get_ylabel()) for ax in self.figure.axes)

    def show(self, alt: str, artists=()) -> None:
        """Draw the figure (or only the changed ``artists``); show it with the text ``alt``."""
        canvas = self.figure.canvas
        key = self._layout_key()
        if not (artists and self._background is not None and key == self._key):
            visible = [artist.get_visible() for artist in artists]
            for artist in artists:
                artist.set_visible(False)
            canvas.draw()
            self.full_draws += 1
            if self.full_draws == 1 and self.figure.get_layout_engine() is not None:
                self.figure.set_layout_engine("none")  # keep the first layout: draws are 3x faster
                key = self._layout_key()
            self._background, self._key = canvas.copy_from_bbox(self.figure.bbox), key
            for artist, shown in zip(artists, visible):
                artist.set_visible(shown)
        else:
            canvas.restore_region(self._background)
        for artist in artists:
            artist.axes.draw_artist(artist)
        self._encode(alt)

    def _encode(self, alt: str) -> None:
        canvas = self.figure.canvas
        width, height = canvas.get_width_height(physical=True)
        image = Image.frombuffer("RGBA", (width, height), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        out = io.BytesIO()
        # 256 colours lose nothing visible in these line plots; the PNG is 2.5x smaller, faster
        image.convert("RGB").quantize(256, method=Image.Quantize.FASTOCTREE).save(
            out, format="png", compress_level=PNG_COMPRESSION)
        self.png = out.getvalue()
        data = base64.b64encode(self.png).decode("ascii")
        self.widget.value = (f'<img src="data:image/png;base64,{data}" alt="{html.escape(alt)}" '
                             f'width="{width}" style="max-width: 100%; height: auto;" '
                             f'onload="{html.escape(ON_LOAD)}">')


class Explorer(widgets.VBox):
    """Base of the explorers: ``controls``, ``plan``, ``figure``, the message, summary, busy sign,
    snapshot notice and Reset button.

    Subclasses build their controls, call :meth:`_observe` on each, implement :meth:`_compute`
    (make the plan, raising a :data:`SETTING_ERRORS` error if it cannot be made) and
    :meth:`_redraw` (update the figure and the summary for ``self.plan``), and call
    :meth:`_ready` at the end of their ``__init__`` (which records the setting to reset to).
    """

    def __init__(self, figure: Figure, **kwargs):
        super().__init__(**kwargs)
        self.add_class("walklib-explorer")
        self.controls: dict = {}
        self.plan = None
        self.image = FigureImage(figure)
        self.message = widgets.HTML()
        self.message.add_class("walklib-message")
        self.summary = widgets.HTML()
        self.summary.add_class("walklib-summary")
        self.status = widgets.HTML(layout=widgets.Layout(min_width="8em"))
        self.status.add_class("walklib-status")
        self.notice = widgets.HTML(STATIC_NOTICE)   # its box hidden until ON_LOAD shows it
        self.notice.add_class("walklib-notice")
        self.reset_button = widgets.Button(description="Reset", icon="",
                                           tooltip="Back to the explorer's first setting",
                                           layout=widgets.Layout(width="auto"))
        self.reset_button.add_class("walklib-reset")
        self.reset_button.on_click(lambda _: self.reset())
        self._holding = 0
        self._good: dict = {}
        self._initial: dict = {}
        self._jobs: dict = {}         # the latest-wins queue: job -> None, in request order
        self._draining = self._scheduled = False
        #: How many re-plans the queue ran (a burst of changes from the browser makes fewer).
        self.replans = 0

    @property
    def figure(self) -> Figure:
        """The live matplotlib figure (its lines hold the current plan's data)."""
        return self.image.figure

    def _observe(self, name: str, widget) -> None:
        """Make ``widget`` control ``name``: setting its value re-plans and redraws."""
        self.controls[name] = widget
        widget.observe(self._changed, names="value")

    def _ready(self) -> None:
        """Record the current setting as the last good one and as the one Reset restores."""
        self._good = self._state()
        self._initial = dict(self._good)

    def _state(self) -> dict:
        """What :meth:`_restore` needs to put the controls back: their values by name."""
        return {name: widget.value for name, widget in self.controls.items()}

    def _restore(self, state: dict) -> None:
        """Put the controls back at ``state`` (from :meth:`_state`) without re-planning."""
        with self.holding():
            for name, value in state.items():
                if name in self.controls:
                    self.controls[name].value = value

    def _changed(self, change=None) -> None:
        if not self._holding:
            self._request(deferred=from_browser(change))

    def _request(self, job=None, deferred: bool = False) -> None:
        """Queue ``job`` (default :meth:`update`) in the latest-wins queue and run the queue.

        A job already queued moves to the end instead of running twice; a job requested while
        another runs runs after it. With ``deferred`` (a change from the browser) and an event
        loop running in this thread (a kernel), the queue runs :data:`COALESCE_S` later, after
        the messages the kernel holds by then; otherwise at once, before this returns.
        """
        job = job or self.update
        self._jobs.pop(job, None)
        self._jobs[job] = None
        if self._draining:
            return
        loop = _running_loop() if deferred else None
        if loop is None:
            self._drain()
        elif not self._scheduled:
            self._scheduled = True
            self.status.value = BUSY
            loop.call_later(COALESCE_S, self._drain)

    def _drain(self) -> None:
        self._scheduled = False
        if self._draining:
            return
        self._draining = True
        try:
            while self._jobs:
                job = next(iter(self._jobs))
                del self._jobs[job]
                self.replans += 1
                job()
        finally:
            self._draining = False

    def update(self) -> bool:
        """Re-plan from the controls and redraw; on a bad setting show why, put the controls
        back at the last setting that worked and keep its plan.

        Returns True if the plan was updated.
        """
        self.status.value = BUSY
        try:
            try:
                result = self._compute()
            except SETTING_ERRORS as error:
                self.refuse(error)
                return False
            self.plan = result
            self.message.value = ""
            self._redraw()
            self._good = self._state()
            return True
        finally:
            self.status.value = ""

    def refuse(self, error: Exception) -> None:
        """Show why a setting cannot be planned and put the controls back where they worked."""
        self.show_error(error)
        if self._good:
            self._restore(self._good)

    def reset(self) -> None:
        """Back to the explorer's first setting (the Reset button)."""
        self._restore(self._initial)
        self._request()

    def show_error(self, error: Exception) -> None:
        """Show ``error``'s message (never a traceback) and say that the last good plot is kept."""
        kept = (" The controls are back at the last setting that worked, which the figure shows."
                if self.plan is not None else "")
        self.message.value = (f'<div style="color: #a40000;"><b>Cannot plan this setting:</b> '
                              f"{html.escape(str(error))}{kept}</div>")

    def _compute(self):
        """Make ``self.plan`` from the controls, or raise a :data:`SETTING_ERRORS` error."""
        raise NotImplementedError

    def _redraw(self) -> None:
        """Update the figure and the summary for ``self.plan``."""
        raise NotImplementedError

    @contextlib.contextmanager
    def holding(self):
        """Context in which control changes do not re-plan (to change several controls at once)."""
        self._holding += 1
        try:
            yield
        finally:
            self._holding -= 1
