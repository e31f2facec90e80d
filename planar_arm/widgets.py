r"""Interactive explorers for the sheet, each one call in a notebook.

==========================  ==============================================================
:func:`fk_explorer`         sliders α1, α2, l2; the arm, (x_e, y_e, θ_e), R(α1)·T(l1)·R(α2)·T(l2)
:func:`jacobian_explorer`   the same sliders; J(q), its columns as arrows, the ellipse, σ1, σ2
:func:`ik_explorer`         Newton or gradient descent from q0 to t, animated k = 0…n
:func:`race`                Newton and gradient descent side by side, one Play control
:func:`family_explorer`     the race in joint space: both runs on the solution family
:func:`basin_explorer`      basins of attraction of a grid of starts; method, α, l2, colouring
==========================  ==============================================================

Each explorer is an :class:`Explorer` (an :class:`ipywidgets.VBox`) assembled from small
parts: a control panel (:class:`Controls`), a figure view (:class:`FigureView`), a status
line (:class:`StatusLine`) and, for the IK explorers, the runs (:class:`Runs`), a run
table (:func:`run_table`) and a player (:class:`Player`). Its controls and drawings are
attributes (``w.sliders["a1"]``, ``w.status``, ``w.play``, ``w.result``, ``w.arm_artist``),
so tests and notebooks can set ``.value`` and read what is drawn. Angles are degrees on
every slider and table, radians inside.

Figures persist: an event updates the artists of :mod:`planar_arm.plotting` in place
and asks for one redraw. Under ``%matplotlib widget`` the figure is an ipympl canvas
(zoom and pan included); otherwise a still image refreshed from the kernel. Sliders that
re-solve use ``continuous_update=False``; the joint and iteration sliders follow the
mouse. Nothing raises into the notebook: a failed event says why in the status line
and keeps the last good drawing.

Parameters the explorers share (each explorer's docstring adds its own, and where it differs):

arm : Arm
    The arm; default the sheet's, :data:`planar_arm.sheet.ARM` (:data:`planar_arm.PS05_ARM`).
q0_deg : sequence of float, shape (n,)
    The joint sliders' start (the IK start q0), angles in degrees; default the sheet's
    (90°, 0°, 8). It must lie within the joint limits.
target : sequence of float, optional
    t = (x, y), or (x, y, θ in degrees) with ``pose=True``; default the sheet's (5, 10)
    (θ = 0°).
pose : bool
    Solve for the full pose (x, y, θ).
method : {"newton", "gradient"}
alpha, alpha_newton, alpha_gradient : float, optional
    Step sizes in [1e-4, 2]; default the sheet's: 0.1 for Newton, 0.01 for gradient descent
    (from the sheet's start Newton needs 5 steps with α = 1, 153 with 0.1).
max_iter : int
    Iteration cap, 1…5000.
projector : bool, optional
    Projector mode; default :func:`planar_arm.plotting.set_projector`'s setting.

Examples
--------
>>> w = ik_explorer()
>>> w.result.status, w.result.nit, w.play.max
('converged', 153, 153)
>>> w.sliders["x"].value = 21.0
>>> w.result.status
'out_of_reach'
"""

import asyncio
import contextlib
import html
import io
import math
import os
import re
import time

import ipywidgets as widgets
import numpy as np
from matplotlib.image import imsave

from . import convergence, ik, pinv, plotting, screen, sheet
from ._validate import as_finite, as_vector, choice, count, positive, scalar
from .arm import L2_LIMITS_TEXT, as_arm
from .transforms import wrap_angle

__all__ = ["fk_explorer", "jacobian_explorer", "ik_explorer", "race", "family_explorer", "basin_explorer",
           "Explorer", "Controls", "StatusLine", "FigureView", "Player", "Runs", "run_table", "KEYS_JS"]

INVERSE_OPTIONS = [("auto", "auto"), ("right  Jᵀ(JJᵀ)⁻¹", "right"), ("SVD  VW⁺Uᵀ", "svd"),
                   ("damped  Jᵀ(JJᵀ+λ²I)⁻¹", "damped"), ("inverse  J⁻¹", "inv")]
#: J counts as close to singular when σ_min < SINGULAR · σ_max.
SINGULAR = 1e-3
#: The basin explorer's α slider range per method: where something happens within a cap of about 100.
ALPHA_RANGES = {"newton": (0.05, 2.5), "gradient": (1e-3, 0.1)}
#: The largest iteration cap an explorer takes: a re-solve stays within seconds.
MAX_CAP = 5000

#: Run once an explorer is on the page (a :func:`~planar_arm.screen.page_script` body): Lab's command-mode
#: shortcuts stay out of its controls (ArrowDown on a dropdown moved to another cell, "d d" deleted
#: the explorer's cell), and Tab leaves every ipympl figure on the page, the notebook's own figures
#: too (ipympl's canvas keeps every key for matplotlib, so Tab could not get past a figure).
#: Lumino matches a shortcut's selector from the focused element up and stops at an element marked
#: data-lm-suppress-shortcuts, so the mark goes on a control for each key without Ctrl, Alt or ⌘.
#: Home and End on a slider go to the ends of its range now (noUiSlider's keys keep the range the
#: slider was made with: End on "iteration k" stopped at the first run's length): through the
#: readout, which clamps. Play's icon buttons get names, and status lines the role "status".
KEYS_JS = """
  // Escape gives the focus back to the notebook (in JupyterLab), out of the explorer.
  root.addEventListener('keydown', (e) => e.key === 'Escape' && root.closest('.jp-Notebook')?.focus());
  const mark = () => {   // for screen readers: Play's buttons named, status lines read out, sliders
    root.querySelectorAll('.widget-play button:not([aria-label])').forEach((b) => {
      b.title = b.ariaLabel = ['play / pause', 'stop', 'repeat'][[...b.parentElement.children].indexOf(b)];
    });
    root.querySelectorAll('.planar-arm-status:not([role])').forEach((s) => s.setAttribute('role', 'status'));
    root.querySelectorAll('.widget-slider').forEach((s) => {   // a slider says what its readout shows
      const handle = s.querySelector('.noUi-handle');          // (α 0.1, not noUiSlider's own -1, the
      const text = s.querySelector('.widget-readout')?.textContent.trim();      // log slider's exponent)
      if (handle && text && handle.getAttribute('aria-valuetext') !== text) {
        handle.setAttribute('aria-valuetext', text);
      }
    });
  };
  mark();
  new MutationObserver(mark).observe(root, {childList: true, subtree: true});   // parts rendered later
  // (it runs at every change of a readout, a frame of Play: only what differs is touched; noUiSlider
  // sets its aria-valuetext before the readout changes, so the readout's text comes last)
  if (window.planarArmKeys) return;
  window.planarArmKeys = true;
  // A key on a control stays with it: JupyterLab would take a, b, m, d d or an arrow as a command
  // on the notebook's cells. A key with Ctrl, Alt or ⌘ (Ctrl+B, Ctrl+S), or Escape, is for Lab.
  // Lab skips an element marked so; the mark is set here, on the window, before Lab's listener
  // on the document sees the key (JupyterLab listens as the key bubbles up, JupyterLite on its way down).
  window.addEventListener('keydown', (e) => {
    const control = e.target.closest?.('.planar-arm') && e.target;
    if (!control) return;
    const forLab = e.ctrlKey || e.altKey || e.metaKey || e.key === 'Escape';
    control.toggleAttribute('data-lm-suppress-shortcuts', !forLab);
  }, true);
  document.addEventListener('keydown', (e) => {
    const t = e.target;
    if (e.key === 'Tab' && t.closest?.('.jupyter-matplotlib-canvas-div')) return e.stopPropagation();
    const readout = (e.key === 'Home' || e.key === 'End') && t.classList?.contains('noUi-handle')
      && t.closest('.planar-arm .widget-slider')?.querySelector('.widget-readout[contenteditable=true]');
    if (!readout) return;
    e.preventDefault();
    e.stopPropagation();
    readout.textContent = e.key === 'End' ? '999999999' : '-999999999';
    readout.dispatchEvent(new KeyboardEvent('keydown', {key: 'Enter', keyCode: 13, bubbles: true}));
  }, true);
"""

