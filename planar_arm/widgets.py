r"""Interactive explorers for the sheet, each one call in a notebook.

==========================  ==============================================================
:func:`fk_explorer`         sliders α1, α2, l2; the arm, (x_e, y_e, θ_e), R(α1)·T(l1)·R(α2)·T(l2)
:func:`jacobian_explorer`   the same sliders; J(q), its columns as arrows, the ellipse, σ1, σ2
:func:`ik_explorer`         Newton or gradient descent from q0 to t, animated k = 0…n
:func:`race`                Newton and gradient descent side by side, one Play control
:func:`family_explorer`     the race in joint space: both runs on the solution family
:func:`basin_explorer`      basins of attraction of a grid of starts; method, α, l2, colouring
==========================  ==============================================================

Each returns a :class:`ipywidgets.VBox` whose controls and drawings are attributes
(``w.sliders["a1"]``, ``w.status``, ``w.play``, ``w.result``, ``w.arm_artist``), so
tests and notebooks can set ``.value`` and read what is drawn. Angles are degrees on
every slider and table, radians inside.

Figures persist: an event updates the artists of :mod:`planar_arm.plotting` in place
and asks for one redraw. Under ``%matplotlib widget`` the figure is an ipympl canvas
(zoom and pan included); otherwise a still image refreshed from the kernel. Sliders that
re-solve use ``continuous_update=False``; the joint and iteration sliders follow the
mouse. Nothing raises into the notebook: a failed event says why in the status line
and keeps the last good drawing.

Examples
--------
>>> w = ik_explorer()
>>> w.result.status, w.result.nit, w.play.max
('converged', 153, 153)
>>> w.sliders["x"].value = 21.0
>>> w.result.status
'out_of_reach'
"""

import contextlib
import html
import io
import math
import os
import time

import ipywidgets as widgets
import numpy as np

from . import convergence, ik, pinv, plotting, sheet
from ._validate import as_finite, choice, count, positive
from .arm import PS05_ARM, Arm
from .transforms import wrap_angle

__all__ = ["fk_explorer", "jacobian_explorer", "ik_explorer", "race", "family_explorer", "basin_explorer",
           "FigureView", "FKExplorer", "JacobianExplorer", "IKExplorer", "Race", "FamilyExplorer",
           "BasinExplorer"]

INVERSE_OPTIONS = [("auto", "auto"), ("right  Jᵀ(JJᵀ)⁻¹", "right"), ("SVD  VW⁺Uᵀ", "svd"),
                   ("damped  Jᵀ(JJᵀ+λ²I)⁻¹", "damped"), ("inverse  J⁻¹", "inv")]
#: J counts as close to singular when σ_min < SINGULAR · σ_max.
SINGULAR = 1e-3

_PROJECTOR_CSS = """<style>
.planar-arm-projector .widget-label, .planar-arm-projector .widget-readout,
.planar-arm-projector .widget-html-content, .planar-arm-projector select,
.planar-arm-projector .jupyter-button, .planar-arm-projector .widget-checkbox label {
  font-size: 22px !important; line-height: 30px !important; }
.planar-arm-projector .widget-slider .noUi-handle { width: 22px !important; height: 22px !important;
  top: -8px !important; }
.planar-arm-projector .jupyter-widgets.widget-inline-hbox { min-height: 38px; }
.planar-arm-projector .jupyter-button { height: 40px !important; }
</style>"""


class FigureView:
    """A figure's place in a widget layout.

    Attributes
    ----------
    figure : Figure
    mode : {"ipympl", "image", "agg"}
        ``"ipympl"``: the figure's canvas is an ipympl widget, :meth:`refresh` asks it to
        redraw. ``"image"``: headless or inline; :meth:`refresh` draws on Agg and puts the
        PNG into an :class:`ipywidgets.Image` (never ``display`` into an Output, which leaks
        into the notebook's cell output). ``"agg"``: draws only (benchmarks set this).
    widget : ipywidgets.DOMWidget
        What to put into a layout.
    """

    def __init__(self, fig):
        self.figure = fig
        if isinstance(fig.canvas, widgets.DOMWidget):
            self.mode, self.widget = "ipympl", fig.canvas
            fig.canvas.header_visible = fig.canvas.footer_visible = False
            fig.canvas.toolbar_position = "left"
            fig.canvas.resizable = False
        else:
            w, h = (fig.get_size_inches() * fig.dpi).round().astype(int)
            self.mode, self.widget = "image", widgets.Image(format="png", width=int(w), height=int(h))
        self.widget.layout.flex = "0 0 auto"

    def refresh(self):
        """Redraw the figure where it is shown."""
        if self.mode == "ipympl":
            self.figure.canvas.draw_idle()
            return
        self.figure.canvas.draw()
        if self.mode == "image":
            from PIL import Image
            canvas = self.figure.canvas
            w, h = canvas.get_width_height(physical=True)
            buf = io.BytesIO()
            Image.frombuffer("RGBA", (w, h), canvas.buffer_rgba(), "raw", "RGBA", 0, 1).save(
                buf, format="png", compress_level=1)
            self.widget.value = buf.getvalue()


# ---- small builders -----------------------------------------------------------------
def _number(v):
    """A matrix entry as the sheet writes it: at most 3 decimals, no −0."""
    text = f"{round(float(v), 3) + 0.0:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text.replace("-", "−")


def _matrix(M, title="", head=None, rows=None):
    """An HTML table for the matrix M in brackets under a title; optional column and row headings."""
    M = np.atleast_2d(M)
    pad, grey = "padding:1px 7px;text-align:right", "padding:1px 7px;font-weight:normal;color:#666"
    side = "<th></th>" if rows else ""

    def td(j, v):
        edge = ("border-left:2px solid #555;" * (j == 0)
                + "border-right:2px solid #555;" * (j == M.shape[1] - 1))
        return f'<td style="{pad};{edge}">{_number(v)}</td>'

    out = ['<table style="display:inline-table;border-collapse:collapse;margin:4px 6px;'
           'vertical-align:middle">'
           f'<caption style="caption-side:top;white-space:nowrap">{title}</caption>']
    if head:
        out.append(f"<tr>{side}" + "".join(f'<th style="{grey}">{h}</th>' for h in head) + "</tr>")
    for i, row in enumerate(M):
        label = f'<th style="{grey}">{rows[i]}</th>' if rows else ""
        out.append(f"<tr>{label}" + "".join(td(j, v) for j, v in enumerate(row)) + "</tr>")
    return "".join(out) + "</table>"


