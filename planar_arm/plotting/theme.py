"""One look for every figure: sizes (plain or projector), one palette, figures that redraw fast.

* :class:`Style` holds the sizes for one viewing situation, :data:`PLAIN` for a laptop,
  :data:`PROJECTOR` for the back row of a lecture hall; :func:`set_projector` picks one for
  everything made afterwards, :func:`style` says which is in force.
* The palette is Okabe and Ito's, distinguishable with the common colour-vision
  deficiencies; the constants below name what each colour draws.
* :func:`new_figure` makes a figure that pyplot does not manage (an ipympl canvas under
  ``%matplotlib widget``); :func:`finish` lays it out once and caches its unchanging parts
  (:class:`StaticBackground`), so that a slider event redraws only what moves.
"""

import contextlib
import itertools
import threading
import warnings
from dataclasses import dataclass

import matplotlib
import numpy as np
from matplotlib import artist as martist
from matplotlib import ticker
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .._validate import as_finite, count

__all__ = ["Style", "PLAIN", "PROJECTOR", "set_projector", "style", "LockedFigure", "drawing_lock", "inches",
           "new_figure", "WIDEST", "subplots", "MOST_AXES", "freeze_layout", "StaticBackground", "relayout",
           "finish", "legend", "style_axes", "nice_ticks", "tick_look", "style_colorbar", "run_colours"]


@dataclass(frozen=True)
class Style:
    """Sizes for one viewing situation.

    Attributes
    ----------
    font : float
        Font size in points of labels (ticks, legends and notes are 0.85 of it: `small`; titles 1.05).
    line : float
        Line width of the arm's links in points; other lines are fractions of it.
    marker : float
        Marker size of joints and targets in points.
    scale : float
        Factor on every figure size.
    widget_font : str
        CSS font size of the widget controls.
    widget_width : str
        CSS width of a slider.
    compact : bool
        Fewer ticks and shorter titles and legends, so that big text fits a small room.
    """

    font: float
    line: float
    marker: float
    scale: float
    widget_font: str
    widget_width: str
    compact: bool = False

    @property
    def small(self):
        """The font size of tick labels, legends and notes on a plot: 0.85 of `font`."""
        return 0.85 * self.font


#: Sizes for a laptop screen.
PLAIN = Style(font=10, line=3.5, marker=8, scale=1.0, widget_font="13px", widget_width="300px")
#: Sizes for the back row of a lecture hall.
PROJECTOR = Style(font=17, line=5.0, marker=13, scale=1.45, widget_font="20px", widget_width="340px",
                  compact=True)

SETTINGS = {"projector": False}
#: matplotlib's defaults for a notebook's own plots in projector mode, thicker by the styles' ratio
#: (an explorer's artists take their sizes from the style itself).
PROJECTOR_RC = {"lines.linewidth": 1.5 * PROJECTOR.line / PLAIN.line,
                "patch.linewidth": 1.0 * PROJECTOR.line / PLAIN.line,
                "lines.markersize": 6.0 * PROJECTOR.marker / PLAIN.marker}


def set_projector(on=True):
    """Switch projector mode on (or off) for every figure and widget made afterwards; for a
    notebook's own plots also matplotlib's default line widths (:data:`PROJECTOR_RC`).

    Examples
    --------
    >>> set_projector(True); style().font
    17
    >>> set_projector(False); style().font
    10
    """
    if not isinstance(on, (bool, np.bool_)):
        raise ValueError(f"on must be True or False, got {on!r}")
    SETTINGS["projector"] = bool(on)
    plain = {k: matplotlib.rcParamsDefault[k] for k in PROJECTOR_RC}
    matplotlib.rcParams.update(PROJECTOR_RC if on else plain)


def style(projector=None):
    """The :class:`Style` in force: ``projector`` True/False, or None for the module setting."""
    if projector is None:
        projector = SETTINGS["projector"]
    return PROJECTOR if projector else PLAIN