PROJECTOR_CSS = """<style>
.planar-arm-projector .widget-label, .planar-arm-projector .widget-readout,
.planar-arm-projector .widget-html-content, .planar-arm-projector select,
.planar-arm-projector .jupyter-button, .planar-arm-projector .widget-checkbox label {
  font-size: 20px !important; line-height: 26px !important; }
.planar-arm-projector { --jp-widgets-slider-handle-size: 22px; }
.planar-arm-projector .widget-readout { min-width: 5em !important; }
.planar-arm-projector .jupyter-widgets.widget-inline-hbox { min-height: 32px; }
.planar-arm-projector .jupyter-button { height: 36px !important; }
.planar-arm-projector sub, .planar-arm-projector sup { font-size: max(18px, 0.8em); }
.planar-arm-projector .widget-checkbox, .planar-arm-projector .widget-checkbox label {
  height: auto !important; white-space: normal !important; }
.planar-arm-projector .widget-play ~ .widget-slider { width: auto !important; flex: 1 1 0; min-width: 0; }
.planar-arm-projector :focus-visible { outline: 3px solid #0072B2 !important; outline-offset: 1px; }
</style>"""


# ---- small builders -----------------------------------------------------------------
def fixed(v):
    """A table entry with exactly 3 decimals (no −0), so that a column's decimal points line up.

    Examples
    --------
    >>> fixed(-0.0001), fixed(90.2), fixed(-90.19912)
    ('0.000', '90.200', '−90.199')
    """
    return f"{round(float(v), 3) + 0.0:.3f}".replace("-", "−")


def number(v):
    """A matrix entry as the sheet writes it: at most 3 decimals (:func:`fixed` without its
    trailing zeros), no −0.

    Examples
    --------
    >>> number(-0.0001), number(2.5), number(-18)
    ('0', '2.5', '−18')
    """
    return fixed(v).rstrip("0").rstrip(".")


def matrix_html(M, title="", head=None, rows=None):
    """An HTML table for the matrix M in brackets under a title; optional column and row headings."""
    M = np.atleast_2d(M)
    pad = "padding:1px 7px;text-align:right"              # numbers and their headings: to the right
    grey = pad + ";font-weight:normal;color:#666"
    side = "<th></th>" if rows else ""

    def bracket(i, edge):
        """Row i's piece of a square bracket (not bars, which would read as a determinant)."""
        ticks = "border-top:2px solid #555;" * (i == 0) + "border-bottom:2px solid #555;" * (i == len(M) - 1)
        return f'<td style="width:4px;padding:0;border-{edge}:2px solid #555;{ticks}"></td>'

    out = ['<table style="display:inline-table;border-collapse:collapse;margin:4px 6px;'
           'vertical-align:middle">'
           f'<caption style="caption-side:top;white-space:nowrap">{title}</caption>']
    if head:     # (an empty heading above each bracket)
        out.append(f"<tr>{side}<th></th>" + "".join(f'<th style="{grey}">{h}</th>' for h in head)
                   + "<th></th></tr>")
    for i, row in enumerate(M):
        label = f'<th style="{grey}">{rows[i]}</th>' if rows else ""
        cells = "".join(f'<td style="{pad}">{number(v)}</td>' for v in row)
        out.append(f"<tr>{label}{bracket(i, 'left')}{cells}{bracket(i, 'right')}</tr>")
    return "".join(out) + "</table>"


def operator_html(symbol):
    return f'<span style="font-size:1.4em;vertical-align:middle;margin:0 2px">{symbol}</span>'


# ---- the parts ----------------------------------------------------------------------
class Controls:
    """A control panel's builder: sliders, dropdowns and headings in one style, kept by key.

    Attributes
    ----------
    style : plotting.Style
    sliders : dict of str to slider
        Every slider made, by its key.
    """

    def __init__(self, style):
        self.style, self.sliders = style, {}

    def look(self, width=None):
        """The keywords every control shares: its description's width and its own (a slider's)."""
        return dict(style={"description_width": "150px" if self.style is plotting.PROJECTOR else "80px"},
                    layout=widgets.Layout(width=width or self.style.widget_width))

    def slider(self, key, description, value, lo, hi, step, continuous, fmt=".1f", log=False):
        """A FloatSlider (or FloatLogSlider) on [lo, hi] under `key`; `value` must lie in it."""
        if not lo <= value <= hi:
            raise ValueError(f"{key} = {value:.15g} is outside the slider's range [{lo:g}, {hi:g}]")
        kw = dict(description=description, continuous_update=continuous, readout_format=fmt, **self.look())
        if log:
            s = widgets.FloatLogSlider(value=value, base=10, min=math.log10(lo), max=math.log10(hi),
                                       step=0.01, **kw)
        else:
            s = widgets.FloatSlider(value=value, min=lo, max=hi, step=step, **kw)
        self.sliders[key] = s
        return s

    def int_slider(self, key, description, value, lo, hi, continuous, width=None):
        """An IntSlider on [lo, hi] under `key`."""
        s = widgets.IntSlider(value=value, min=lo, max=hi, description=description,
                              continuous_update=continuous, **self.look(width))
        self.sliders[key] = s
        return s

    def alpha_slider(self, key, description, value, lo=1e-4, hi=2.0):
        """A step size on a log scale over [lo, hi], by default [1e-4, 2], read as the sheet writes it
        (0.01, 2: d3's ".3" is ".3g" without trailing zeros)."""
        return self.slider(key, description, positive(value, key), lo, hi, None, False, ".3", log=True)

    def dropdown(self, options, value, description):
        return widgets.Dropdown(options=options, value=value, description=description, **self.look())

    def method(self, method):
        """Newton or gradient descent (the value is a key of ik.METHOD_NAMES)."""
        return self.dropdown([(v, k) for k, v in ik.METHOD_NAMES.items()], method, "method")

    def checkbox(self, value, description):
        return widgets.Checkbox(value=bool(value), description=description, indent=False,
                                layout=self.look()["layout"])

    def joints(self, arm, q0_deg, continuous):
        """One slider per joint of `arm`, degrees for angles, at `q0_deg` (checked against the limits)."""
        q0_deg = as_vector(q0_deg, "q0_deg", arm.n)
        q = arm.check(arm.from_degrees(q0_deg), name="q0_deg")
        q = arm.clip(q)                                       # (check allows round-off past a limit)
        q[arm.revolute_mask] = wrap_angle(q[arm.revolute_mask])
        sliders = []
        for j, v in zip(arm.joints, arm.to_degrees(q)):
            if j.kind == "revolute":      # all the way round where the angle has no limits
                lo, hi = np.degrees(j.limits) if np.all(np.isfinite(j.limits)) else (-180, 180)
                sliders.append(self.slider(j.name, f"{j.label} (°)", float(v), lo, hi, 0.5, continuous))
            else:
                sliders.append(self.slider(j.name, j.label, float(v), *j.limits, 0.05, continuous, ".2f"))
        return sliders

    def q(self, arm):
        """q (radians) from the joint sliders of `arm`."""
        return arm.from_degrees([self.sliders[j.name].value for j in arm.joints])

    def heading(self, text):
        return widgets.HTML(f"<b style='font-size:{self.style.widget_font}'>{text}</b>")


#: A run of non-space characters that holds a digit: a number, with what sticks to it ("1e-06)"),
#: and the "name = " before it.
NUMBER = re.compile(r"(?:\S+ = |= )?\S*\d\S*")

#: A "-" that starts a number, shown as the minus sign (−) of the tables and the tick labels; not
#: the hyphen of a word, an exponent's ("1e-06") or a range's ("5-10").
NEGATIVE = re.compile(r"(?<![\w.)])-(?=\.?\d)")


def unbreakable_numbers(text):
    """`text` as HTML, each run of non-space characters holding a digit kept on one line, with
    the "name = " before it.

    A narrow page (a projector's) may otherwise wrap inside a number, as "1e-" / "06", or
    between "‖e‖" and "= 1.587".

    Examples
    --------
    >>> unbreakable_numbers("tol 1e-06 & more")
    'tol <span style="white-space:nowrap">1e-06</span> &amp; more'
    >>> unbreakable_numbers("‖e‖ = 0.5")
    '<span style="white-space:nowrap">‖e‖ = 0.5</span>'
    """
    return NUMBER.sub(lambda m: f'<span style="white-space:nowrap">{m[0]}</span>',
                      html.escape(text, quote=False))