def _op(symbol):
    return f'<span style="font-size:1.4em;vertical-align:middle;margin:0 2px">{symbol}</span>'


class _Explorer(widgets.VBox):
    """What every explorer shares: the arm, the style, sliders, the status line, the figure view."""

    def __init__(self, arm, projector):
        super().__init__()
        if not isinstance(arm, Arm):
            raise ValueError(f"arm must be a planar_arm.Arm, got {arm!r}")
        self.arm, self.style = arm, plotting.style(projector)
        self.projector = self.style is plotting.PROJECTOR
        self.sliders = {}
        self.status = widgets.HTML()
        self._busy = False
        self.add_class("planar-arm")

    # controls
    def _layout(self, width=None):
        return widgets.Layout(width=width or self.style.widget_width)

    def _desc(self):
        return {"description_width": "150px" if self.projector else "80px"}

    def _slider(self, key, description, value, lo, hi, step, continuous, fmt=".1f", log=False):
        if not lo <= value <= hi:
            raise ValueError(f"{key} = {value:g} is outside the slider's range [{lo:g}, {hi:g}]")
        kw = dict(description=description, continuous_update=continuous, readout_format=fmt,
                  style=self._desc(), layout=self._layout())
        if log:
            s = widgets.FloatLogSlider(value=value, base=10, min=math.log10(lo), max=math.log10(hi),
                                       step=0.01, **kw)
        else:
            s = widgets.FloatSlider(value=value, min=lo, max=hi, step=step, **kw)
        self.sliders[key] = s
        return s

    def _method_dropdown(self, method):
        """Newton or gradient descent (the value is a key of ik.METHOD_NAMES)."""
        return widgets.Dropdown(options=[(v, k) for k, v in ik.METHOD_NAMES.items()], value=method,
                                description="method", style=self._desc(), layout=self._layout())

    def _joint_sliders(self, q_deg, continuous, what="q0_deg"):
        """One slider per joint, in degrees for angles; `q_deg` is validated against the limits."""
        try:
            q = self.arm.check(self.arm.from_degrees(as_finite(q_deg, what)))
        except ValueError as err:
            raise ValueError(f"{what}: {err}") from None
        q[self.arm.revolute_mask] = wrap_angle(q[self.arm.revolute_mask])
        out = []
        for j, v in zip(self.arm.joints, self.arm.to_degrees(q)):
            lo, hi = j.limits
            if j.kind == "revolute":
                finite = np.isfinite(lo) and np.isfinite(hi)
                lo, hi = (np.degrees(lo), np.degrees(hi)) if finite else (-180, 180)
                out.append(self._slider(j.name, f"{j.label} (°)", float(v), lo, hi, 0.5, continuous))
            else:
                out.append(self._slider(j.name, j.label, float(v), lo, hi, 0.05, continuous, ".2f"))
        return out

    def _joints(self):
        """q (radians) from the joint sliders."""
        return self.arm.from_degrees([self.sliders[j.name].value for j in self.arm.joints])

    def _heading(self, text):
        return widgets.HTML(f"<b style='font-size:{self.style.widget_font}'>{text}</b>")

    # events
    def _watch(self, controls, handler):
        for c in controls:
            c.observe(lambda change: self._safely(handler), "value")

    @contextlib.contextmanager
    def _quiet(self):
        """Set controls from code without their handlers running (:meth:`_safely` skips them)."""
        self._busy = True
        try:
            yield
        finally:
            self._busy = False

    def _safely(self, fn, *args):
        """Run an event handler; on any failure say why and keep the last drawing."""
        if self._busy:
            return False
        try:
            fn(*args)
            return True
        except Exception as err:  # the widget's edge: a message, never a traceback
            self._say(f"{err} — the drawing still shows the last valid state", "error")
            return False

    def _say(self, text, kind="info"):
        color = {"ok": "#1e8449", "warn": "#b9770e", "error": "#c0392b", "info": "#333"}[kind]
        icon = {"ok": "✓", "warn": "⚠", "error": "✗", "info": ""}[kind]
        lines = text if isinstance(text, (list, tuple)) else [text]
        self.status.value = (f'<div style="font-size:{self.style.widget_font};color:{color}">'
                             + "<br>".join(f"{icon} {html.escape(t)}" for t in lines) + "</div>")

    # assembly
    def _assemble(self, controls, view, below=(), beside=True):
        """Controls beside (or above) the figure, then the status line and `below`."""
        col = widgets.VBox(controls, layout=widgets.Layout(  # explicit width: Voilà can collapse it
            flex="0 0 auto", margin="0 10px 0 0",
            min_width=f"calc({self.style.widget_width} + 10px)" if beside else "0"))
        top = [widgets.HBox([col, view.widget], layout=widgets.Layout(
            flex_flow="row wrap", align_items="flex-start"))] if beside else [col, view.widget]
        css = []
        if self.projector:
            self.add_class("planar-arm-projector")
            css = [widgets.HTML(_PROJECTOR_CSS)]
        self.children = css + top + [self.status, *below]

    def _finish_figure(self, fig, static=()):
        plotting.finish(fig, static)
        self.figure = fig
        self.view = FigureView(fig)