# ---- the palette: Okabe–Ito, and the neutrals ------------------------------------------
BLUE, ORANGE, GREEN, VERMILLION = "#0072B2", "#E69F00", "#009E73", "#D55E00"
PURPLE, SKY, YELLOW, BLACK, GREY = "#CC79A7", "#56B4E9", "#F0E442", "#000000", "#8C8C8C"
# What they draw.
LINK, CYLINDER, ROD, TRAVEL = "#2b3a55", "#6b7f9e", ORANGE, "#f5d9a0"
JOINT_FACE, GRIPPER, TARGET, GHOST = "white", VERMILLION, YELLOW, "#7f8c8d"   # the target: no run's colour
FRAME_X, FRAME_Y = VERMILLION, GREEN
GRID, LIGHT = "#dddddd", "#E6E6E6"
#: Curves told apart by a parameter (step sizes, dampings), and the Jacobian's arrows (joints).
CURVES = (BLUE, VERMILLION, PURPLE, GREEN)
#: ... and their markers, which tell them apart where colours do not (purple and green, to deuteranopia).
MARKERS = ("o", "s", "^", "D")
ARROWS = (BLUE, SKY, GREEN, GREY)      # the two turning joints in blues; not the rod's orange
#: The two branches of the solution family.
BRANCH_COLOURS = (BLUE, ORANGE)
#: Each IK run's colour by its method, in every figure; a method's further runs take OTHER_RUNS.
METHOD_COLOURS = {"newton": BLACK, "gradient": GREEN}
OTHER_RUNS = (PURPLE, BLUE, ORANGE, SKY)


def run_colours(results):
    """One colour per IK run: its method's (:data:`METHOD_COLOURS`, Newton black, gradient
    descent green), or for a method's second run and later the next of :data:`OTHER_RUNS`."""
    colours, seen, others = [], set(), itertools.cycle(OTHER_RUNS)
    for r in results:
        own = METHOD_COLOURS.get(r.method) if r.method not in seen else None
        colours.append(own or next(others))
        seen.add(r.method)
    return colours


def is_ipympl():
    """Whether matplotlib's backend is ipympl (``%matplotlib widget``)."""
    backend = matplotlib.get_backend().lower()
    return "ipympl" in backend or backend == "widget"