class StatusLine(widgets.HTML):
    """One or more lines saying what happened, each coloured by its kind ("ok", "warn", "error", "info")."""

    def __init__(self, style):
        super().__init__()
        self.font = style.widget_font         # (an HTML widget's own `style` is its CSS)
        self.add_class("planar-arm-status")   # a screen reader reads it out (KEYS_JS)

    #: Each kind's colour and icon.
    KINDS = {"ok": ("#1e8449", "✓"), "warn": ("#b9770e", "⚠"), "error": ("#c0392b", "✗"),
             "info": ("#333", "")}

    def say(self, text, kind="info"):
        """Show `text`: a str, or a list of lines, each a str (of the kind `kind`) or a (str, kind) pair.

        Each line shows its kind's icon in its colour; no number breaks across lines.
        """
        lines = [text] if isinstance(text, str) else text
        lines = [(line, kind) if isinstance(line, str) else line for line in lines]
        self.value = (f'<div style="font-size:{self.font}">'
                      + "".join(self.line(t, k) for t, k in lines) + "</div>")

    def line(self, text, kind):
        """One line's HTML: `text` with the icon and the colour of `kind`, its negative numbers with a
        minus sign (−)."""
        color, icon = self.KINDS[choice(kind, "kind", list(self.KINDS))]
        return f'<div style="color:{color}">{icon} {unbreakable_numbers(NEGATIVE.sub("−", text))}</div>'


class FigureView:
    """A figure's place in a widget layout.

    Attributes
    ----------
    figure : Figure
    mode : {"ipympl", "image", "agg"}
        ``"ipympl"``: the figure's canvas is an ipympl widget, :meth:`refresh` asks it to
        redraw (the browser asks for the newest state when it can show it).
        ``"image"``: headless or inline; :meth:`refresh` draws on Agg and puts the PNG into
        an :class:`ipywidgets.Image` (never ``display`` into an Output, which leaks into the
        notebook's cell output). ``"agg"``: draws only (benchmarks set this).
    widget : ipywidgets.DOMWidget
        What to put into a layout.
    """

    def __init__(self, fig):
        self.figure, self.timers = fig, []
        self.inches, self.dpi = fig.get_size_inches(), fig.dpi  # as designed: resize starts from it
        if isinstance(fig.canvas, widgets.DOMWidget):
            self.mode, self.widget = "ipympl", fig.canvas
            fig.canvas.header_visible = fig.canvas.footer_visible = False
            fig.canvas.toolbar_position = "left"
            fig.canvas.resizable = False
        else:
            w, h = (fig.get_size_inches() * fig.dpi).round().astype(int)
            self.mode, self.widget = "image", widgets.Image(format="png", width=int(w), height=int(h))
        self.widget.layout.flex = "0 0 auto"

    def resize(self, width, height):
        """Show the same figure (same artists) at `width` × `height` CSS pixels.

        It is laid out again at its own resolution, so text keeps its size in pixels; where that
        does not fit, at 90, 80 or 70 % of it (text a little smaller); where none fits (never at
        less than half its first width in inches), its first layout is drawn with fewer pixels per
        inch instead (text and all shrink together). Under ipympl the corner handle stays off
        (this sizing owns the figure's size), and half a second later the page is told the size
        once more: it can handle ipympl's resize message before the new size arrives (and size the
        canvas to the old one); told again, it sizes the canvas and asks for a whole picture (not
        the difference from one it may have lost). No other thread draws the figure meanwhile
        (:class:`~planar_arm.plotting.theme.LockedFigure`).
        """
        width, height = positive(width, "width"), positive(height, "height")
        if not (1 <= round(width) <= screen.LARGEST[0] and 1 <= round(height) <= screen.LARGEST[1]):
            raise ValueError(f"width × height must be at most {screen.LARGEST[0]} × {screen.LARGEST[1]} "
                             f"pixels (screen.LARGEST), and at least 1 × 1, got {width:g} × {height:g}")
        fig, (w0, h0) = self.figure, self.inches
        with plotting.drawing_lock(fig):
            ratio = getattr(fig.canvas, "device_pixel_ratio", 1)  # ipympl on a HiDPI screen
            dpi = self.dpi * ratio
            # Whole pixels, and a millionth of one more: Agg truncates the size in pixels
            # (matplotlib < 3.9 with no tolerance), so 919.9999… would lose a column.
            width, height = round(width), round(height)

            def fits(scale):        # the same pixels at `scale` × the resolution: does the layout fit?
                # inches first, then dpi: every size the page is told on the way is the last one
                fig.set_size_inches((width * ratio + 1e-6) / (dpi * scale),
                                    (height * ratio + 1e-6) / (dpi * scale), forward=False)
                fig.set_dpi(dpi * scale)
                return plotting.relayout(fig)

            scales = [s for s in (1, 0.9, 0.8, 0.7) if width >= 0.5 * s * w0 * self.dpi]  # (below: no room)
            if not any(fits(scale) for scale in scales):
                fig.set_size_inches(w0, h0, forward=False)
                fig.set_dpi(dpi * width / (w0 * self.dpi))
                plotting.relayout(fig)
            if self.mode == "ipympl":   # as when the reader drags the corner: ipympl resizes it
                fig.canvas.handle_resize({"width": width, "height": height})
                fig.canvas.send_state("resizable")      # the page turns it on when it connects
                with contextlib.suppress(RuntimeError):  # no kernel's loop: no page to tell
                    retell = lambda: fig.canvas.manager.resize(*fig.bbox.size)  # noqa: E731
                    asyncio.get_running_loop().call_later(0.5, retell)
            else:
                self.widget.width, self.widget.height = str(int(width)), str(int(height))
                self.refresh()

    def refresh(self):
        """Redraw the figure where it is shown."""
        if self.mode == "ipympl":
            self.figure.canvas.draw_idle()
            self.settle()
        else:
            self.draw()

    def settle(self):
        """Ask for the picture once more when the events stop (ipympl only).

        The browser asks for a picture of the newest state, one at a time, and ignores a
        request that comes while a picture is on its way; without a last request the figure
        could stay a few frames behind the controls when they stop (say when Play ends).
        """
        with contextlib.suppress(RuntimeError):     # no kernel's loop: nothing to wait for
            loop = asyncio.get_running_loop()
            for timer in self.timers:
                timer.cancel()
            self.timers = [loop.call_later(delay, self.figure.canvas.draw_idle) for delay in (0.3, 1.0)]

    def draw(self):
        """Draw the figure now (and, in "image" mode, put it into the Image widget)."""
        self.figure.canvas.draw()
        if self.mode == "image":
            buf = io.BytesIO()
            imsave(buf, self.figure.canvas.buffer_rgba(), format="png", pil_kwargs={"compress_level": 1})
            self.widget.value = buf.getvalue()