# ---- forward kinematics -------------------------------------------------------------
class FKExplorer(_Explorer):
    """The sliders α1, α2, l2 → the arm, (x_e, y_e, θ_e) and the chain's matrices, live.

    See :func:`fk_explorer`.

    Attributes
    ----------
    sliders : dict of str to FloatSlider
        ``"a1"``, ``"a2"`` (degrees), ``"l2"``.
    show_frames : Checkbox
    arm_artist : plotting.ArmArtist
    numbers, matrices, status : HTML
    figure : Figure
    view : FigureView
    q : ndarray, shape (n,)
        The joint vector shown (radians).
    """

    def __init__(self, arm=PS05_ARM, q0_deg=sheet.Q0_DEG, frames=True, projector=None):
        super().__init__(arm, projector)
        sliders = self._joint_sliders(q0_deg, continuous=True)
        self.show_frames = widgets.Checkbox(value=bool(frames), description="frames F0…Fm",
                                            indent=False, layout=self._layout())
        self.numbers, self.matrices = widgets.HTML(), widgets.HTML()
        fig = plotting.new_figure((5.0, 5.0), projector)
        ax = fig.add_subplot()
        plotting.arm_axes(ax, arm, "forward kinematics K(q)", projector)
        disc = plotting.WorkspaceArtist(ax, arm, projector).disc
        self.arm_artist = plotting.ArmArtist(ax, arm, self._joints(), frames=frames, projector=projector)
        self._finish_figure(fig, [disc])
        self._watch(sliders, self._update)
        self._watch([self.show_frames], self._update)
        self._assemble([self._heading("joints q"), *sliders, self.show_frames, self.numbers], self.view,
                       [self.matrices])
        self._update()

    def _update(self):
        q = self._joints()
        factors, F, (x, y, theta) = self.arm.elementary(q), self.arm.frames(q), self.arm.pose(q)
        names = self.arm.factor_labels(q, _number)
        # all computed: now draw
        self.q = q
        self.arm_artist.update(q)
        if self.arm_artist.show_frames != self.show_frames.value:
            self.arm_artist.show_frames = self.show_frames.value
        f = self.style.widget_font
        self.numbers.value = (f"<div style='font-size:{f};line-height:1.6'>"
                              f"x<sub>e</sub> = {_number(x)}<br>y<sub>e</sub> = {_number(y)}<br>"
                              f"θ<sub>e</sub> = {_number(np.degrees(wrap_angle(theta)))}°</div>")
        parts = [_op("·").join(_matrix(A, n) for A, n in zip(factors, names)), _op("="),
                 _matrix(F[-1], "product: (x<sub>e</sub>, y<sub>e</sub>, 1) is its last column")]
        self.matrices.value = f"<div style='font-size:{f}'>{''.join(parts)}</div>"
        self.view.refresh()


def fk_explorer(arm=PS05_ARM, q0_deg=sheet.Q0_DEG, frames=True, projector=None):
    """Forward kinematics, live: sliders α1, α2 (degrees) and l2 (within its limits [5, 10]).

    Shows the arm (with its frames F0…Fm), the end-effector pose (x_e, y_e, θ_e) and the
    factors :math:`R(\\alpha_1)\\,T(l_1)\\,R(\\alpha_2)\\,T(l_2)` with their product.

    Parameters
    ----------
    arm : Arm
    q0_deg : sequence of float, shape (n,)
        The sliders' start, angles in degrees; default the sheet's (90°, 0°, 8).
    frames : bool
        Draw the frames at the start (a checkbox toggles them).
    projector : bool, optional
        Projector mode; default :func:`planar_arm.plotting.set_projector`'s setting.

    Returns
    -------
    FKExplorer
        An :class:`ipywidgets.VBox`.

    Examples
    --------
    >>> w = fk_explorer()
    >>> w.arm_artist.end_point.round(9) + 0.0
    array([ 0., 18.])
    """
    return FKExplorer(arm, q0_deg, frames, projector)


# ---- the Jacobian -------------------------------------------------------------------
class JacobianExplorer(_Explorer):
    r"""The sliders α1, α2, l2 → J(q), its columns as arrows, the ellipse, σ1, σ2 and a singularity warning.

    See :func:`jacobian_explorer`.

    Attributes
    ----------
    sliders : dict of str to FloatSlider
    pose : Checkbox
        Use the pose Jacobian (3×n, with the row ∂θ/∂q) for the numbers.
    arm_artist : plotting.ArmArtist
    velocity : plotting.VelocityArtist
    matrix, numbers, status : HTML
    J : ndarray, shape (2, n) or (3, n)
    svd : planar_arm.pinv.SVD
    """

    def __init__(self, arm=PS05_ARM, q0_deg=sheet.Q0_DEG, pose=False, scale=0.5, projector=None):
        super().__init__(arm, projector)
        sliders = self._joint_sliders(q0_deg, continuous=True)
        self.pose = widgets.Checkbox(value=bool(pose), indent=False, layout=self._layout(),
                                     description="pose (x, y, θ): J with the row ∂θ/∂q")
        self.matrix, self.numbers = widgets.HTML(), widgets.HTML()
        fig = plotting.new_figure((5.0, 5.0), projector)
        ax = fig.add_subplot()
        plotting.arm_axes(ax, arm, f"J's columns (× {scale:g}) and the ellipse", projector)
        disc = plotting.WorkspaceArtist(ax, arm, projector).disc
        q = self._joints()
        self.arm_artist = plotting.ArmArtist(ax, arm, q, projector=projector)
        self.velocity = plotting.VelocityArtist(ax, arm, q, scale=scale, projector=projector)
        self._finish_figure(fig, [disc, self.velocity.legend])
        self._watch([*sliders, self.pose], self._update)
        self._assemble([self._heading("joints q"), *sliders, self.pose, self.numbers], self.view,
                       [self.matrix])
        self._update()

    def _update(self):
        q = self._joints()
        J = self.arm.jacobian(q, pose=self.pose.value)
        s = pinv.svd(J)
        self.arm_artist.update(q)
        self.velocity.update(q)
        self.J, self.svd = J, s
        S, f = s.S, self.style.widget_font
        title = (f"J(q), {J.shape[0]}×{J.shape[1]}: column i = ∂K/∂q<sub>i</sub> "
                 "(per radian, per length unit)")
        head = [f"∂/∂{j.label}" for j in self.arm.joints]
        self.matrix.value = f"<div style='font-size:{f}'>{_matrix(J, title, head, ['x', 'y', 'θ'][:len(J)])}</div>"
        sig = "<br>".join(f"σ<sub>{i + 1}</sub> = {_number(v)}" for i, v in enumerate(S))
        self.numbers.value = (f"<div style='font-size:{f};line-height:1.6'>{sig}<br>"
                              f"σ<sub>min</sub>/σ<sub>max</sub> = {S[-1] / S[0]:.3g}<br>"
                              f"w = ∏σ = {np.prod(S):.3g}</div>")
        m = J.shape[0]
        if int(s.rank) < m or S[-1] < SINGULAR * S[0]:
            u = ", ".join(_number(v) for v in s.U[:, -1])
            self._say(f"close to singular: σ{m} = {S[-1]:.2g} ≈ 0 (σ{m}/σ1 = {S[-1] / S[0]:.1g}); "
                      f"the end-effector can hardly move along ({u}), and J⁻¹ / J⁺ would amplify "
                      f"errors by {S[0] / max(S[-1], 1e-300):.2g}", "warn")
        else:
            self._say(f"full rank {m}: the end-effector can move in every direction "
                      f"(σ{m}/σ1 = {S[-1] / S[0]:.2g})", "ok")
        self.view.refresh()