class LockedFigure(Figure):
    """A Figure that one thread at a time draws: ``with fig.lock:`` keeps its draws waiting.

    JupyterLab can send ipympl's requests for a picture to a kernel subshell, whose thread
    would otherwise draw the figure (and hide its cached parts) while the main thread lays
    it out for a new size.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.lock = threading.RLock()

    def draw(self, renderer):
        with self.lock:
            super().draw(renderer)


def drawing_lock(fig):
    """``with drawing_lock(fig):`` no other thread draws `fig` meanwhile. A :class:`LockedFigure`'s
    lock; for any other figure (or None) there is nothing to hold."""
    return getattr(fig, "lock", contextlib.nullcontext())


def inches(figsize):
    """`figsize` checked: (width, height) in inches, both > 0, as an array."""
    size = as_finite(figsize, "figsize")
    if size.shape != (2,) or not (size > 0).all():
        raise ValueError(f"figsize must be (width, height) in inches, both > 0, got {figsize!r}")
    return size


def new_figure(figsize=(6, 6), projector=None, offscreen=False):
    """A figure that is not managed by pyplot (so a notebook never shows it twice).

    Under ipympl (``%matplotlib widget``) its canvas is an ipympl Canvas widget, ready to
    be put into a widget layout; otherwise, or when `offscreen`, an Agg canvas.

    Parameters
    ----------
    figsize : (float, float)
        Width and height in inches, before the style's scale.
    projector : bool, optional
        Projector mode; default the module setting.
    offscreen : bool, default False
        An Agg canvas even under ipympl: for frames drawn to a file or to HTML, which an
        ipympl canvas would also send to the browser one by one.

    Returns
    -------
    LockedFigure
    """
    fig = LockedFigure(figsize=tuple(inches(figsize) * style(projector).scale), dpi=100)
    if is_ipympl() and not offscreen:
        try:
            from ipympl.backend_nbagg import Canvas, FigureManager
            FigureManager(Canvas(fig), 0)
            return fig
        except Exception:  # pragma: no cover - ipympl missing or changed: a still image instead
            pass
    FigureCanvasAgg(fig)
    return fig


#: The widest a notebook's own plot grows in projector mode, in inches at 100 dpi: a cell's output
#: in JupyterLab at 1280 × 720 with its side bar collapsed is 1085 px wide beside a desktop
#: browser's scroll bar (1100 where scroll bars overlay), and ipympl adds 8.
WIDEST = 10.6


#: The most rows (or columns) of axes :func:`subplots` makes.
MOST_AXES = 50


def subplots(nrows=1, ncols=1, figsize=(9, 4), **kwargs):
    """pyplot's ``subplots`` for a notebook's own plot: constrained layout, and in projector
    mode larger by the style's scale (but at most :data:`WIDEST` inches wide), so that its
    text has room. Style each axes with :func:`style_axes` once it has its titles and legend.

    Returns
    -------
    fig : Figure
    axes : Axes or array of Axes
    """
    import matplotlib.pyplot as plt
    nrows, ncols = count(nrows, "nrows", 1, MOST_AXES), count(ncols, "ncols", 1, MOST_AXES)
    w, h = inches(figsize)
    grow = min(style().scale, max(1.0, WIDEST / w))
    return plt.subplots(nrows, ncols, figsize=(w * grow, h * grow), layout="constrained", **kwargs)


def freeze_layout(fig):
    """Lay the figure out (constrained layout), then keep the positions fixed.

    Constrained layout costs more than the rest of a redraw, so it runs only here. Where an
    axes keeps a fixed shape, one pass may not settle it: a square basin map beside its colour
    bar had the legend over its y label. Another pass, from the last one's positions, then runs
    (only then, as it costs as much again; up to three in all: matplotlib 3.8 needs three there).
    """
    fig.set_layout_engine("constrained")
    for _ in range(3):
        fig.draw_without_rendering()
        renderer = fig.canvas.get_renderer()
        if not any(legend.get_window_extent(renderer).overlaps(ax.get_tightbbox(renderer))
                   for legend in fig.legends for ax in fig.axes):
            break
    fig.set_layout_engine("none")


class StaticBackground(martist.Artist):
    """Draws a figure's unchanging parts once, then pastes them from a saved raster.

    The axes' backgrounds, axis lines, ticks, tick labels, titles and the artists in
    `extra` are hidden from the normal draw and drawn by this artist, which sits below
    everything else. On an Agg canvas (Agg, ipympl) it keeps the pixels and reuses them
    while the renderer, the figure's size, resolution and every axes' limits and position
    stay the same; any change (zoom, pan, a HiDPI screen, new limits) redraws them, and a
    ``savefig`` draws them whole, at any dpi, without touching the cache. A full
    ``fig.canvas.draw()`` then costs only the changing artists, which is what keeps a slider
    event within a frame; the picture is the same as without it.

    Parameters
    ----------
    fig : Figure
        Already laid out (see :func:`freeze_layout`).
    extra : iterable of Artist
        Further artists that never change (a workspace disc, a legend).

    Attributes
    ----------
    panels : list of Axes
        The axes whose parts are cached.
    parts : list of Artist
        What this artist draws, in order.
    """

    def __init__(self, fig, extra=()):
        super().__init__()
        self.set_zorder(-1e9)
        self.panels = list(fig.axes)
        if not (isinstance(extra, (list, tuple)) and all(isinstance(a, martist.Artist) for a in extra)):
            raise ValueError("extra must be a list or tuple of matplotlib artists (the figure's "
                             "unchanging ones, such as a workspace disc)")
        self.parts = []
        for ax in self.panels + [None]:  # each axes' parts in its own draw order, then the rest
            parts = [a for a in extra if a.axes is ax]
            if ax is not None:
                parts += [ax.patch, ax.xaxis, ax.yaxis, *ax.spines.values(), ax.title]
            patch = getattr(ax, "patch", None)
            self.parts += sorted(parts, key=lambda a: (a is not patch, a.get_zorder()))
        self._show_parts(False)
        self.key = self.pixels = None
        fig.add_artist(self)

    def state(self, renderer):
        """What the cached pixels depend on: the renderer, sizes, and every axes' limits and place."""
        for ax in self.panels:
            ax.apply_aspect()
        return (id(renderer), renderer.get_canvas_width_height(), self.figure.dpi,
                tuple(tuple(ax.viewLim.bounds) + tuple(ax.get_position().bounds) + (ax.get_title(),)
                      for ax in self.panels))

    def draw(self, renderer):
        if not self.get_visible():
            return
        # A savefig draws the parts whole and leaves the cache alone: it first lays the figure
        # out with drawing switched off, on the very renderer it then draws with.
        cached = not self.figure.canvas.is_saving() and hasattr(renderer, "copy_from_bbox")
        key = self.state(renderer)
        if cached and key == self.key:
            renderer.restore_region(self.pixels)
            return
        for a in self.parts:
            a.set_visible(True)
            a.draw(renderer)
            a.set_visible(False)
        if cached:
            self.key, self.pixels = key, renderer.copy_from_bbox(self.figure.bbox)

    def _show_parts(self, on):
        """Let the cached parts draw as ordinary artists (`on`), this artist then drawing nothing,
        or hide them from the normal draw again (its own)."""
        for a in self.parts:
            a.set_visible(on)
        self.set_visible(not on)

    def invalidate(self):
        """Draw the parts anew at the next draw (call it when one of them has changed)."""
        self.key = None

    @contextlib.contextmanager
    def paused(self):
        """Within the block the cached parts draw as ordinary artists (a layout that must see
        them, such as an export's at another size) and this artist draws nothing."""
        self._show_parts(True)
        try:
            yield self
        finally:
            self._show_parts(False)
            self.invalidate()

    @classmethod
    def paused_in(cls, fig):
        """A context in which every StaticBackground of `fig` is :meth:`paused`."""
        stack = contextlib.ExitStack()
        for bg in [a for a in fig.artists if isinstance(a, cls)]:
            stack.enter_context(bg.paused())
        return stack