class Explorer(widgets.VBox):
    """An explorer: its arm, its style, the control panel, the status line, the figure view.

    The explorer functions (:func:`fk_explorer`, …) make one, add the parts they need as
    attributes, connect the controls' events (:meth:`watch`) and lay it out with its figure
    (:meth:`assemble`).

    Attributes
    ----------
    arm : Arm
    style : plotting.Style
    projector : bool
    controls : Controls
    sliders : dict
        ``controls.sliders``.
    status : StatusLine
    figure : Figure
    view : FigureView
    runs : Runs or None
        For the explorers that solve IK: their runs, solved from the controls.
    results : list of IKResult or None
        The runs shown.
    player : Player or None
        Their player (its row goes under the figure in projector mode).
    """

    runs = results = player = figure = view = background = None
    busy = False                # True while :meth:`quiet` sets controls from code

    @property
    def result(self):
        """The first (or only) IK run shown, or None."""
        return self.results[0] if self.results else None

    def __init__(self, arm, projector):
        super().__init__()
        self.arm, self.style = as_arm(arm), plotting.style(projector)
        self.projector = self.style is plotting.PROJECTOR
        self.controls = Controls(self.style)
        self.sliders = self.controls.sliders
        self.status = StatusLine(self.style)
        self.add_class("planar-arm")

    def watch(self, controls, handler):
        """Call `handler()` (safely) when any of `controls` changes its value."""
        for c in controls:
            c.observe(lambda change: self.safely(handler), "value")

    @contextlib.contextmanager
    def quiet(self):
        """Set controls from code without their handlers running (:meth:`safely` skips them)."""
        self.busy = True
        try:
            yield
        finally:
            self.busy = False

    def safely(self, fn, *args):
        """Run an event handler; on any failure say why and keep the last drawing.

        The handler holds the figure's lock: ipympl may draw the figure from another thread
        (ipykernel's subshell), and a picture taken halfway through an update would mix two."""
        if self.busy:
            return
        try:
            with plotting.drawing_lock(self.figure):
                fn(*args)
        except Exception as err:  # the widget's edge: a message, never a traceback
            self.status.say(f"{err} — the drawing still shows the last valid state", "error")

    def cache(self, fig, static=()):
        """Lay `fig` out once and keep its unchanging parts as a raster (``self.background``)."""
        plotting.freeze_layout(fig)
        self.background = plotting.StaticBackground(fig, static)

    def assemble(self, fig, controls, below=(), static=(), beside=True):
        """Show `fig`: laid out once, its `static` parts cached, in a :class:`FigureView`, with the
        controls beside (or above) it, then the status line, the player's row (if any) and `below`.
        The figure keeps its size, or narrows where the window leaves it less room.

        In projector mode the layout fits one screen instead (:meth:`projector_layout`).
        """
        self.cache(fig, static)
        self.figure, self.view = fig, FigureView(fig)
        play = [] if self.player is None else [self.player.widget]
        if self.projector:
            self.children = self.projector_layout(controls, play, below)
        else:
            col = self.control_column(controls, beside)
            figure, fit = self.figure_column([self.view.widget], beside)
            top = [widgets.HBox([col, figure], layout=widgets.Layout(
                flex_flow="row wrap", align_items="flex-start"))] if beside else [col, figure]
            self.children = top + [self.status, *play, *below, *fit]
        self.children += (screen.page_script(KEYS_JS),)
        self.view.refresh()

    def control_column(self, controls, beside, fixed=False):
        """The controls in a column, as wide as a slider when `beside` the figure (exactly, if `fixed`)."""
        width = f"calc({self.style.widget_width} + 10px)" if beside else "0"
        return widgets.VBox(controls, layout=widgets.Layout(  # explicit width: Voilà can collapse it
            flex="0 0 auto", margin="0 10px 0 0", min_width=width, width=width if fixed else None))

    def figure_column(self, children, beside):
        """`children`, the figure first, in a column as wide as the controls leave when `beside` them,
        but not narrower than the narrowest figure (in less room the column goes under the controls);
        and the hidden widgets that make the figure follow its width (:func:`screen.fit_to_room`: in
        projector mode it fills the room, down to :data:`screen.SMALLEST` of its first width; on a
        laptop it only narrows, down to :data:`screen.SMALLEST_PLAIN`)."""
        smallest = screen.SMALLEST if self.projector else screen.SMALLEST_PLAIN
        narrowest = f"{smallest * self.figure.get_size_inches()[0] * self.figure.dpi:.0f}px"
        column = widgets.VBox(children, layout=widgets.Layout(
            flex="1 1 0" if beside else "0 0 auto", min_width=narrowest if beside else "0"))
        column.add_class("planar-arm-figure")
        return column, screen.fit_to_room(self.view, smallest, grow=self.projector)

    def projector_layout(self, controls, play, below):
        """The children of an explorer that fits one screen of a lecture hall.

        The figure's column holds the figure, the status line and `play` (the player's row in a
        list, empty without one); `below` (a table of iterates) goes under everything; the controls
        sit beside the column (it wraps below them in a window too narrow for its narrowest figure),
        or above it in rows when the figure is more than 2.5 times as wide as tall; and the figure
        takes the room the screen leaves
        (:func:`planar_arm.screen.fit_to_room`).
        """
        self.add_class("planar-arm-projector")
        w, h = self.figure.get_size_inches()
        beside = w < 2.5 * h
        column, fit = self.figure_column([self.view.widget, self.status, *play], beside)
        top = widgets.Box([self.control_column(controls, beside, fixed=beside), column],
                          layout=widgets.Layout(flex_flow="row wrap" if beside else "column",
                                                align_items="flex-start" if beside else "stretch"))
        return [widgets.HTML(PROJECTOR_CSS, layout=widgets.Layout(display="none")), top,
                *below, *fit]

    def _repr_mimebundle_(self, **kwargs):
        """Live, the widget; with PLANAR_ARM_STATIC=1 (the static course site) an explorer of IK
        runs shows its iterates as an animation that plays offline without a kernel
        (``to_jshtml``, at most 24 frames)."""
        if os.environ.get("PLANAR_ARM_STATIC") != "1" or self.results is None:
            return super()._repr_mimebundle_(**kwargs)
        anim = plotting.animation(self.results, self.arm, max_frames=24)
        # ≈ 75 kB a frame at 96 dpi: text a third larger than at 72 dpi, the page (≈ 1.9 MB
        # for the race) about as light as 30 frames at 72 dpi
        anim.ik_figure.figure.set_dpi(96)
        return {"text/html": anim.to_jshtml(default_mode="loop"),
                "text/plain": "; ".join(r.message for r in self.results)}


def run_table(results, k, font):
    """The run table's HTML: q_k and Δq_k (degrees) of every run in `results` at iteration k
    (each run clipped to its length), with K(q_k) and ‖e_k‖, at the font size `font`."""
    rows = [[j.label + (" (°)" if j.kind == "revolute" else "")] for j in results[0].arm.joints]
    head, foot = [], []
    for r in results:
        row = ik.history_rows(r, [min(k, r.nit)])[0]
        name = ik.METHOD_NAMES[r.method] if len(results) > 1 else ""
        head += [f"{name} q<sub>{row.k}</sub>", f"Δq<sub>{row.k}</sub>"]
        for cells, a, b in zip(rows, row.q, [None] * len(row.q) if row.dq is None else row.dq):
            cells += [fixed(a), "—" if b is None else fixed(b)]
        x = [number(v) for v in row.x[:2]] + ([f"{number(row.x[2])}°"] if r.pose else [])
        foot.append(f"{name} K(q<sub>{row.k}</sub>) = ({', '.join(x)})"
                    f", ‖e<sub>{row.k}</sub>‖ = {row.error:.3g}")
    cell = "padding:1px 9px;text-align:right"
    out = [f"<div style='font-size:{font}'><table style='border-collapse:collapse'><tr><th></th>"]
    out += [f"<th style='{cell}'>{h}</th>" for h in head] + ["</tr>"]
    for row in rows:
        out += ["<tr>", f"<th style='{cell}'>{row[0]}</th>"]
        out += [f"<td style='{cell}'>{v}</td>" for v in row[1:]] + ["</tr>"]
    rule = "q<sub>k+1</sub> = q<sub>k</sub> + α Δq<sub>k</sub>"
    out.append("</table>" + "<br>".join(foot) + f"<div style='color:#666'>{rule}</div></div>")
    return "".join(out)


class Player:
    """Play, jslinked to the iteration slider ``k``, and what happens on each new k.

    The browser's Play moves the slider at its interval; each new k calls `on_frame(k)`,
    which updates the artists in place (a millisecond or two) and asks for a redraw. The
    picture itself is drawn only when the browser asks for it, one at a time and of the
    newest state, so a frame the kernel cannot draw in time is dropped rather than queued;
    :meth:`FigureView.settle` makes the last value of the slider the last frame drawn.

    Attributes
    ----------
    play : Play
    slider : IntSlider
        ``controls.sliders["k"]``.
    widget : HBox
        Both, for a layout.
    """

    def __init__(self, controls, on_frame):
        self.play = widgets.Play(value=0, min=0, max=0, interval=60, description="play")
        self.slider = controls.int_slider("k", "iteration k", 0, 0, 0, True, "min(520px, 60vw)")
        widgets.jslink((self.play, "value"), (self.slider, "value"))
        self.widget = widgets.HBox([self.play, self.slider])
        self.slider.observe(lambda change: on_frame(change["new"]), "value")

    def set_range(self, n):
        """Iterations 0…n, shown at n; a run plays in about 6 s (50 to 250 ms a frame).

        No value reaches the page past a maximum: the jslink copies Play's new value into the
        slider as it arrives, and a slider still at its old maximum would clip it (and send the
        clipped k back, leaving a longer run shown at the old end). So for a longer run both
        maxima go first; for a shorter one both values (a smaller maximum would clip the old
        value on its way, and a run of 0 iterations was shown at k = 1). A run of 0 iterations has
        nothing to play, so Play and the slider are disabled (their maximum stays 1, where Play
        would take the error panel's cursor past the run's end)."""
        if n < self.slider.value:
            self.play.value = self.slider.value = n
        with self.play.hold_sync(), self.slider.hold_sync():
            self.play.max = self.slider.max = max(n, 1)   # a slider needs max > min; k stays 0 when n = 0
        self.play.value = self.slider.value = n
        self.play.disabled = self.slider.disabled = n == 0
        self.play.interval = int(np.clip(6000 / max(n, 1), 50, 250))