def jacobian_explorer(arm=PS05_ARM, q0_deg=sheet.Q0_DEG, pose=False, scale=0.5, projector=None):
    r"""The Jacobian, live: J(q) as a table, its columns as velocity arrows, the manipulability ellipse.

    The arrows are :math:`s\,J_{:,i}` (the end-effector's displacement for a change s of
    joint i) and the ellipse the image of :math:`\lVert\Delta q\rVert \le s`, with
    semi-axes :math:`s\,\sigma_1, s\,\sigma_2`. The status line warns when J is close to
    singular (:math:`\sigma_{min} < 10^{-3}\sigma_{max}`) — for the pose Jacobian of the
    sheet's arm at α2 = ±90°.

    Parameters
    ----------
    arm : Arm
    q0_deg : sequence of float
        The sliders' start (degrees for angles).
    pose : bool
        Start with the pose Jacobian (3×3).
    scale : float
        s above.
    projector : bool, optional

    Returns
    -------
    JacobianExplorer

    Examples
    --------
    >>> w = jacobian_explorer()
    >>> w.J.round(9) + 0.0
    array([[-18.,  -8.,   0.],
           [  0.,   0.,   1.]])
    """
    return JacobianExplorer(arm, q0_deg, pose, scale, projector)


# ---- inverse kinematics -------------------------------------------------------------
class _IKBase(_Explorer):
    """Target, start, cap, Play and the iteration slider; subclasses say which runs to solve."""

    _titles = ("",)

    def __init__(self, arm, pose, target, q0_deg, max_iter, projector):
        super().__init__(arm, projector)
        self.pose_target = bool(pose)
        t = self._check_target(target)
        r = 1.1 * arm.reach
        self._target_sliders = [self._slider("x", "x", t[0], -r, r, 0.1, False),
                                self._slider("y", "y", t[1], -r, r, 0.1, False)]
        if self.pose_target:
            self._target_sliders.append(self._slider("theta", "θ (°)", t[2], -180, 180, 1, False))
        self._start_sliders = self._joint_sliders(q0_deg, continuous=False)
        max_iter = count(max_iter, "max_iter", 1)
        if max_iter > 5000:
            raise ValueError(f"max_iter must be at most 5000, got {max_iter}")
        self.sliders["max_iter"] = widgets.IntSlider(
            value=max_iter, min=1, max=max(2000, max_iter), description="cap", continuous_update=False,
            style=self._desc(), layout=self._layout())
        self.play = widgets.Play(value=0, min=0, max=0, interval=60, description="play")
        self.sliders["k"] = widgets.IntSlider(value=0, min=0, max=0, description="iteration k",
                                              continuous_update=True, style=self._desc(),
                                              layout=self._layout("min(520px, 60vw)"))
        widgets.jslink((self.play, "value"), (self.sliders["k"], "value"))
        self.table = widgets.HTML()
        self._make_drawing(projector)
        self.results = [None] * len(self._titles)
        self.view = None
        self.sliders["k"].observe(lambda change: self._safely(self._show, change["new"]), "value")

    def _start(self, controls, below, beside=True):
        """Solve once (raising if the arguments do not solve), lay the figure out, show it."""
        try:
            self.solve()
        except Exception as err:
            raise ValueError(str(err)) from None
        self._finish_figure(*self._figure_and_static())
        self._assemble(controls, self.view, below, beside)
        self.view.refresh()

    def _check_target(self, target):
        if target is None:
            target = tuple(sheet.TARGET) + ((0.0,) if self.pose_target else ())
        t = as_finite(target, "target")
        want = 3 if self.pose_target else 2
        if t.shape == (2,) and want == 3:
            t = np.append(t, 0.0)
        if t.shape != (want,):
            raise ValueError(f"target must be (x, y){', θ in degrees' if want == 3 else ''} with pose="
                             f"{self.pose_target}, shape ({want},), got {t.shape}")
        return t

    @property
    def target(self):
        """t from the sliders: (x, y), or (x, y, θ) with θ in radians."""
        t = [s.value for s in self._target_sliders]
        if self.pose_target:
            t[2] = np.radians(t[2])
        return np.array(t)

    @property
    def q0(self):
        """The start q0 from the sliders (radians)."""
        return self._joints()

    def _runs(self):
        """(method, alpha, inverse) per run."""
        raise NotImplementedError

    def _repr_mimebundle_(self, **kwargs):
        """Live, the widget; with PLANAR_ARM_STATIC=1 (the static course site), the iterates as an
        animation that plays offline without a kernel (``to_jshtml``, at most 30 frames)."""
        if os.environ.get("PLANAR_ARM_STATIC") != "1":
            return super()._repr_mimebundle_(**kwargs)
        anim = plotting.animation(self.results, self.arm, max_frames=30)
        anim.ik_figure.figure.set_dpi(72)          # ≈ 60 kB a frame: a page stays light
        return {"text/html": anim.to_jshtml(default_mode="loop"),
                "text/plain": "; ".join(r.message for r in self.results)}

    def solve(self):
        """Solve every run for the current controls and show the last iterate."""
        t, q0, cap = self.target, self.q0, self.sliders["max_iter"].value
        results = [ik.solve(self.arm, t, q0, m, a, max_iter=cap, inverse=None if inv == "auto" else inv)
                   for m, a, inv in self._runs()]
        # everything computed: now draw
        self._draw_runs(results)
        self.results = results
        n = max(r.nit for r in results)
        with self._quiet():
            for w in (self.play, self.sliders["k"]):
                w.max = max(n, 1)  # a slider needs max > min; k stays 0 when n = 0
                w.value = n
            self.play.interval = int(np.clip(6000 / max(n, 1), 50, 250))  # a run plays in ≈ 6 s
        kinds = ["ok" if r.success else "warn" for r in results]
        self._say(self._report(results), "ok" if all(k == "ok" for k in kinds) else "warn")
        self._show(n)

    # The drawing: an IKFigure here (arm panels and error curves); a subclass may draw elsewhere.
    def _make_drawing(self, projector):
        self.ik_figure = plotting.IKFigure(self.arm, self._titles, projector=projector)

    def _figure_and_static(self):
        return self.ik_figure.figure, self.ik_figure.static

    def _draw_runs(self, results):
        for i, r in enumerate(results):
            self.ik_figure.set_result(r, i, show=False)
        for ax, r, name in zip(self.ik_figure.axes, results, self._titles):
            ax.title.set_text(f"{name or ik.METHOD_NAMES[r.method]}, α = {r.alpha:.3g}")

    def _draw_iteration(self, k):
        self.ik_figure.show(k)

    def _report(self, results):
        """The status line: each run's message."""
        return ([f"{ik.METHOD_NAMES[r.method]}: {r.message}" for r in results] if len(results) > 1
                else results[0].message)

    def _show(self, k):
        self._draw_iteration(k)
        self.table.value = self._table(k)
        if self.view is not None:
            self.view.refresh()

    def _table(self, k):
        """q_k and Δq_k (degrees) of every run, with K(q_k) and ‖e_k‖."""
        f = self.style.widget_font
        rows = [[j.label + (" (°)" if j.kind == "revolute" else "")] for j in self.arm.joints]
        head = []
        foot = []
        for r in self.results:
            row = ik.history_rows(r, [min(k, r.nit)])[0]
            j = row.k
            name = ik.METHOD_NAMES[r.method] if len(self.results) > 1 else ""
            head += [f"{name} q<sub>{j}</sub>", f"Δq<sub>{j}</sub>"]
            for cells, a, b in zip(rows, row.q, [None] * len(row.q) if row.dq is None else row.dq):
                cells += [_number(a), "—" if b is None else _number(b)]
            x = [_number(v) for v in row.x[:2]] + ([f"{_number(row.x[2])}°"] if r.pose else [])
            foot.append(f"{name} K(q<sub>{j}</sub>) = ({', '.join(x)})"
                        f", ‖e<sub>{j}</sub>‖ = {row.error:.3g}")
        cell = "padding:1px 9px;text-align:right"
        out = [f"<div style='font-size:{f}'><table style='border-collapse:collapse'><tr><th></th>"]
        out += [f"<th style='{cell}'>{h}</th>" for h in head] + ["</tr>"]
        for row in rows:
            out += ["<tr>", f"<th style='{cell}'>{row[0]}</th>"]
            out += [f"<td style='{cell}'>{v}</td>" for v in row[1:]] + ["</tr>"]
        rule = "q<sub>k+1</sub> = q<sub>k</sub> + α Δq<sub>k</sub>"
        out.append("</table>" + "<br>".join(foot) + f"<div style='color:#666'>{rule}</div></div>")
        return "".join(out)

    def _alpha_slider(self, key, description, value):
        return self._slider(key, description, positive(value, key), 1e-4, 2.0, None, False, ".3g",
                            log=True)

    def _play_row(self):
        return widgets.HBox([self.play, self.sliders["k"]])