def relayout(fig):
    """Lay `fig` out again for its new size (:func:`freeze_layout`), its cached parts included.

    Constrained layout measures only visible artists, so every :class:`StaticBackground`
    is paused while it runs (and draws its parts anew afterwards).

    Returns
    -------
    bool
        Whether the axes and their decorations fit into the figure at this size: no axes
        collapsed by constrained layout, nothing sticking out.
    """
    with StaticBackground.paused_in(fig), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)  # "constrained_layout not applied ..."
        freeze_layout(fig)
        decorated = fig.get_tightbbox(fig.canvas.get_renderer())
    return fig.bbox_inches.padded(0.02).count_contains(decorated.corners()) == 4 and not caught


def finish(fig, extra=()):
    """Lay `fig` out once and cache its static parts (:class:`StaticBackground`); returns fig."""
    freeze_layout(fig)
    StaticBackground(fig, extra)
    return fig


def legend(fig, handles, loc, projector=None, **kwargs):
    """A figure legend outside the axes (constrained layout makes room for it), in the style's size.

    `loc` is one of matplotlib's "outside" places without the word, e.g. ``"lower center"``.
    """
    return fig.legend(handles=handles, loc=f"outside {loc}", frameon=False,
                      fontsize=style(projector).small, **kwargs)


def style_axes(ax, projector=None):
    """Ticks, spines, labels, title and legend of `ax` in the style's sizes; returns ax.

    A few fixed-count ticks and a title at a fixed height: most of a redraw's cost is tick
    labels and the title's overlap search, so both are kept small.
    """
    s = style(projector)
    for axis in (ax.xaxis, ax.yaxis):
        if axis.get_scale() == "log":
            axis.set_major_locator(ticker.LogLocator(base=10, numticks=6))
            axis.set_major_formatter(ticker.LogFormatterSciNotation())
        else:       # iterations (against a log error) are whole numbers
            axis.set_major_locator(nice_ticks(integer=ax.get_yscale() == "log"))
        axis.set_minor_locator(ticker.NullLocator())
        axis.label.set_fontsize(s.font)
    ax.set_title(ax.get_title(), y=1.01, fontsize=1.05 * s.font)    # a fixed y: no overlap search
    ax.tick_params(**tick_look(s))
    ax.spines[:].set_linewidth(0.25 * s.line)
    if ax.get_legend() is not None:
        for text in ax.get_legend().get_texts():
            text.set_fontsize(s.small)
    return ax


def nice_ticks(most=6, integer=False):
    """A locator of at most `most` + 1 ticks, 1, 2 or 5 × 10^k apart (whole numbers if `integer`);
    `most` = "auto": as many as the axis's length has room for at its tick labels' size."""
    return ticker.MaxNLocator(most, steps=[1, 2, 5, 10], integer=integer)


def tick_look(s):
    """The tick keywords (``Axes.tick_params``) of the :class:`Style` `s`: label size, width, length."""
    return dict(labelsize=s.small, width=0.3 * s.line, length=0.9 * s.marker / 2)


def style_colorbar(bar, label, projector=None):
    """Label a colour bar and size its text as :func:`style_axes` does an axes'; returns bar."""
    s = style(projector)
    bar.set_label(label, fontsize=s.font)
    bar.ax.tick_params(**tick_look(s))
    bar.outline.set_linewidth(0.25 * s.line)
    return bar