def checked_target(target, pose):
    """The explorer's target: (x, y), or (x, y, θ in degrees) with pose; default the sheet's."""
    t = as_finite(sheet.TARGET if target is None else target, "target")
    want = 3 if pose else 2
    if t.shape == (2,) and want == 3:
        t = np.append(t, 0.0)
    if t.shape != (want,):
        raise ValueError(f"target must be (x, y){', θ in degrees' if want == 3 else ''} with pose="
                         f"{pose}, shape ({want},), got {t.shape}")
    return t


class Runs:
    """The IK runs of an explorer: the controls they are solved from, solved, drawn, shown at k.

    Made for an explorer `w`, it adds to it the target t (``w.target_sliders``: x, y and,
    with `pose`, θ in degrees), the start q0 (``w.start_sliders``), the cap
    (``w.sliders["max_iter"]``), the run table (``w.table``, an HTML of :func:`run_table`) and
    the player (``w.player``, ``w.play``); a change of t, q0 or the cap re-solves
    (:meth:`solve`). :meth:`start` solves the first runs and draws them.

    Attributes
    ----------
    runs : callable
        ``runs()`` -> [(method, alpha, inverse), ...] from the current controls.
    report : callable
        ``report(results)`` -> the status line's lines, (text, kind) pairs (:func:`run_line`).
    drawing
        Anything with ``set_results(results)`` and ``show(k)`` (an IKFigure, a FamilyPlot).
    cached_runs : bool
        Whether the explorer's cached background holds what the runs draw (their paths), so
        that a new solve must redraw it.
    """

    def __init__(self, w, pose, target, q0_deg, max_iter):
        self.w, w.runs = w, self
        w.pose_target = bool(pose)
        c, r = w.controls, 1.1 * w.arm.reach
        t = checked_target(target, w.pose_target)
        if np.max(np.abs(t[:2])) > r:
            raise ValueError(f"target = ({t[0]:.15g}, {t[1]:.15g}) is outside the target sliders' range "
                             f"[{-r:g}, {r:g}] (1.1 × this arm's reach {w.arm.reach:g}): give one within it")
        w.target_sliders = [c.slider(key, key, value, -r, r, 0.1, False) for key, value in zip("xy", t)]
        if w.pose_target:
            w.target_sliders.append(c.slider("theta", "θ (°)", t[2], -180, 180, 1, False))
        w.start_sliders = c.joints(w.arm, q0_deg, continuous=False)
        max_iter = count(max_iter, "max_iter", 1, MAX_CAP)
        c.int_slider("max_iter", "cap", max_iter, 1, max(2000, max_iter), False)
        w.table = widgets.HTML()
        w.player = Player(c, lambda k: w.safely(self.show, k))
        w.play = w.player.play
        w.watch([*w.target_sliders, *w.start_sliders, w.sliders["max_iter"]], self.solve)

    def start(self, runs, report, drawing, cached_runs=False):
        """Solve the first runs (a ValueError if the arguments do not solve) and draw them.

        `drawing(results)` makes the drawing they are shown in; the rest as the attributes.
        """
        self.runs, self.report, self.cached_runs = runs, report, cached_runs
        try:
            results = self.compute()
        except Exception as err:
            raise ValueError(str(err)) from None
        self.drawing = drawing(results)
        self.draw(results)

    def compute(self):
        """Solve every run for the current controls (nothing drawn yet): t from the target
        sliders ((x, y), or (x, y, θ) with θ in radians), q0 from the start sliders, the cap."""
        w = self.w
        t = np.array([s.value for s in w.target_sliders])
        if w.pose_target:
            t[2] = np.radians(t[2])
        q0, cap = w.controls.q(w.arm), w.sliders["max_iter"].value
        return [ik.solve(w.arm, t, q0, m, a, max_iter=cap, inverse=None if inv == "auto" else inv)
                for m, a, inv in self.runs()]

    def draw(self, results):
        """Show `results`, at their last iterate."""
        w = self.w
        self.drawing.set_results(results)
        if self.cached_runs and w.background is not None:
            w.background.invalidate()
        w.results = results
        n = max(r.nit for r in results)
        with w.quiet():
            w.player.set_range(n)
        w.status.say(self.report(results))
        self.show(n)

    def solve(self):
        """Solve for the current controls and show the runs."""
        self.draw(self.compute())

    def show(self, k):
        self.drawing.show(k)
        self.w.table.value = run_table(self.w.results, k, self.w.style.widget_font)
        if self.w.view is not None:
            self.w.view.refresh()


def run_line(r, text):
    """A status line about the run `r`: (text, "ok") if it converged, else (text, "warn")."""
    return text, "ok" if r.success else "warn"


def messages(results):
    """The status lines of IK runs: each run's message (after its method's name if there are
    several; with λ for a damped run, which no control shows)."""
    named = len(results) > 1
    return [run_line(r, (f"{ik.METHOD_NAMES[r.method]}: " if named else "") + r.message
                     + ("" if r.damping is None else f" (damped least squares, λ = {r.damping:g})"))
            for r in results]


# ---- forward kinematics -------------------------------------------------------------
def arm_figure(w, title, frames=False):
    """The figure of the FK and Jacobian explorers: one axes with the arm at the joint sliders' q
    (``w.arm_artist``, its frames drawn if `frames`) over its workspace disc.

    Returns the figure, the axes and the disc (it never changes: for the cached background).
    """
    fig = plotting.new_figure((5.0, 5.0), w.projector)
    ax = fig.add_subplot()
    plotting.arm_axes(ax, w.arm, title, w.projector)
    disc = plotting.WorkspaceArtist(ax, w.arm, w.projector).disc
    w.arm_artist = plotting.ArmArtist(ax, w.arm, w.controls.q(w.arm), frames=frames, projector=w.projector)
    return fig, ax, disc


def fk_explorer(arm=sheet.ARM, q0_deg=sheet.Q0_DEG, frames=True, projector=None):
    """Forward kinematics, live: sliders α1, α2 (degrees) and l2 (within its limits [5, 10]).

    Shows the arm (with its frames F0…Fm), the end-effector pose (x_e, y_e, θ_e) and the
    factors :math:`R(\\alpha_1)\\,T(l_1)\\,R(\\alpha_2)\\,T(l_2)` with their product.

    Parameters
    ----------
    arm, q0_deg, projector
        As in the module's list.
    frames : bool
        Draw the frames at the start (a checkbox toggles them).

    Returns
    -------
    Explorer
        With ``sliders`` (``"a1"``, ``"a2"`` in degrees, ``"l2"``), ``show_frames`` (a
        Checkbox), ``arm_artist``, ``numbers``, ``matrices`` (HTML) and ``q``, the joint
        vector shown (radians).

    Examples
    --------
    >>> w = fk_explorer()
    >>> w.arm_artist.end_point.round(9) + 0.0
    array([ 0., 18.])
    """
    w = Explorer(arm, projector)
    sliders = w.controls.joints(arm, q0_deg, continuous=True)
    w.show_frames = w.controls.checkbox(frames, f"frames F0…F{len(arm.elements)}")
    w.numbers, w.matrices = widgets.HTML(), widgets.HTML()
    fig, _, disc = arm_figure(w, "forward kinematics K(q)", frames)
    w.watch([*sliders, w.show_frames], lambda: show_forward_kinematics(w))
    w.assemble(fig, [w.controls.heading("joints q"), *sliders, w.show_frames, w.numbers], [w.matrices],
               static=[disc])
    show_forward_kinematics(w)
    return w