class IKExplorer(_IKBase):
    r"""One IK run from q0 to t, re-solved on every change, animated k = 0…n. See :func:`ik_explorer`.

    Attributes
    ----------
    sliders : dict of str to slider
        ``"x"``, ``"y"`` (and ``"theta"``, degrees) for t; ``"a1"``, ``"a2"``, ``"l2"`` for q0;
        ``"alpha"`` (log), ``"max_iter"``, ``"k"`` (the iteration shown).
    method, inverse : Dropdown
    play : Play
        jslinked to ``sliders["k"]``; its max is the iteration count.
    result : IKResult
        The last successful solve.
    ik_figure : plotting.IKFigure
    arm_artist, iterates, error_curve, target_artist
        Its artists.
    status, table : HTML
    """

    def __init__(self, method="newton", pose=False, arm=PS05_ARM, target=None, q0_deg=sheet.Q0_DEG,
                 alpha=None, max_iter=500, inverse="auto", projector=None):
        choice(method, "method", ik.METHODS)
        choice(inverse, "inverse", [v for _, v in INVERSE_OPTIONS])
        super().__init__(arm, pose, target, q0_deg, max_iter, projector)
        alpha = self._default_alpha(method) if alpha is None else alpha
        self.method = self._method_dropdown(method)
        self.inverse = widgets.Dropdown(options=INVERSE_OPTIONS, value=inverse, description="J⁺ by",
                                        style=self._desc(), layout=self._layout())
        alpha_slider = self._alpha_slider("alpha", "step α", alpha)
        self._watch([self.method], self._method_changed)
        self._watch([*self._target_sliders, *self._start_sliders, alpha_slider,
                     self.sliders["max_iter"], self.inverse], self.solve)
        self.inverse.disabled = method != "newton"
        controls = [self._heading("target t"), *self._target_sliders, self._heading("start q0"),
                    *self._start_sliders, self._heading("solver"), self.method, self.inverse,
                    alpha_slider, self.sliders["max_iter"]]
        self._start(controls, [self._play_row(), self.table])

    @staticmethod
    def _default_alpha(method):
        return sheet.ALPHA_NEWTON if method == "newton" else sheet.ALPHA_GRADIENT

    def _method_changed(self):
        with self._quiet():
            self.sliders["alpha"].value = self._default_alpha(self.method.value)
            self.inverse.disabled = self.method.value != "newton"
        self.solve()

    def _runs(self):
        return [(self.method.value, self.sliders["alpha"].value, self.inverse.value)]

    @property
    def result(self):
        """The last successful solve (IKResult)."""
        return self.results[0]

    arm_artist = property(lambda self: self.ik_figure.arm_artists[0])
    iterates = property(lambda self: self.ik_figure.iterates[0])
    target_artist = property(lambda self: self.ik_figure.targets[0])
    error_curve = property(lambda self: self.ik_figure.error_curve)


def ik_explorer(method="newton", pose=False, arm=PS05_ARM, target=None, q0_deg=sheet.Q0_DEG,
                alpha=None, max_iter=500, inverse="auto", projector=None):
    r"""Numerical IK, live: Newton's :math:`\Delta q = J^+ e` or gradient descent's :math:`\Delta q = J^T e`.

    Controls: the target t (x, y — and θ with ``pose=True``), the start q0, the step size
    α (log slider), the iteration cap, the method and Newton's inverse. Each change
    re-solves (:func:`planar_arm.ik.solve`). Play (or the iteration slider) walks through
    k = 0…n: the arm at :math:`q_k`, ghosts of the earlier iterates, the end-effector's
    path, the error curve, and :math:`q_k`, :math:`\Delta q_k` in degrees. The status line
    says how the run ended (``result.message``); a combination that cannot be solved
    (say ``inverse="inv"`` for the 2×3 position Jacobian) is reported there and the
    last good drawing stays.

    Parameters
    ----------
    method : {"newton", "gradient"}
    pose : bool
        Solve for the full pose (x, y, θ).
    arm : Arm
    target : sequence of float, optional
        (x, y), or (x, y, θ in degrees) with pose; default the sheet's (5, 10) (θ = 0°).
    q0_deg : sequence of float
        The start, angles in degrees; default the sheet's (90°, 0°, 8).
    alpha : float, optional
        Step size in [1e-4, 2]; default the sheet's: 0.1 for Newton, 0.01 for gradient descent
        (with α = 1 Newton needs ≈ 10 steps, with 0.1 ≈ 150).
    max_iter : int
        Iteration cap, 1…5000.
    inverse : {"auto", "right", "svd", "damped", "inv"}
        Newton's pseudo-inverse ("auto": J⁻¹ for a square J, else the right pseudo-inverse).
    projector : bool, optional

    Returns
    -------
    IKExplorer

    Examples
    --------
    >>> w = ik_explorer("gradient")
    >>> w.result.nit, len(w.iterates.path.get_xdata())
    (42, 43)
    """
    return IKExplorer(method, pose, arm, target, q0_deg, alpha, max_iter, inverse, projector)


class Race(_IKBase):
    """Newton and gradient descent from the same start to the same target, one Play control.

    See :func:`race`.

    Attributes
    ----------
    sliders : dict
        As for :class:`IKExplorer`, with ``"alpha_newton"`` and ``"alpha_gradient"``.
    results : list of IKResult
        [Newton's, gradient descent's].
    arm_artists : list of plotting.ArmArtist
    ik_figure : plotting.IKFigure
    play : Play
    status, table : HTML
    """

    _titles = ("Newton", "gradient descent")

    def __init__(self, pose=False, arm=PS05_ARM, target=None, q0_deg=sheet.Q0_DEG,
                 alpha_newton=sheet.ALPHA_NEWTON, alpha_gradient=sheet.ALPHA_GRADIENT, max_iter=500,
                 projector=None):
        super().__init__(arm, pose, target, q0_deg, max_iter, projector)
        alphas = [self._alpha_slider("alpha_newton", "α Newton", alpha_newton),
                  self._alpha_slider("alpha_gradient", "α gradient", alpha_gradient)]
        self._watch([*self._target_sliders, *self._start_sliders, *alphas, self.sliders["max_iter"]],
                    self.solve)
        groups = [widgets.VBox([self._heading("target t"), *self._target_sliders]),
                  widgets.VBox([self._heading("start q0"), *self._start_sliders]),
                  widgets.VBox([self._heading("step sizes"), *alphas, self.sliders["max_iter"]])]
        self._start([widgets.HBox(groups, layout=widgets.Layout(flex_flow="row wrap"))],
                    [self._play_row(), self.table], beside=False)

    def _runs(self):
        return [("newton", self.sliders["alpha_newton"].value, "auto"),
                ("gradient", self.sliders["alpha_gradient"].value, "auto")]

    arm_artists = property(lambda self: self.ik_figure.arm_artists)