def show_forward_kinematics(w):
    """The FK explorer at the sliders' q: the arm, the pose, the chain's matrices."""
    q = w.controls.q(w.arm)
    factors, F, (x, y, theta) = w.arm.elementary(q), w.arm.frames(q), w.arm.pose(q)
    names = w.arm.factor_labels(q, number)
    # all computed: now draw
    w.q = q
    w.arm_artist.update(q)
    if w.arm_artist.show_frames != w.show_frames.value:
        w.arm_artist.show_frames = w.show_frames.value
    f = w.style.widget_font
    w.numbers.value = (f"<div style='font-size:{f};line-height:1.6'>"
                       f"x<sub>e</sub> = {number(x)}<br>y<sub>e</sub> = {number(y)}<br>"
                       f"θ<sub>e</sub> = {number(np.degrees(wrap_angle(theta)))}°</div>")
    parts = [operator_html("·").join(matrix_html(A, n) for A, n in zip(factors, names)), operator_html("="),
             matrix_html(F[-1], "product"),      # the note beside it: as a caption it spread the columns
             '<span style="color:#666;vertical-align:middle">its last column: '
             "(x<sub>e</sub>, y<sub>e</sub>, 1)</span>"]
    w.matrices.value = f"<div style='font-size:{f}'>{''.join(parts)}</div>"
    w.status.say([])                             # nothing to say: an earlier error is out of date
    w.view.refresh()


# ---- the Jacobian -------------------------------------------------------------------
def jacobian_explorer(arm=sheet.ARM, q0_deg=sheet.Q0_DEG, pose=False, scale=0.5, projector=None):
    r"""The Jacobian, live: J(q) as a table, its columns as velocity arrows, the manipulability ellipse.

    The arrows are :math:`s\,J_{:,i}` for the angles (the end-effector's displacement for a
    turn of s rad) and the l2 column times half its travel (a unit vector: at s it would be
    too short to see; :class:`~planar_arm.plotting.VelocityArtist`); the ellipse is the image
    of :math:`\lVert\Delta q\rVert \le s`, with semi-axes :math:`s\,\sigma_1, s\,\sigma_2`.
    The status line warns when J is singular (rank-deficient: :math:`\sigma_{min}` is 0 to
    round-off, below :data:`planar_arm.pinv.RANK_TOL` :math:`\sigma_{max}` — the pose Jacobian
    of the sheet's arm at α2 = ±90°) or close to it (:math:`\sigma_{min} < 10^{-3}\sigma_{max}`,
    with the factor J⁻¹ would amplify errors by).

    Parameters
    ----------
    arm, q0_deg, projector
        As in the module's list.
    pose : bool
        Start with the pose Jacobian (3×3).
    scale : float
        s above.

    Returns
    -------
    Explorer
        With ``sliders``, ``pose`` (a Checkbox: the pose Jacobian, with the row ∂θ/∂q, for
        the numbers; the figure keeps the rows x, y and ``numbers`` says so), ``arm_artist``,
        ``velocity`` (plotting.VelocityArtist), ``matrix``, ``numbers`` (HTML), ``J`` and ``svd``
        (planar_arm.pinv.SVD).

    Examples
    --------
    >>> w = jacobian_explorer()
    >>> w.J.round(9) + 0.0
    array([[-18.,  -8.,   0.],
           [  0.,   0.,   1.]])
    """
    w = Explorer(arm, projector)
    sliders = w.controls.joints(arm, q0_deg, continuous=True)
    # a word joiner (U+2060) after the slash: the label never breaks inside ∂θ/∂q
    w.pose = w.controls.checkbox(pose, "pose (x, y, θ): J with the row ∂θ/\u2060∂q")
    w.matrix, w.numbers = widgets.HTML(), widgets.HTML()
    fig, ax, disc = arm_figure(w, "J's columns (scaled) and the ellipse")
    w.velocity = plotting.VelocityArtist(ax, arm, w.controls.q(arm), scale=scale, projector=projector)
    w.watch([*sliders, w.pose], lambda: show_jacobian(w))
    w.assemble(fig, [w.controls.heading("joints q"), *sliders, w.pose, w.numbers], [w.matrix],
               static=[disc, w.velocity.legend])
    show_jacobian(w)
    return w


def show_jacobian(w):
    """The Jacobian explorer at the sliders' q: arrows, ellipse, J, σ and the rank in the status."""
    q = w.controls.q(w.arm)
    J = w.arm.jacobian(q, pose=w.pose.value)
    s = pinv.svd(J)
    w.arm_artist.update(q)
    w.velocity.update(q)
    w.J, w.svd = J, s
    S, f = s.S, w.style.widget_font
    m, n = J.shape
    title = f"J(q), {m}×{n}: column i = ∂K/∂q<sub>i</sub> (per radian, per length unit)"
    head = [f"∂/∂{j.label}" for j in w.arm.joints]
    table = matrix_html(J, title, head, ["x", "y", "θ"][:m])
    w.matrix.value = f"<div style='font-size:{f}'>{table}</div>"
    singular = int(s.rank) < m            # σ_min below pinv.RANK_TOL · σ_max: 0 to round-off
    ratio, product = (0, 0) if singular else (f"{S[-1] / S[0]:.3g}", np.prod(S))
    # σ beyond the rank is 0; one below 0.01 gets 2 digits, as in the status line (not "0.002" or "0")
    sig = "<br>".join(f"σ<sub>{i + 1}</sub> = {number(v) if i >= s.rank or v >= 0.01 else f'{v:.2g}'}"
                      for i, v in enumerate(S))
    # on short lines, so that the control column keeps its width
    drawn = ("<br><span style='color:#666'>arrows and ellipse: rows x, y only<br>"
             f"(their σ = {', '.join(number(v) for v in w.velocity.svd.S)})</span>") if w.pose.value else ""
    w.numbers.value = (f"<div style='font-size:{f};line-height:1.6'>{sig}<br>"
                       f"σ<sub>{m}</sub>/σ<sub>1</sub> = {ratio}<br>"
                       f"w = ∏σ = {product:.3g}{drawn}</div>")
    u = f"({'x, y, θ' if m == 3 else 'x, y'}) = ({', '.join(number(v) for v in s.U[:, -1])})"
    u += ", θ in radians" if m == 3 else ""
    if singular:
        w.status.say(f"singular: σ{m} = 0 to round-off (rank {int(s.rank)} < {m}); the end-effector "
                     f"cannot move along {u}: J⁻¹ does not exist, and J⁺ cuts that direction", "warn")
    elif S[-1] < SINGULAR * S[0]:
        w.status.say(f"close to singular: σ{m} = {S[-1]:.2g} ≈ 0 (σ{m}/σ1 = {ratio}); "
                     f"the end-effector can hardly move along {u}, and J⁻¹ / J⁺ would amplify "
                     f"errors by {S[0] / S[-1]:.2g}", "warn")
    else:
        w.status.say(f"full rank {m}: the end-effector can move in every direction "
                     f"(σ{m}/σ1 = {ratio})", "ok")
    w.view.refresh()


# ---- inverse kinematics -------------------------------------------------------------
#: The IK explorers' step size per method, at the start and on a method change: the sheet's.
SHEET_ALPHA = {"newton": sheet.ALPHA_NEWTON, "gradient": sheet.ALPHA_GRADIENT}


def ik_explorer(method="newton", pose=False, arm=sheet.ARM, target=None, q0_deg=sheet.Q0_DEG,
                alpha=None, max_iter=500, inverse="auto", projector=None):
    r"""Numerical IK, live: Newton's :math:`\Delta q = J^+ e` or gradient descent's :math:`\Delta q = J^T e`.

    Controls: the target t, the start q0, the step size α (log slider; each method keeps its
    own: the sheet's, or the α it had when last chosen), the iteration cap, the method and
    Newton's inverse. Each change re-solves (:func:`planar_arm.ik.solve`). Play (or the
    iteration slider) walks through k = 0…n: the arm at :math:`q_k`, ghosts of the earlier
    iterates, the end-effector's path, the error curve, and :math:`q_k`, :math:`\Delta q_k` in
    degrees. The status line says how the run ended (``result.message``); a combination that
    cannot be solved (say ``inverse="inv"`` for the 2×3 position Jacobian) is reported there and
    the last good drawing stays.

    Parameters
    ----------
    method, pose, arm, target, q0_deg, alpha, max_iter, projector
        As in the module's list.
    inverse : {"auto", "right", "svd", "damped", "inv"}
        Newton's pseudo-inverse ("auto": J⁻¹ for a square J, else the right pseudo-inverse).

    Returns
    -------
    Explorer
        With ``sliders`` (``"x"``, ``"y"`` (and ``"theta"``, degrees) for t; ``"a1"``,
        ``"a2"``, ``"l2"`` for q0; ``"alpha"`` (log), ``"max_iter"``, ``"k"`` (the iteration
        shown)), ``method`` and ``inverse`` (Dropdowns), ``play`` (jslinked to
        ``sliders["k"]``; its max is the iteration count), ``result`` (the last successful
        solve), ``ik_figure`` (plotting.IKFigure) and its ``arm_artist``, ``iterates``,
        ``error_curve``, ``target_artist``; ``status`` and ``table``.

    Examples
    --------
    >>> w = ik_explorer("gradient")
    >>> w.result.nit, len(w.iterates.path.get_xdata())
    (42, 43)
    """
    choice(method, "method", ik.METHODS)
    choice(inverse, "inverse", [v for _, v in INVERSE_OPTIONS])
    w = Explorer(arm, projector)
    runs = Runs(w, pose, target, q0_deg, max_iter)
    controls = ik_controls(w, method, alpha, inverse)
    w.ik_figure = f = plotting.IKFigure(arm, ("",), projector=projector)
    w.arm_artist, w.iterates, w.target_artist = f.arm_artists[0], f.iterates[0], f.targets[0]
    w.error_curve = f.error_curve
    runs.start(lambda: [(w.method.value, w.sliders["alpha"].value, w.inverse.value)], messages,
               lambda results: f)
    w.assemble(f.figure, controls, [w.table], static=f.static)
    return w


def ik_controls(w, method, alpha, inverse):
    """The IK explorer's solver controls (method, J⁺ by, α), connected; the control column."""
    c = w.controls
    w.method, w.inverse = c.method(method), c.dropdown(INVERSE_OPTIONS, inverse, "J⁺ by")
    w.inverse.disabled = method != "newton"
    alpha_slider = c.alpha_slider("alpha", "step α", SHEET_ALPHA[method] if alpha is None else alpha)
    w.alphas = {**SHEET_ALPHA, method: alpha_slider.value}      # each method's own α, kept across switches
    w.method.observe(lambda change: w.safely(ik_method_changed, w, change["old"]), "value")
    w.watch([alpha_slider, w.inverse], w.runs.solve)
    return [c.heading("target t"), *w.target_sliders, c.heading("start q0"), *w.start_sliders,
            c.heading("solver"), w.method, w.inverse, alpha_slider, w.sliders["max_iter"]]


def ik_method_changed(w, old):
    """A new method: the `old` one keeps the current step size, the new one gets its own (the
    sheet's, or what it had when last chosen); J⁺ by … only for Newton; then solve."""
    w.alphas[old] = w.sliders["alpha"].value
    with w.quiet():
        w.sliders["alpha"].value = w.alphas[w.method.value]
        w.inverse.disabled = w.method.value != "newton"
    w.runs.solve()


def race_controls(w, pose, target, q0_deg, alpha_newton, alpha_gradient, max_iter):
    """The race's controls, connected: its :class:`Runs` (t, q0, the cap) and both step sizes; in a row."""
    Runs(w, pose, target, q0_deg, max_iter)
    c = w.controls
    alphas = [c.alpha_slider("alpha_newton", "α Newton", alpha_newton),
              c.alpha_slider("alpha_gradient", "α gradient", alpha_gradient)]
    w.watch(alphas, w.runs.solve)
    groups = [widgets.VBox([c.heading("target t"), *w.target_sliders]),
              widgets.VBox([c.heading("start q0"), *w.start_sliders]),
              widgets.VBox([c.heading("step sizes"), *alphas, w.sliders["max_iter"]])]
    return [widgets.HBox(groups, layout=widgets.Layout(flex_flow="row wrap"))]


def race_runs(w):
    """Newton's and gradient descent's runs from the same start, each at its step size."""
    return [("newton", w.sliders["alpha_newton"].value, "auto"),
            ("gradient", w.sliders["alpha_gradient"].value, "auto")]


def race(pose=False, arm=sheet.ARM, target=None, q0_deg=sheet.Q0_DEG, alpha_newton=sheet.ALPHA_NEWTON,
         alpha_gradient=sheet.ALPHA_GRADIENT, max_iter=500, projector=None):
    """Newton and gradient descent side by side on the same target and start, stepped by one Play.

    Each panel shows its run at :math:`\\min(k, n)`; the error curves share one log axis,
    so one sees which converges first and how (at the sheet's step sizes gradient descent
    needs 42 steps, Newton with α = 0.1 needs 153).

    Parameters
    ----------
    pose, arm, target, q0_deg, alpha_newton, alpha_gradient, max_iter, projector
        As in the module's list.

    Returns
    -------
    Explorer
        As for :func:`ik_explorer`, with ``sliders["alpha_newton"]`` and
        ``sliders["alpha_gradient"]``, ``results`` ([Newton's, gradient descent's]) and
        ``arm_artists`` (one plotting.ArmArtist per run).

    Examples
    --------
    >>> w = race()
    >>> [r.nit for r in w.results], w.play.max
    ([153, 42], 153)
    """
    w = Explorer(arm, projector)
    controls = race_controls(w, pose, target, q0_deg, alpha_newton, alpha_gradient, max_iter)
    w.ik_figure = f = plotting.IKFigure(arm, ("Newton", "gradient descent"), projector=projector,
                                        short_titles=w.style.compact)  # α is on the sliders above
    w.arm_artists = f.arm_artists
    w.runs.start(lambda: race_runs(w), messages, lambda results: f)
    w.assemble(f.figure, controls, [w.table], static=f.static, beside=False)
    return w


# ---- the convergence lab ------------------------------------------------------------
def family_report(results):
    """Each run's message and where it landed on the family; a warning if t is out of reach."""
    lines = []
    for r in results:
        text = f"{ik.METHOD_NAMES[r.method]}: {r.message}"
        if r.success:
            a1, a2, l2 = r.arm.to_degrees(r.q)
            b = int(convergence.branch_of(r.q, r.target))
            text += (f" — lands on the branch {convergence.BRANCHES[b]} at (α1, α2, l2) = "
                     f"({a1:.1f}°, {a2:.1f}°, {l2:.3f})")
        lines.append(run_line(r, text))
    t, l1 = results[0].target, results[0].arm.elements[1].length
    if not np.any(t):       # the base: K(q) = 0 takes l2 = l1 and α2 = ±180°, with any α1
        lines.append((f"no curve to draw: t = (0, 0), the base, is reached only with l2 = {l1:g} and the "
                      "elbow folded back (α2 = ±180°), at any α1: the whole family sits at that one l2",
                      "warn"))
    elif np.all(np.isnan(convergence.family_degrees(t).a2)):
        lines.append((f"no solution to draw: t = ({number(t[0])}, {number(t[1])}) is out of reach "
                      f"for every l2 in {L2_LIMITS_TEXT}", "warn"))
    return lines


def family_explorer(arm=sheet.ARM, target=sheet.TARGET, q0_deg=sheet.Q0_DEG, alpha_newton=sheet.ALPHA_NEWTON,
                    alpha_gradient=sheet.ALPHA_GRADIENT, projector=None, max_iter=500):
    r"""Where the iterates go: the solution family in joint space with both runs on top, live.

    For a position target the arm is redundant, so the solutions of K(q) = t form two
    curves in (α1, α2, l2), one per sign of α2 (the closed form,
    :func:`planar_arm.plotting.plot_family`): α2 against l2 and α1 against l2, in
    degrees. On top, Newton's and gradient descent's iterates from the same start; each
    lands on a different point of the family. Controls as for :func:`race`: the target,
    the start, the two step sizes and the cap (each change re-solves); Play or the
    iteration slider moves a marker along both paths. The status line gives each run's
    message and where it landed.

    Parameters
    ----------
    arm, target, q0_deg, alpha_newton, alpha_gradient, projector, max_iter
        As in the module's list; `arm` must be the sheet's (the family is its closed form,
        :func:`planar_arm.convergence.lab_arm`), `target` a position (x, y).

    Returns
    -------
    Explorer
        As for :func:`race`, with ``family_plot`` (plotting.FamilyPlot: ``branches``, the
        closed-form curves, ``paths``, ``starts``, ``ends``, ``markers`` at iterate k, ``label``)
        instead of an IKFigure.

    Examples
    --------
    >>> w = family_explorer(alpha_newton=1.0)
    >>> [round(float(r.q[2]), 3) for r in w.results]          # l2 where each landed
    [5.004, 7.244]
    """
    w = Explorer(convergence.lab_arm(arm), projector)
    controls = race_controls(w, False, target, q0_deg, alpha_newton, alpha_gradient, max_iter)
    fig = plotting.new_figure(plotting.LAB_SIZE, projector)

    def drawing(results):
        w.family_plot = plotting.plot_family(results[0].target, results, fig=fig, projector=projector)
        return w.family_plot

    w.runs.start(lambda: race_runs(w), family_report, drawing, cached_runs=True)
    # cached: all but the markers at k and the "k = …" label
    w.assemble(fig, controls, [w.table], static=w.family_plot.static, beside=False)
    return w