def race(pose=False, arm=PS05_ARM, target=None, q0_deg=sheet.Q0_DEG, alpha_newton=sheet.ALPHA_NEWTON,
         alpha_gradient=sheet.ALPHA_GRADIENT, max_iter=500, projector=None):
    """Newton and gradient descent side by side on the same target and start, stepped by one Play.

    Each panel shows its run at :math:`\\min(k, n)`; the error curves share one log axis,
    so one sees which converges first and how (at the sheet's step sizes gradient descent
    needs 42 steps, Newton with α = 0.1 needs 153).

    Parameters
    ----------
    pose, arm, target, q0_deg, max_iter, projector
        As for :func:`ik_explorer`.
    alpha_newton, alpha_gradient : float
        The step sizes; default the sheet's 0.1 and 0.01.

    Returns
    -------
    Race

    Examples
    --------
    >>> w = race()
    >>> [r.nit for r in w.results], w.play.max
    ([153, 42], 153)
    """
    return Race(pose, arm, target, q0_deg, alpha_newton, alpha_gradient, max_iter, projector)


# ---- the convergence lab ------------------------------------------------------------
def _lab_figure(size, style):
    """A figure for the lab's plots, whose fonts are set in points by :mod:`planar_arm.convergence`.

    In projector mode the same layout gets more pixels per inch, so fonts, lines and
    markers grow with the figure.
    """
    fig = plotting.new_figure((size[0] / style.scale, size[1] / style.scale), style is plotting.PROJECTOR)
    fig.set_dpi(fig.dpi * style.scale)
    return fig


class FamilyExplorer(Race):
    """The race drawn in joint space: both runs' iterates on the solution family. See :func:`family_explorer`.

    Attributes
    ----------
    sliders : dict
        As for :class:`Race`: ``"x"``, ``"y"``; ``"a1"``, ``"a2"``, ``"l2"``; ``"alpha_newton"``,
        ``"alpha_gradient"``, ``"max_iter"``, ``"k"``.
    results : list of IKResult
        [Newton's, gradient descent's].
    family_plot : convergence.FamilyPlot
        Its artists: ``branches`` (the closed-form curves), ``paths``, ``starts``, ``ends``,
        ``markers`` (iterate k), ``label``.
    figure : Figure
    view : FigureView
    play : Play
    status, table : HTML
    """

    def __init__(self, arm=PS05_ARM, target=sheet.TARGET, q0_deg=sheet.Q0_DEG,
                 alpha_newton=sheet.ALPHA_NEWTON, alpha_gradient=sheet.ALPHA_GRADIENT, max_iter=500,
                 projector=None):
        super().__init__(False, arm, target, q0_deg, alpha_newton, alpha_gradient, max_iter, projector)

    def _make_drawing(self, projector):
        self.ik_figure, self.family_plot = None, None
        self._family_figure = _lab_figure((9.2, 6.2), self.style)

    def _figure_and_static(self):
        return self.family_plot.fig, ()

    def _draw_runs(self, results):
        t = results[0].target
        if self.family_plot is None:          # the paths' artists are made with the first runs
            self.family_plot = convergence.plot_family(t, results, fig=self._family_figure)
        else:
            self.family_plot.update(results, target=t)

    def _draw_iteration(self, k):
        self.family_plot.show(k)

    def _report(self, results):
        lines = []
        for r in results:
            text = f"{ik.METHOD_NAMES[r.method]}: {r.message}"
            if r.success:
                a1, a2, l2 = self.arm.to_degrees(r.q)
                b = int(convergence.branch_of(r.q, r.target))
                text += (f" — lands on the branch {convergence.BRANCHES[b]} at (α1, α2, l2) = "
                         f"({a1:.1f}°, {a2:.1f}°, {l2:.3f})".replace("-", "−"))
            lines.append(text)
        if np.all(np.isnan(convergence.family_degrees(results[0].target).a2)):
            lines.append(f"no solution to draw: t = ({_number(results[0].target[0])}, "
                         f"{_number(results[0].target[1])}) is out of reach for every l2 in [5, 10]")
        return lines

    arm_artists = property(lambda self: [])


def family_explorer(arm=PS05_ARM, target=sheet.TARGET, q0_deg=sheet.Q0_DEG, alpha_newton=sheet.ALPHA_NEWTON,
                    alpha_gradient=sheet.ALPHA_GRADIENT, projector=None, max_iter=500):
    r"""Where the iterates go: the solution family in joint space with both runs on top, live.

    For a position target the arm is redundant, so the solutions of K(q) = t form two
    curves in (α1, α2, l2), one per sign of α2 (the closed form,
    :func:`planar_arm.convergence.plot_family`): α2 against l2 and α1 against l2, in
    degrees. On top, Newton's and gradient descent's iterates from the same start; each
    lands on a different point of the family. Controls as for :func:`race`: the target,
    the start, the two step sizes and the cap (each change re-solves); Play or the
    iteration slider moves a marker along both paths. The status line gives each run's
    message and where it landed.

    Parameters
    ----------
    arm : Arm
        The sheet's arm (the family is its closed form).
    target : sequence of float, shape (2,)
        Default the sheet's (5, 10).
    q0_deg : sequence of float, shape (3,)
        The start (α1, α2 in degrees, l2); default the sheet's (90°, 0°, 8).
    alpha_newton, alpha_gradient : float
        Step sizes in [1e-4, 2]; default the sheet's 0.1 and 0.01.
    projector : bool, optional
    max_iter : int, default 500

    Returns
    -------
    FamilyExplorer

    Examples
    --------
    >>> w = family_explorer(alpha_newton=1.0)
    >>> [round(float(r.q[2]), 3) for r in w.results]          # l2 where each landed
    [5.004, 7.244]
    """
    return FamilyExplorer(arm, target, q0_deg, alpha_newton, alpha_gradient, max_iter, projector)