#: The basin explorer's step size per method, at the start and on a method change.
BASIN_ALPHA = {"newton": 1.0, "gradient": sheet.ALPHA_GRADIENT}


def basin_explorer(arm=sheet.ARM, target=sheet.TARGET, method="newton", alpha=None, by="branch",
                   l2=sheet.Q0_DEG[2], n=100, max_iter=100, projector=None):
    r"""Basins of attraction, live: which solution branch each start (α1, α2) reaches.

    An n × n grid of starts at a fixed l2 is solved in one batched call
    (:func:`planar_arm.convergence.basin_map`) on every change of the method, the step
    size α, the iteration cap or l2, and drawn into the same image
    (:meth:`~planar_arm.plotting.BasinPlot.update`). "colour by" switches between the branch
    reached, the iterations taken and the kind of failure. The status line gives the shares
    and the time. A start that runs out of iterations is slow or unstable: under a larger cap
    a slow one converges. Where most starts fail, each runs the whole cap.

    Parameters
    ----------
    arm, target, method, projector
        As in the module's list; `arm` the sheet's (see :func:`family_explorer`), `target` (x, y).
    alpha : float, optional
        Default 1 for Newton, 0.01 for gradient descent (also on a method change); :data:`ALPHA_RANGES`.
    by : {"branch", "nit", "failure"}
    l2 : float
        The starts' l2, within l2's limits; default q0's (the sheet's 8).
    n, max_iter : int
        Grid points per axis; the cap's start, at most :data:`MAX_CAP` (its slider spans 1…1000 or more).

    Returns
    -------
    Explorer
        With ``sliders`` (``"alpha"`` (log), ``"max_iter"``, ``"l2"``), ``method``, ``colour_by``
        (Dropdowns), ``map`` (convergence.BasinMap), ``seconds``, ``basin_plot`` (plotting.BasinPlot).

    Examples
    --------
    >>> w = basin_explorer(n=20)
    >>> w.map.label.shape, w.sliders["alpha"].value
    ((20, 20), 1.0)
    >>> w.method.value = "gradient"
    >>> w.map.method, w.map.alpha
    ('gradient', 0.01)
    """
    w = Explorer(convergence.lab_arm(arm), projector)
    controls = basin_controls(w, target, method, alpha, by, l2, n, max_iter)
    try:
        solve_basins(w)
    except ValueError as err:
        raise ValueError(str(err)) from None
    size = plotting.LAB_SIZE if w.style.compact else plotting.BASIN_SIZE  # compact: the room's shape
    fig = plotting.new_figure(size, projector)
    w.basin_plot = plotting.plot_basins(w.map, by, fig=fig, legend="all", projector=projector)
    w.assemble(fig, controls)
    return w


def basin_controls(w, target, method, alpha, by, l2, n, max_iter):
    """The basin explorer's arguments checked, its controls made and connected; the control column."""
    choice(method, "method", ik.METHODS)
    choice(by, "by", convergence.BASIN_VIEWS)
    w.target, w.n = convergence.as_position(target), count(n, "n", 2)
    max_iter = count(max_iter, "max_iter", 1, MAX_CAP)
    c = w.controls
    w.method = c.method(method)
    alpha_slider = c.alpha_slider("alpha", "step α", BASIN_ALPHA[method] if alpha is None else alpha,
                                  *ALPHA_RANGES[method])
    l2_slider = c.slider("l2", "start l2", scalar(l2, "l2"), *w.arm.joints[2].limits, 0.05, False,
                         ".2f")
    cap = c.int_slider("max_iter", "cap", max_iter, 1, max(1000, max_iter), False)
    w.colour_by = c.dropdown([("branch reached", "branch"), ("iterations", "nit"), ("failure", "failure")],
                             by, "colour by")
    w.alphas = {**BASIN_ALPHA, method: alpha_slider.value}      # each method's own α, kept across switches
    w.method.observe(lambda change: w.safely(basin_method_changed, w, change["old"]), "value")
    w.watch([alpha_slider, cap, l2_slider], lambda: update_basins(w))
    w.watch([w.colour_by], lambda: recolour_basins(w))
    return [c.heading("solver"), w.method, alpha_slider, cap, c.heading("starts (α1, α2) on a grid, at"),
            l2_slider, c.heading("view"), w.colour_by]


def percent(count, total):
    """count/total in percent with 3 significant digits, "> 99.9" rather than a rounded 100.

    Examples
    --------
    >>> percent(1, 10000), percent(5000, 10000), percent(9999, 10000), percent(7, 7)
    ('0.01', '50', '> 99.9', '100')
    """
    text = f"{100 * count / total:.3g}"
    return "> 99.9" if text == "100" and count < total else text


def solve_basins(w):
    """Solve the grid for the current controls; the status line gives the shares and the time."""
    start, cap = time.perf_counter(), w.sliders["max_iter"].value
    w.map = m = convergence.basin_map(w.arm, w.target, l2=w.sliders["l2"].value, n=w.n, method=w.method.value,
                                      alpha=w.sliders["alpha"].value, max_iter=cap)
    w.seconds = time.perf_counter() - start
    shares = ", ".join(f"{percent(c, m.label.size)}% {name}" for name, c in m.counts.items())
    converged = float(np.mean(m.result.success))      # the starts labelled with a branch
    took = f"{w.seconds:.2f}\u00a0s"                  # a no-break space: the time keeps its unit
    text = [f"{ik.METHOD_NAMES[m.method]}, α = {m.alpha:.3g}, start l2 = {m.l2:.2f}: {w.n} × {w.n} "
            f"starts solved at once in {took} (cap {ik.iterations_text(cap)})", shares]
    if m.fraction("iteration cap") > 0.5:
        larger = (", or a larger cap: a slow run converges under it, an unstable one does not"
                  if cap < w.sliders["max_iter"].max else " (the cap is at its largest)")
        text.append(f"most starts ran the whole cap of {ik.iterations_text(cap)} without converging — that "
                    f"is what the time is spent on; try another α{larger}")
    elif converged < 0.5:
        text.append("no start converges" if converged == 0 else "most starts do not converge")
    w.status.say(text, "warn" if converged < 0.5 else "ok")


def update_basins(w):
    """Solve the grid for the current controls and show it in the same images."""
    solve_basins(w)
    w.basin_plot.update(w.map)
    w.view.refresh()


def basin_method_changed(w, old):
    """A new method: the `old` one keeps the current step size, the new one gets its own (its
    default, or what it had when last chosen) and the slider's range for it; then solve."""
    w.alphas[old] = w.sliders["alpha"].value
    s, (lo, hi) = w.sliders["alpha"], ALPHA_RANGES[w.method.value]
    with w.quiet():             # widen first, so that min <= max holds at every step
        s.min, s.max = min(s.min, math.log10(lo)), max(s.max, math.log10(hi))
        s.value = w.alphas[w.method.value]
        s.min, s.max = math.log10(lo), math.log10(hi)
    update_basins(w)


def recolour_basins(w):
    """Another colouring has its own colour scale, legend (and colour bar): redraw the same figure."""
    w.basin_plot = plotting.plot_basins(w.map, w.colour_by.value, fig=w.figure, legend="all",
                                        projector=w.projector)
    w.cache(w.figure)
    w.view.refresh()