class BasinExplorer(_Explorer):
    """Basins of attraction, live: method, step size, start l2 and the colouring. See :func:`basin_explorer`.

    Attributes
    ----------
    sliders : dict
        ``"alpha"`` (log), ``"l2"``.
    method, colour_by : Dropdown
    map : convergence.BasinMap
        The last map solved.
    seconds : float
        How long that took.
    basin_plot : convergence.BasinPlot
    figure : Figure
    view : FigureView
    status : HTML
    """

    _COLOURINGS = [("branch reached", "branch"), ("iterations", "nit"), ("failure", "failure")]

    def __init__(self, arm=PS05_ARM, target=sheet.TARGET, method="newton", alpha=None, by="branch", l2=8.0,
                 n=100, max_iter=100, projector=None):
        super().__init__(arm, projector)
        choice(method, "method", ik.METHODS)
        choice(by, "by", convergence.BASIN_VIEWS)
        t = as_finite(target, "target")
        if t.shape != (2,):
            raise ValueError(f"target must be a position (x, y), shape (2,), got {t.shape}")
        self.target, self.n = t, count(n, "n", 2)
        self.max_iter = count(max_iter, "max_iter", 1)
        alpha = self._default_alpha(method) if alpha is None else positive(alpha, "alpha")
        lo, hi = arm.joints[2].limits
        self.method = self._method_dropdown(method)
        alpha_slider = self._slider("alpha", "step α", alpha, *self.ALPHA_RANGES[method], None, False, ".3g",
                                    log=True)
        l2_slider = self._slider("l2", "start l2", float(as_finite(l2, "l2")), lo, hi, 0.05, False, ".2f")
        self.colour_by = widgets.Dropdown(options=self._COLOURINGS, value=by, description="colour by",
                                          style=self._desc(), layout=self._layout())
        try:
            self._solve()
        except ValueError as err:
            raise ValueError(str(err)) from None
        fig = _lab_figure((10.0, 6.0), self.style)
        self.basin_plot = convergence.plot_basins(self.map, by, fig=fig, legend="all")
        self._finish_figure(fig)
        self._watch([self.method], self._method_changed)
        self._watch([alpha_slider, l2_slider], self.update)
        self._watch([self.colour_by], self._recolour)
        self._assemble([self._heading("solver"), self.method, alpha_slider,
                        self._heading("starts (α1, α2) on a grid, at"), l2_slider,
                        self._heading("view"), self.colour_by], self.view)
        self._report()
        self.view.refresh()

    #: The α slider's range per method: where something happens within a cap of about 100.
    ALPHA_RANGES = {"newton": (0.05, 2.5), "gradient": (1e-3, 0.1)}
    _default_alpha = staticmethod(lambda method: 1.0 if method == "newton" else sheet.ALPHA_GRADIENT)

    def _solve(self):
        start = time.perf_counter()
        m = convergence.basin_map(self.arm, self.target, l2=self.sliders["l2"].value, n=self.n,
                                  method=self.method.value, alpha=self.sliders["alpha"].value,
                                  max_iter=self.max_iter)
        self.map, self.seconds = m, time.perf_counter() - start

    def update(self):
        """Solve the grid for the current controls and show it in the same images."""
        self._solve()
        self.basin_plot.update(self.map)
        self._report()
        self.view.refresh()

    def _method_changed(self):
        s, (lo, hi) = self.sliders["alpha"], self.ALPHA_RANGES[self.method.value]
        with self._quiet():             # widen first, so that min <= max holds at every step
            s.min, s.max = min(s.min, math.log10(lo)), max(s.max, math.log10(hi))
            s.value = self._default_alpha(self.method.value)
            s.min, s.max = math.log10(lo), math.log10(hi)
        self.update()

    def _recolour(self):
        # Another colouring has its own colour scale, legend (and colorbar): redraw the same figure.
        self.basin_plot = convergence.plot_basins(self.map, self.colour_by.value, fig=self.figure,
                                                  legend="all")
        plotting.finish(self.figure)
        self.view.refresh()

    def _report(self):
        m = self.map
        shares = ", ".join(f"{100 * c / m.label.size:.3g}% {name}" for name, c in m.counts.items())
        capped = m.fraction("iteration cap")
        text = [f"{ik.METHOD_NAMES[m.method]}, α = {m.alpha:.3g}, start l2 = {m.l2:.2f}: {self.n} × {self.n} "
                f"starts solved at once in {self.seconds:.2f} s (cap {self.max_iter} iterations)", shares]
        if capped > 0.5:
            text.append(f"most starts ran all {self.max_iter} iterations without converging — that is "
                        "what the time is spent on; try another α")
        self._say(text, "warn" if capped > 0.5 or m.fraction("diverged") > 0.5 else "ok")


def basin_explorer(arm=PS05_ARM, target=sheet.TARGET, method="newton", alpha=None, by="branch", l2=8.0,
                   n=100, max_iter=100, projector=None):
    r"""Basins of attraction, live: which solution branch each start (α1, α2) reaches.

    An n × n grid of starts at a fixed l2 is solved in one batched call
    (:func:`planar_arm.convergence.basin_map`) on every change of the method, the step
    size α or l2, and drawn into the same image (:meth:`~planar_arm.convergence.BasinPlot.update`).
    "colour by" switches between the branch reached, the iterations taken and the kind of
    failure. The status line gives the shares and the time taken. At step sizes where
    most starts fail, every start runs the whole cap, so the cap is kept modest.

    Parameters
    ----------
    arm : Arm
    target : sequence of float, shape (2,)
    method : {"newton", "gradient"}
    alpha : float, optional
        Default 1 for Newton, 0.01 for gradient descent (and on a method change); the slider
        spans [0.05, 2.5] for Newton and [0.001, 0.1] for gradient descent
        (:attr:`BasinExplorer.ALPHA_RANGES`).
    by : {"branch", "nit", "failure"}
    l2 : float
        The starts' l2, in [5, 10].
    n : int, default 100
        Grid points per axis (about 0.2 s an event at 100 when most starts converge).
    max_iter : int, default 100
    projector : bool, optional

    Returns
    -------
    BasinExplorer

    Examples
    --------
    >>> w = basin_explorer(n=20)
    >>> w.map.label.shape, w.sliders["alpha"].value
    ((20, 20), 1.0)
    >>> w.method.value = "gradient"
    >>> w.map.method, w.map.alpha
    ('gradient', 0.01)
    """
    return BasinExplorer(arm, target, method, alpha, by, l2, n, max_iter, projector)
