r"""The convergence lab: where the iterates go, and how fast they get there.

The sheet says "keep on iterating"; this module shows *why* the iterates go where they go.

* **The solution family in joint space.** For a position target the arm is redundant: the
  solutions of K(q) = t form two curves in (α1, α2, l2), one per sign of α2
  (:func:`planar_arm.closed_form.position_family`). :func:`branch_of` names the branch a
  solved q reached; :func:`plot_family` draws the curves with iterate paths on top.
* **Basins of attraction.** :func:`basin_map` solves a grid of starts (α1, α2) at a fixed l2
  in one call of :func:`planar_arm.ik.solve_batch` and labels each start by the branch it
  reached or by how it failed; :func:`plot_basins` colours the grid.
* **Step-size sweep.** :func:`step_sweep` counts iterations against α and compares the
  outcome with the local bound α < 2/σ_max² of gradient descent (α < 2 for Newton).
* **Convergence order.** :func:`convergence_order` fits log‖e_{k+1}‖ against log‖e_k‖;
  :func:`predicted_rate` gives the linear rate the linearisation predicts; :func:`plot_order`.
* **Slides.** :func:`export` saves any figure sized for a projector, :func:`export_gif` an
  iterate animation.

Every figure is a :class:`matplotlib.figure.Figure` (no pyplot state); the functions that
draw return their artists in a small object whose ``update`` changes them in place, so a
widget can redraw without rebuilding. Angles are radians inside and degrees on every axis.
"""

import functools
import pickle
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import matplotlib as mpl
import numpy as np
from matplotlib import ticker
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from PIL import Image

from . import closed_form, ik, pinv, plotting
from ._validate import as_finite, as_vectors, choice, count, positive
from .ik import IKResult
from .transforms import wrap_angle

__all__ = ["BRANCHES", "Family", "family_degrees", "Nearest", "nearest_branch", "branch_of",
           "FamilyPlot", "plot_family",
           "LABELS", "BASIN_VIEWS", "BasinMap", "basin_map", "basin_labels", "BasinPlot", "plot_basins",
           "KINDS", "StepSweep", "step_sweep", "plot_sweep",
           "Order", "convergence_order", "predicted_rate", "plot_order",
           "export", "export_gif", "PROJECTOR_SIZE"]

#: The two branches of the position family, by the sign of the wrapped α2.
BRANCHES = ("α2 ≥ 0", "α2 < 0")

#: A basin map's labels: the branch reached (0, 1), or how the run failed (2…6).
LABELS = ("branch α2 ≥ 0", "branch α2 < 0", "diverged", "iteration cap", "stuck at a limit",
          "out of reach", "stalled / singular")
_FAILURE_CODE = {"diverged": 2, "max_iter": 3, "limit": 4, "out_of_reach": 5, "stalled": 6,
                 "singular": 6}

#: How a step-size sweep classifies each run.
KINDS = ("converged", "slow", "unstable", "stuck")

#: Pixel size of a slide: full HD.
PROJECTOR_SIZE = (1920, 1080)

# Okabe–Ito colours: distinguishable with the common colour-vision deficiencies.
_BLUE, _ORANGE, _GREEN, _VERMILLION = "#0072B2", "#E69F00", "#009E73", "#D55E00"
_PURPLE, _SKY, _YELLOW, _GREY = "#CC79A7", "#56B4E9", "#F0E442", "#8C8C8C"
_BRANCH_COLOURS = (_BLUE, _ORANGE)
_LABEL_COLOURS = (_BLUE, _ORANGE, _VERMILLION, "#000000", _GREY, _YELLOW, _PURPLE)
_METHOD_COLOURS = {"newton": "#000000", "gradient": _GREEN}

# Sized so that a 16:9 figure 12 in wide, saved at 1920 px, stays readable on a projector.
_STYLE = {"font.size": 15, "axes.titlesize": 17, "axes.labelsize": 16, "xtick.labelsize": 14,
          "ytick.labelsize": 14, "legend.fontsize": 13, "figure.titlesize": 18,
          "lines.linewidth": 2.5, "lines.markersize": 7, "axes.grid": True, "grid.alpha": 0.3,
          "axes.linewidth": 1.2}
_FIGSIZE = (12.0, 6.75)


def _styled(func):
    """Run `func` under the lab's rc style, so every artist it creates is projector-sized."""
    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with mpl.rc_context(_STYLE):
            return func(*args, **kwargs)
    return wrapper


def _figure(fig, figsize=_FIGSIZE):
    if fig is None:
        return Figure(figsize=figsize, layout="constrained")
    if not isinstance(fig, Figure):
        raise ValueError(f"fig must be a matplotlib.figure.Figure or None, got {fig!r}")
    fig.clear()
    fig.set_layout_engine("constrained")
    return fig


def _tidy(ax):
    # Tick labels are made lazily at draw time, outside the rc context: fix their size now.
    ax.tick_params(labelsize=_STYLE["xtick.labelsize"], width=1.2, length=5)
    return ax


def _position_target(target):
    t = as_finite(target, "target")
    if t.shape != (2,):
        raise ValueError(f"target must be a position (x, y), shape (2,), got {t.shape}")
    return t


def _sheet_like(arm):
    if arm.n != 3 or not arm.revolute_mask[1]:
        raise ValueError(f"arm must have three joints with α2 (q[1]) revolute, like the sheet's, got {arm!r}")
    return arm


def _single(result, name="result"):
    if not isinstance(result, IKResult):
        raise ValueError(f"{name} must be an IKResult, got {type(result).__name__}")
    if result.qs is None or np.ndim(result.q) != 1:
        raise ValueError(f"{name} must come from a single-start solve (ik.solve, ik.newton, "
                         f"ik.gradient_descent) with its history, got q of shape {np.shape(result.q)}")
    return result


def _results(results, name="results"):
    if results is None:
        return []
    if isinstance(results, IKResult):
        results = [results]
    return [_single(r, f"{name}[{i}]") for i, r in enumerate(results)]


_PALETTE = ("#000000", _GREEN, _BLUE, _PURPLE, _ORANGE)


def _colours(results):
    """One colour per result: by method (Newton black, gradient descent green), then the palette."""
    colours = [_METHOD_COLOURS.get(r.method, _PURPLE) for r in results]
    if len(set(colours)) < len(colours):
        colours = [_PALETTE[j % len(_PALETTE)] for j in range(len(results))]
    return colours


def _seam_path(x, y_deg):
    """A path (x, angle) drawn on the angle's cylinder: y wrapped to (−180°, 180°], split at the seam.

    Each step goes the short way round (at most 180°), the view of the joint space as a torus.
    NaN entries break the path.
    """
    xs, ys = [], []
    prev = None
    for xi, yi in zip(np.asarray(x, float), np.asarray(y_deg, float)):
        if not (np.isfinite(xi) and np.isfinite(yi)):
            if prev is not None:
                xs.append(np.nan)
                ys.append(np.nan)
            prev = None
            continue
        yw = 180.0 - (180.0 - yi) % 360.0
        if prev is not None:
            px, py = prev
            d = 180.0 - (180.0 - (yw - py)) % 360.0          # the short way, in (−180, 180]
            end = py + d
            if end > 180.0 or end <= -180.0:
                edge = 180.0 if d > 0 else -180.0
                xc = px + (edge - py) / d * (xi - px)
                xs += [xc, np.nan, xc]
                ys += [edge, np.nan, edge - 360.0 * np.sign(d)]
        xs.append(xi)
        ys.append(yw)
        prev = (xi, yw)
    return np.array(xs), np.array(ys)


# ---- 1. the solution family ---------------------------------------------------------------

class Family(NamedTuple):
    r"""The position family in degrees, for drawing.

    Attributes
    ----------
    l2 : ndarray, shape (k,)
    a1, a2 : ndarray, shape (2, k)
        α1 and α2 in degrees, wrapped to (−180°, 180°]; row b is branch b
        (0: α2 ≥ 0, 1: α2 < 0); NaN where that l2 cannot reach the target.
    """

    l2: np.ndarray
    a1: np.ndarray
    a2: np.ndarray


def family_degrees(target, l2=None):
    r"""The solution family of K(q) = t in degrees: for each l2, the two branches of α2.

    A view of :func:`planar_arm.closed_form.position_family` for plotting.

    Parameters
    ----------
    target : array_like, shape (2,)
    l2 : array_like, shape (k,), optional
        Where to sample; default 201 points over [5, 10].

    Returns
    -------
    Family

    Examples
    --------
    >>> fam = family_degrees([5, 10], l2=[5.0, 10.0])
    >>> fam.a2.round(3)
    array([[  90.   ,  112.024],
           [ -90.   , -112.024]])
    """
    fam = closed_form.position_family(_position_target(target), l2=l2)
    a1, a2 = np.degrees(wrap_angle(fam.q[..., 0])), np.degrees(wrap_angle(fam.q[..., 1]))
    return Family(fam.l2, a1, a2)


class Nearest(NamedTuple):
    """The closed-form solution nearest to q at q's own l2.

    Attributes
    ----------
    branch : ndarray of int, shape (...)
        0 (α2 ≥ 0) or 1 (α2 < 0); −1 where q's l2 cannot reach the target.
    distance : ndarray, shape (...)
        The angular distance √(Δα1² + Δα2²) to it in degrees, each Δ wrapped; NaN where unreachable.
    """

    branch: np.ndarray
    distance: np.ndarray


def nearest_branch(q, target):
    r"""Which branch of the family is nearest to q, at q's own l2, and how far (degrees).

    A solved q lies on the family: its distance is ~0 and ``branch`` equals :func:`branch_of`.

    Parameters
    ----------
    q : array_like, shape (..., 3)
        (α1, α2, l2) in radians and length.
    target : array_like, shape (2,)

    Returns
    -------
    Nearest

    Examples
    --------
    >>> from planar_arm import deg
    >>> nb = nearest_branch(deg(90, 0, 8), [5, 10])
    >>> int(nb.branch), round(float(nb.distance), 2)
    (1, 105.55)
    """
    q = as_vectors(q, "q", 3)
    t = _position_target(target)
    flat = q.reshape(-1, 3)
    fam = closed_form.position_family(t, l2=flat[:, 2])                 # q: (2, k, 3)
    d = np.degrees(wrap_angle(fam.q[..., :2] - flat[None, :, :2]))
    dist = np.sqrt(np.sum(d * d, axis=-1))                              # (2, k), NaN if unreachable
    dist = np.where(np.isnan(dist), np.inf, dist)
    b = np.argmin(dist, axis=0)
    dmin = dist[b, np.arange(flat.shape[0])]
    ok = np.isfinite(dmin)
    shape = q.shape[:-1]
    return Nearest(np.where(ok, b, -1).reshape(shape), np.where(ok, dmin, np.nan).reshape(shape))


def _branch_sign(q):
    return (wrap_angle(q[..., 1]) < 0).astype(int)


def branch_of(q, target, tol=1e-5):
    r"""The branch a solved q reached: 0 where the wrapped α2 ≥ 0, 1 where α2 < 0.

    Parameters
    ----------
    q : array_like, shape (..., 3)
        (α1, α2, l2) in radians and length, e.g. ``IKResult.q``.
    target : array_like, shape (2,)
    tol : float, default 1e-5
        q counts as a solution when ‖t − K(q)‖ < tol (K from :mod:`~planar_arm.closed_form`).

    Returns
    -------
    branch : ndarray of int, shape (...)
        0 or 1, and −1 where q is not a solution (it lies on no branch).

    Examples
    --------
    >>> from planar_arm import closed_form
    >>> fam = closed_form.position_family([5, 10], l2=[8.0])
    >>> branch_of(fam.q[:, 0], [5, 10])
    array([0, 1])
    >>> from planar_arm import deg
    >>> int(branch_of(deg(90, 0, 8), [5, 10]))
    -1
    """
    q = as_vectors(q, "q", 3)
    t = _position_target(target)
    tol = positive(tol, "tol")
    err = np.linalg.norm(closed_form.position(q) - t, axis=-1)
    return np.where(err < tol, _branch_sign(q), -1)


class FamilyPlot:
    """The artists of :func:`plot_family`; :meth:`update` changes them in place.

    Attributes
    ----------
    fig : Figure
    axes : tuple of Axes
        (α2 against l2, α1 against l2).
    target : ndarray, shape (2,)
    branches : list of list of Line2D
        ``branches[i][b]``: branch b's curve on axes i.
    paths, starts, ends : list of list of Line2D
        ``paths[j][i]``: result j's iterate path on axes i; ``starts``/``ends`` its first/last iterate.
    markers : list of list of Line2D
        ``markers[j][i]``: result j's iterate k on axes i, empty until :meth:`show`.
    label : Text
        "k = …" in the corner of the first axes, empty until :meth:`show`.
    legend : Legend
        The figure's legend; its entries for the paths follow :meth:`update`.
    results : list of IKResult
        The runs drawn.
    k : int or None
        The iteration :meth:`show` marks.
    """

    def __init__(self, fig, axes, branches, paths, starts, ends, l2, target, markers=None, label=None):
        self.fig, self.axes, self.branches = fig, axes, branches
        self.paths, self.starts, self.ends = paths, starts, ends
        self.markers, self.label = markers or [[] for _ in paths], label
        self._l2, self.target = l2, target
        self.results, self.k, self.legend = [], None, None

    @_styled
    def update(self, results=None, target=None):
        """Redraw in place: new iterate paths (as many results as at creation) and/or a new target.

        Parameters
        ----------
        results : IKResult or sequence of IKResult, optional
        target : array_like, shape (2,), optional
        """
        t = self.target if target is None else _position_target(target)
        if results is not None:             # check everything before changing anything
            results = _results(results)
            for r in results:
                if r.target.shape != (2,) or not np.allclose(r.target, t):
                    raise ValueError(f"results must solve the plotted target {t.tolist()}, "
                                     f"got a run to {r.target.tolist()}")
            if len(results) != len(self.paths):
                raise ValueError(f"results must hold {len(self.paths)} results (as at creation), "
                                 f"got {len(results)}")
        if target is not None:
            self.target = t
            fam = family_degrees(self.target, self._l2)
            for i, angles in enumerate((fam.a2, fam.a1)):
                for b in range(2):
                    self.branches[i][b].set_data(*_seam_path(fam.l2, angles[b]))
            if self.fig._suptitle is not None:
                self.fig._suptitle.set_text(_family_title(self.target))
        if results is not None:
            self.results = results
            for j, r in enumerate(results):
                qd = np.degrees(wrap_angle(r.qs[:, :2]))
                for i, col in enumerate((1, 0)):
                    self.paths[j][i].set_data(*_seam_path(r.qs[:, 2], qd[:, col]))
                    self.paths[j][i].set_label(plotting.run_title(r))
                    self.starts[j][i].set_data(r.qs[:1, 2], qd[:1, col])
                    self.ends[j][i].set_data(r.qs[-1:, 2], qd[-1:, col])
                if self.legend is not None:
                    self.legend.texts[2 + j].set_text(plotting.run_title(r))
            if self.k is not None:
                self.show(self.k)
        return self

    def show(self, k):
        """Mark iterate k on every path (clipped to each run's length); returns self.

        Parameters
        ----------
        k : int
        """
        self.k = int(k)
        for r, markers in zip(self.results, self.markers):
            j = int(np.clip(self.k, 0, r.nit))
            qd = np.degrees(wrap_angle(r.qs[j, :2]))
            for marker, col in zip(markers, (1, 0)):
                marker.set_data([r.qs[j, 2]], [qd[col]])
        if self.label is not None:
            done = [f"{ik.METHOD_NAMES.get(r.method, r.method)} done at {r.nit}"
                    for r in self.results if r.nit < self.k]
            self.label.set_text(f"k = {self.k}" + (f" ({', '.join(done)})" if done else ""))
        return self


@_styled
def plot_family(target, results=None, fig=None, l2=None):
    r"""The solution family in joint space, α2 and α1 against l2, with iterate paths on top.

    Newton's minimum-norm steps and gradient descent's steps land on different points of the
    same curves. Paths are drawn on the angle's cylinder: each step goes the short way round
    and crosses the ±180° seam where it must.

    Parameters
    ----------
    target : array_like, shape (2,)
    results : IKResult or sequence of IKResult, optional
        Single-start runs (with history) for the same target, e.g. Newton and gradient descent.
    fig : Figure, optional
        Drawn into (cleared first); default a new 16:9 figure.
    l2 : array_like, shape (k,), optional
        Where to sample the family; default 201 points over [5, 10].

    Returns
    -------
    FamilyPlot

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg, ik
    >>> r = ik.gradient_descent(PS05_ARM, [5, 10], deg(90, 0, 8))
    >>> p = plot_family([5, 10], [r])
    >>> p.ends[0][0].get_ydata().round(1)          # α2 where gradient descent landed
    array([-100.9])
    """
    t = _position_target(target)
    results = _results(results)
    fam = family_degrees(t, l2)
    fig = _figure(fig)
    axes = tuple(_tidy(ax) for ax in fig.subplots(1, 2, sharex=True))
    branches = []
    lo, hi = closed_form.L2_LIMITS
    for ax, angles, name in zip(axes, (fam.a2, fam.a1), ("α2", "α1")):
        lines = [ax.plot(*_seam_path(fam.l2, angles[b]), color=_BRANCH_COLOURS[b], lw=7, alpha=0.45,
                         solid_capstyle="round", label=f"solutions, branch {BRANCHES[b]}")[0]
                 for b in range(2)]
        branches.append(lines)
        ax.set_xlabel("l2 (length units)")
        ax.set_ylabel(f"{name} (degrees)")
        ax.set_ylim(-180, 180)
        ax.set_yticks(np.arange(-180, 181, 45))
        ax.set_xlim(lo - 0.3, hi + 0.3)
        for edge in (lo, hi):
            ax.axvline(edge, color=_GREY, ls=":", lw=1.5)
    axes[0].set_title("α2 against l2")
    axes[1].set_title("α1 against l2")
    paths, starts, ends, markers = [], [], [], []
    styles = ["-", "--", "-.", ":"]
    for j, (r, colour) in enumerate(zip(results, _colours(results))):
        pj, sj, ej, mj = [], [], [], []
        for ax in axes:
            pj.append(ax.plot([], [], color=colour, ls=styles[j % 4], marker="o", ms=4, lw=2,
                              label=plotting.run_title(r))[0])
            sj.append(ax.plot([], [], ls="none", marker="s", ms=11, mfc="white", mec=colour, mew=2.5)[0])
            ej.append(ax.plot([], [], ls="none", marker="*", ms=18, color=colour, mec="white", mew=1)[0])
            mj.append(ax.plot([], [], ls="none", marker="o", ms=15, mfc=colour, mec="white", mew=2,
                              zorder=5)[0])
        paths.append(pj)
        starts.append(sj)
        ends.append(ej)
        markers.append(mj)
    label = axes[0].text(0.03, 0.97, "", transform=axes[0].transAxes, ha="left", va="top",
                         fontsize=_STYLE["font.size"], zorder=6,
                         bbox=dict(facecolor="white", edgecolor="none", alpha=0.8, pad=2))
    plot = FamilyPlot(fig, axes, branches, paths, starts, ends, fam.l2, t, markers, label)
    if results:
        plot.update(results)
    handles = branches[0] + [p[0] for p in paths] + [
        Line2D([], [], ls="none", marker="s", ms=11, mfc="white", mec="0.3", mew=2.5, label="start"),
        Line2D([], [], ls="none", marker="*", ms=18, color="0.3", label="landing point"),
        Line2D([], [], color=_GREY, ls=":", lw=1.5, label="l2 limits")]
    columns = 4 if fig.get_figwidth() >= 11 else 3          # a narrower figure: a taller legend
    plot.legend = fig.legend(handles=handles, loc="outside lower center", ncols=min(columns, len(handles)),
                             frameon=False)
    fig.suptitle(_family_title(t))
    return plot


def _family_title(t):
    return f"Solutions of K(q) = ({t[0]:g}, {t[1]:g}) in joint space"


# ---- 2. basins of attraction -------------------------------------------------------------

@dataclass(frozen=True)
class BasinMap:
    r"""Where each start of a grid (α1, α2) at fixed l2 ends up.

    Attributes
    ----------
    a1, a2 : ndarray, shape (n,)
        The grid's α1 (columns) and α2 (rows) in degrees, from −180° in steps of 360°/n.
    l2 : float
        The starts' l2.
    label : ndarray of int, shape (n, n)
        ``label[i, j]`` for the start (a1[j], a2[i]): an index into :data:`LABELS` —
        0 / 1 the branch reached (sign of α2), 2 diverged, 3 iteration cap, 4 stuck at a
        limit, 5 out of reach, 6 stalled or singular.
    result : IKResult
        The batched run; its ``q`` (n, n, 3), ``status``, ``nit`` and ``error`` (n, n).
    target : ndarray, shape (2,)
    """

    a1: np.ndarray
    a2: np.ndarray
    l2: float
    label: np.ndarray
    result: IKResult = field(repr=False)
    target: np.ndarray

    @property
    def nit(self):
        """Iterations of each start, shape (n, n)."""
        return self.result.nit

    @property
    def method(self):
        return self.result.method

    @property
    def alpha(self):
        return self.result.alpha

    @property
    def counts(self):
        """How many starts got each label, ``{label name: count}`` (labels that occur)."""
        return {name: int(np.sum(self.label == i)) for i, name in enumerate(LABELS)
                if np.any(self.label == i)}

    def fraction(self, name):
        """Share of the starts with the label `name` (one of :data:`LABELS`)."""
        choice(name, "name", LABELS)
        return float(np.mean(self.label == LABELS.index(name)))

    def at(self, a1, a2):
        """The label (a name from :data:`LABELS`) of the grid start nearest to (a1, a2), in degrees.

        Examples
        --------
        >>> from planar_arm import PS05_ARM
        >>> basin_map(PS05_ARM, [5, 10], n=8).at(90, 0)        # the sheet's start, at l2 = 8
        'branch α2 < 0'
        """
        a1, a2 = (float(as_finite(v, name)) for v, name in ((a1, "a1"), (a2, "a2")))
        step = 360.0 / self.a1.size
        j, i = (int(np.round((180.0 - (180.0 - v) % 360.0 + 180.0) / step)) % self.a1.size for v in (a1, a2))
        return LABELS[int(self.label[i, j])]


def basin_labels(result):
    """Label a batched result for :class:`BasinMap`: branch 0/1 where it converged, else the failure code.

    Parameters
    ----------
    result : IKResult
        From :func:`planar_arm.ik.solve_batch`, q of shape (..., 3).

    Returns
    -------
    label : ndarray of int, shape (...)
    """
    label = np.full(np.shape(result.success), _FAILURE_CODE["stalled"])
    for status, code in _FAILURE_CODE.items():
        label[result.status == status] = code
    label[result.success] = _branch_sign(result.q[result.success])
    return label


def basin_map(arm, target, l2=8.0, n=200, method="newton", alpha=None, max_iter=200, tol=1e-6,
              inverse=None, damping=0.1, limits="clip"):
    r"""Basins of attraction: solve every start of an n×n grid (α1, α2) at fixed l2 at once.

    The grid covers [−180°, 180°)² (a1 = −180° + 360° j/n); all n² starts go to
    :func:`planar_arm.ik.solve_batch` in one call. 200×200 takes well under a second
    for Newton (α = 1) and gradient descent (α = 0.01) on two cores.

    Parameters
    ----------
    arm : Arm
        The sheet's arm, or another with three joints and α2 = q[1] revolute.
    target : array_like, shape (2,)
    l2 : float, default 8
        The starts' prismatic length, within its limits.
    n : int, default 200
        Grid points per axis (>= 2).
    method : {"newton", "gradient"}
    alpha : float, optional
        Step size; default 1 for Newton, 0.01 for gradient descent.
    max_iter : int, default 200
        The iteration cap: a start still running then is labelled "iteration cap".
    tol, inverse, damping, limits
        As for :func:`planar_arm.ik.solve`.

    Returns
    -------
    BasinMap

    Examples
    --------
    >>> from planar_arm import PS05_ARM
    >>> m = basin_map(PS05_ARM, [5, 10], n=20, method="gradient")
    >>> m.label.shape, m.counts
    ((20, 20), {'branch α2 ≥ 0': 200, 'branch α2 < 0': 200})
    """
    _sheet_like(arm)
    t = _position_target(target)
    n = count(n, "n", minimum=2)
    l2_value = as_finite(l2, "l2")
    if l2_value.ndim != 0:
        raise ValueError(f"l2 must be a single number, got shape {l2_value.shape}")
    l2 = float(l2_value)
    grid = -180.0 + 360.0 * np.arange(n) / n
    A1, A2 = np.meshgrid(np.radians(grid), np.radians(grid))         # rows: α2, columns: α1
    q0s = np.stack([A1, A2, np.full_like(A1, l2)], axis=-1)
    arm.check(q0s[:1, :1], check_limits=limits == "clip")               # "l2 = 12 is outside its limits"
    result = ik.solve_batch(arm, t, q0s, method=method, alpha=alpha, tol=tol, max_iter=max_iter,
                            inverse=inverse, damping=damping, limits=limits)
    return BasinMap(grid, grid.copy(), l2, basin_labels(result), result, t)


BASIN_VIEWS = ("branch", "nit", "failure")


class BasinPlot:
    """The artists of :func:`plot_basins`; :meth:`update` swaps in new maps of the same size.

    Attributes
    ----------
    fig : Figure
    axes : list of Axes
    images : list of AxesImage
        One per map; ``images[i].set_data`` takes an (n, n) array.
    solutions : list of Line2D
        The exact solutions at the maps' l2 (stars).
    by : str
    """

    def __init__(self, fig, axes, images, solutions, by):
        self.fig, self.axes, self.images, self.solutions, self.by = fig, axes, images, solutions, by

    @_styled
    def update(self, maps):
        """Show new maps (same count and grid size as at creation) in place."""
        maps = _many(maps, BasinMap, "maps")
        if len(maps) != len(self.images):
            raise ValueError(f"maps must hold {len(self.images)} maps (as at creation), got {len(maps)}")
        for ax, im, sol, m in zip(self.axes, self.images, self.solutions, maps):
            im.set_data(_basin_values(m, self.by))
            sol.set_data(*_solutions_at(m))
            ax.set_title(_basin_title(m))
        if self.by == "nit":                 # the colour scale follows the new maps (and its colorbar)
            top = _nit_top(maps)
            for im in self.images:
                im.norm.vmax = top
        return self


def _many(items, kind, name):
    """One `kind` or a non-empty sequence of them, as a list."""
    if isinstance(items, kind):
        items = [items]
    items = list(items)
    if not items or not all(isinstance(i, kind) for i in items):
        raise ValueError(f"{name} must be a {kind.__name__} or a non-empty sequence of them, got {items!r}")
    return items


def _basin_values(m, by):
    if by == "nit":
        return np.ma.masked_where(~m.result.success, np.maximum(m.nit, 1))
    if by == "failure":
        return np.where(m.label < 2, -1, m.label)
    return m.label


def _solutions_at(m):
    fam = family_degrees(m.target, [m.l2])
    return fam.a1[:, 0], fam.a2[:, 0]


def _nit_top(maps):
    return max(max(int(m.result.nit.max()) for m in maps), 10)


def _basin_title(m):
    return f"{ik.METHOD_NAMES.get(m.method, m.method)}, α = {m.alpha:.3g}, l2 = {m.l2:.3g}"


@_styled
def plot_basins(maps, by="branch", fig=None, legend="present"):
    r"""Colour each start of basin maps by the branch it reached, its iteration count, or its failure.

    Parameters
    ----------
    maps : BasinMap or sequence of BasinMap
        One panel each, side by side (e.g. Newton and gradient descent).
    by : {"branch", "nit", "failure"}
        "branch": the branch reached, failures in their own colours; "nit": iterations to
        converge (log colour scale), non-converged starts in vermillion; "failure": converged
        starts light grey, failures coloured by kind.
    fig : Figure, optional
    legend : {"present", "all"}
        Name the labels that occur in `maps`, or every label (for a plot whose maps
        :meth:`BasinPlot.update` will change).

    Returns
    -------
    BasinPlot

    Examples
    --------
    >>> from planar_arm import PS05_ARM
    >>> m = basin_map(PS05_ARM, [5, 10], n=10)
    >>> p = plot_basins(m, by="nit")
    >>> p.images[0].get_array().shape
    (10, 10)
    """
    maps = _many(maps, BasinMap, "maps")
    choice(by, "by", BASIN_VIEWS)
    choice(legend, "legend", ("present", "all"))
    fig = _figure(fig)
    fig.get_layout_engine().set(wspace=0.06)       # keep "180" and "−180" of neighbours apart
    axes = [_tidy(ax) for ax in np.atleast_1d(fig.subplots(1, len(maps), sharex=True, sharey=True))]
    images, solutions = [], []
    h = 360.0 / maps[0].a1.size
    extent = (-180 - h / 2, 180 - h / 2, -180 - h / 2, 180 - h / 2)
    if by == "nit":
        cmap = mpl.colormaps["viridis"].with_extremes(bad=_VERMILLION)
        norm = LogNorm(1, _nit_top(maps))
    elif by == "failure":
        # Values: −1 converged, 2… failures (0 and 1 never occur in this view).
        cmap = ListedColormap(["#E6E6E6"] * 3 + list(_LABEL_COLOURS[2:]))
        norm = BoundaryNorm(np.arange(-1.5, len(LABELS)), cmap.N)
    else:
        cmap = ListedColormap(_LABEL_COLOURS)
        norm = BoundaryNorm(np.arange(-0.5, len(LABELS)), cmap.N)
    for ax, m in zip(axes, maps):
        im = ax.imshow(_basin_values(m, by), origin="lower", extent=extent, cmap=cmap, norm=norm,
                       interpolation="nearest", aspect="auto")
        ax.set_box_aspect(1)               # square, as the ranges are equal (better with a colorbar)
        images.append(im)
        solutions.append(ax.plot(*_solutions_at(m), ls="none", marker="*", ms=20, color="white",
                                 mec="black", mew=1.5)[0])
        ax.set_title(_basin_title(m))
        ax.set_xlabel("start α1 (degrees)")
        ax.set_xticks(np.arange(-180, 181, 90))
        ax.set_yticks(np.arange(-180, 181, 90))
        ax.set_xlim(extent[:2])        # each cell centred on its start: the grid's own edges
        ax.set_ylim(extent[2:])
        ax.grid(False)
    axes[0].set_ylabel("start α2 (degrees)")
    star = Line2D([], [], ls="none", marker="*", ms=20, color="white", mec="black", mew=1.5,
                  label=f"exact solutions at l2 = {maps[0].l2:g}")
    if by == "nit":
        cb = fig.colorbar(images[0], ax=axes, shrink=0.85, pad=0.02)
        cb.set_label("iterations to converge")
        cb.ax.tick_params(labelsize=_STYLE["ytick.labelsize"])
        handles = [Patch(facecolor=_VERMILLION, edgecolor="0.3", label="did not converge"), star]
    else:
        present = set(np.unique(np.concatenate([m.label.ravel() for m in maps])))
        shown = [i for i in range(len(LABELS)) if i in present or i < 2 or legend == "all"]
        if by == "failure":
            handles = [Patch(facecolor="#E6E6E6", edgecolor="0.3", label="converged")]
            shown = [i for i in shown if i >= 2]
        else:
            handles = []
        handles += [Patch(facecolor=_LABEL_COLOURS[i], edgecolor="0.3", label=LABELS[i])
                    for i in shown] + [star]
    if len(maps) == 1:      # a square panel leaves room at the side: the legend goes there
        fig.legend(handles=handles, loc="outside left center", frameon=False)
    else:
        fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 4), frameon=False)
    fig.suptitle(f"Basins of attraction: where each start (α1, α2) ends, target "
                 f"({maps[0].target[0]:g}, {maps[0].target[1]:g})")
    return BasinPlot(fig, axes, images, solutions, by)


# ---- 3. step-size sweep ------------------------------------------------------------------

@dataclass(frozen=True)
class StepSweep:
    r"""Iterations to converge against the step size α, from one start.

    Attributes
    ----------
    method : str
    alphas : ndarray, shape (k,)
        Increasing.
    nit : ndarray of int, shape (k,)
    status : ndarray of str, shape (k,)
    kind : ndarray of str, shape (k,)
        One of :data:`KINDS` per α: "converged"; "slow" (the cap came while ‖e‖ was still
        falling steadily: α too small); "unstable" (diverged, or wandered without settling:
        α too large); "stuck" (on a limit, stalled, singular, out of reach).
    branch : ndarray of int, shape (k,)
        The branch reached (0: α2 ≥ 0, 1: α2 < 0), −1 where not converged.
    results : list of IKResult
        Every run, with its history.
    q0 : ndarray, shape (3,)
    q_solution : ndarray, shape (3,)
        The solution reached with the smallest converging α (the gradient flow's end);
        NaN if none converged.
    sigma_start, sigma_solution : float
        σ_max of J at the start and at q_solution.
    bound_start, bound_solution : float
        The local bound on α there: 2/σ_max² for gradient descent, 2 for Newton.
    explanation : str
        What the sweep shows about the bound, with its numbers.
    """

    method: str
    alphas: np.ndarray
    nit: np.ndarray
    status: np.ndarray
    kind: np.ndarray
    branch: np.ndarray
    results: list = field(repr=False)
    q0: np.ndarray = field(repr=False)
    q_solution: np.ndarray = field(repr=False)
    sigma_start: float = np.nan
    sigma_solution: float = np.nan
    bound_start: float = np.nan
    bound_solution: float = np.nan
    explanation: str = ""

    @property
    def converged(self):
        """Boolean mask over alphas, shape (k,)."""
        return self.kind == "converged"

    @property
    def largest_converging(self):
        """The largest α that converged (NaN if none)."""
        return float(self.alphas[self.converged].max()) if self.converged.any() else np.nan

    @property
    def first_unstable(self):
        """The smallest α classified unstable above the smallest converging one (NaN if none)."""
        if not self.converged.any():
            return np.nan
        above = (self.kind == "unstable") & (self.alphas > self.alphas[self.converged].min())
        return float(self.alphas[above].min()) if above.any() else np.nan


def _kind(r):
    if r.success:
        return "converged"
    if r.status == "max_iter":
        tail = r.errors[r.errors.size // 2:]
        steady = np.all(np.diff(tail) <= 1e-12 * (1 + tail[:-1]))
        return "slow" if steady else "unstable"
    return "unstable" if r.status == "diverged" else "stuck"


def _sigma_max(arm, q, pose):
    return float(pinv.svd(arm.jacobian(q, pose=pose, check_limits=False)).S[0])


def _sweep_explanation(method, alphas, kind, s0, s1, b0, b1):
    ok = kind == "converged"
    if method == "newton":
        odd = alphas[(kind == "unstable") & (alphas < 2)]
        text = ("Near a solution Newton's error shrinks by |1 − α| per step (J J⁺ = I), so the "
                "local bound is α < 2 wherever J has full rank: quadratic at α = 1, linear otherwise.")
        if ok.any():
            text += f" Here Newton converged for α from {alphas[ok].min():.3g} to {alphas[ok].max():.3g}."
        if odd.size:
            text += (f" Far from the solution the linearisation does not hold: "
                     f"{', '.join(f'{a:.3g}' for a in odd)} (below 2) still wandered without settling.")
        return text
    text = (f"Local bound α < 2/σ_max²: {b0:.3g} at the start (σ_max = {s0:.3g}) and {b1:.3g} at the "
            f"solution (σ_max = {s1:.3g}).")
    if ok.any():
        text += f" Gradient descent converged up to α = {alphas[ok].max():.3g}"
        bad = alphas[(kind == "unstable") & (alphas > alphas[ok].min())]
        text += f" and failed to settle from α = {bad.min():.3g} on." if bad.size else "."
    text += (" The bound is local: it holds where J is. The iterates travel through configurations "
             "with larger or smaller σ_max, and clipping at l2's limits changes J, so the bound at "
             "the start only governs the first steps; whether the iterates finally settle is decided "
             "by the bound at the solution they approach.")
    if ok.any() and alphas[ok].max() > b0:
        text += (f" Here the start's bound is conservative: α = {alphas[ok].max():.3g} > {b0:.3g} "
                 f"still converges, because J is smaller (σ_max {s1:.3g} < {s0:.3g}) where the "
                 "iterates end.")
    return text


def step_sweep(arm, target, q0, method="gradient", alphas=None, max_iter=1000, tol=1e-6,
               inverse=None, limits="clip"):
    r"""Iterations to converge against α, and the local bound on α, from one start.

    For gradient descent the linearisation :math:`e_{k+1} \approx (I - \alpha J J^T) e_k`
    is stable when :math:`\alpha < 2/\sigma_{max}^2(J)`; for Newton
    :math:`e_{k+1} \approx (1 - \alpha)\, e_k`, stable for α < 2. Both are local.

    Parameters
    ----------
    arm : Arm
    target : array_like, shape (2,)
    q0 : array_like, shape (3,)
        The start, radians and length (as for :func:`planar_arm.ik.solve`; e.g. ``sheet.q0()``).
    method : {"newton", "gradient"}
    alphas : array_like, shape (k,), optional
        Step sizes > 0. Default 41 on a log scale: for Newton 0.01 to 4; for gradient
        descent 0.01 to 10 times the start's bound 2/σ_max².
    max_iter : int, default 1000
    tol, inverse, limits
        As for :func:`planar_arm.ik.solve`.

    Returns
    -------
    StepSweep

    Examples
    --------
    >>> from planar_arm import PS05_ARM, sheet
    >>> s = step_sweep(PS05_ARM, [5, 10], sheet.q0(), alphas=[0.001, 0.01, 0.05])
    >>> s.kind.tolist(), round(s.bound_start, 5)
    (['converged', 'converged', 'unstable'], 0.00515)
    """
    _sheet_like(arm)
    t = _position_target(target)
    choice(method, "method", ik.METHODS)
    q0 = arm.check(as_vectors(q0, "q0", arm.n), check_limits=limits == "clip")
    if q0.ndim != 1:
        raise ValueError(f"q0 must have shape ({arm.n},), got {q0.shape}")
    s0 = _sigma_max(arm, q0, False)
    b0 = 2.0 if method == "newton" else 2.0 / s0**2
    if alphas is None:
        alphas = np.geomspace(0.01, 4, 41) if method == "newton" else b0 * np.geomspace(0.01, 10, 41)
    alphas = as_finite(alphas, "alphas")
    if alphas.ndim != 1 or alphas.size == 0 or np.any(alphas <= 0):
        raise ValueError(f"alphas must be a non-empty 1-D array of step sizes > 0, got {alphas!r}")
    alphas = np.sort(alphas)
    runs = [ik.solve(arm, t, q0, method, a, tol, max_iter, inverse, limits=limits) for a in alphas]
    kind = np.array([_kind(r) for r in runs])
    ok = kind == "converged"
    q_solution = runs[int(np.argmax(ok))].q if ok.any() else np.full(3, np.nan)
    s1 = _sigma_max(arm, q_solution, False) if ok.any() else np.nan
    b1 = 2.0 if method == "newton" else 2.0 / s1**2
    branch = np.array([int(_branch_sign(r.q)) if r.success else -1 for r in runs])
    return StepSweep(method, alphas, np.array([r.nit for r in runs]), np.array([r.status for r in runs]),
                     kind, branch, runs, q0, q_solution, s0, s1, b0, b1,
                     _sweep_explanation(method, alphas, kind, s0, s1, b0, b1))


_KIND_SHADE = {"slow": ("#BDBDBD", "too slow for the cap"),
               "unstable": (_VERMILLION, "wanders or diverges"),
               "stuck": (_PURPLE, "stuck (limit, stall)")}


@_styled
def plot_sweep(sweeps, fig=None):
    r"""Iterations to converge against α (log axes), one panel per sweep, failures shaded.

    Converged runs are dots coloured by the branch they reached; α where the run did not
    converge is shaded (grey: too slow for the cap, vermillion: unstable). Vertical lines mark
    the local bound at the start and at the solution.

    Parameters
    ----------
    sweeps : StepSweep or sequence of StepSweep
    fig : Figure, optional

    Returns
    -------
    fig : Figure
    axes : list of Axes

    Examples
    --------
    >>> from planar_arm import PS05_ARM, sheet
    >>> s = step_sweep(PS05_ARM, [5, 10], sheet.q0(), alphas=[0.001, 0.01, 0.05])
    >>> fig, axes = plot_sweep(s)
    >>> axes[0].get_xscale()
    'log'
    """
    sweeps = _many(sweeps, StepSweep, "sweeps")
    fig = _figure(fig)
    axes = [_tidy(ax) for ax in np.atleast_1d(fig.subplots(1, len(sweeps), sharey=True))]
    shades_used = set()
    for ax, s in zip(axes, sweeps):
        a = s.alphas
        # Shade each α's cell (between geometric midpoints) by its kind.
        edges = np.sqrt(a[:-1] * a[1:]) if a.size > 1 else np.array([])
        lo_edges = np.concatenate([[a[0] / 1.1], edges])
        hi_edges = np.concatenate([edges, [a[-1] * 1.1]])
        for kind, (colour, _) in _KIND_SHADE.items():
            for i in np.nonzero(s.kind == kind)[0]:
                ax.axvspan(lo_edges[i], hi_edges[i], color=colour, alpha=0.35, lw=0)
                shades_used.add(kind)
        cap = max(r.nit for r in s.results)
        for b in range(2):
            sel = s.branch == b
            ax.plot(a[sel], s.nit[sel], ls="none", marker="o", ms=8, color=_BRANCH_COLOURS[b])
        conv = s.converged
        ax.plot(a[conv], s.nit[conv], color="0.4", lw=1.2, zorder=1)
        ax.plot(a[~conv], np.full((~conv).sum(), cap), ls="none", marker="x", ms=9, mew=2.5, color="0.2")
        if s.method == "gradient":
            ax.axvline(s.bound_start, color="black", ls="--", lw=2)
            ax.axvline(s.bound_solution, color="black", ls="-.", lw=2)
        else:
            ax.axvline(2.0, color="black", ls=(0, (1, 1)), lw=2.5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(top=cap * 1.6)
        ax.set_xlim(lo_edges[0], hi_edges[-1])
        ax.set_xlabel("step size α")
        ax.set_title(ik.METHOD_NAMES[s.method])
    axes[0].set_ylabel("iterations to converge")
    handles = [Line2D([], [], ls="none", marker="o", ms=8, color=_BRANCH_COLOURS[b],
                      label=f"converged to {BRANCHES[b]}") for b in range(2)]
    handles.append(Line2D([], [], ls="none", marker="x", ms=9, mew=2.5, color="0.2",
                          label="not converged"))
    handles += [Patch(color=_KIND_SHADE[k][0], alpha=0.35, label=_KIND_SHADE[k][1])
                for k in _KIND_SHADE if k in shades_used]
    if any(s.method == "gradient" for s in sweeps):
        handles += [Line2D([], [], color="black", ls="--", lw=2, label="bound 2/σ_max², start"),
                    Line2D([], [], color="black", ls="-.", lw=2, label="bound 2/σ_max², solution")]
    if any(s.method == "newton" for s in sweeps):
        handles.append(Line2D([], [], color="black", ls=(0, (1, 1)), lw=2.5, label="Newton's bound α = 2"))
    fig.legend(handles=handles, loc="outside lower center", ncols=4, frameon=False)
    fig.suptitle("Iterations to converge against the step size α")
    return fig, axes


# ---- 4. convergence order ----------------------------------------------------------------

class Order(NamedTuple):
    r"""The measured convergence order and linear rate.

    Attributes
    ----------
    order : float
        The slope of log‖e_{k+1}‖ against log‖e_k‖ (least squares).
    rate : float
        The linear rate ‖e_{k+1}‖/‖e_k‖ (geometric mean over the fitted pairs).
    pairs : ndarray, shape (p, 2)
        The pairs (‖e_k‖, ‖e_{k+1}‖) used.
    """

    order: float
    rate: float
    pairs: np.ndarray


def _errors(errors):
    if isinstance(errors, IKResult):
        errors = _single(errors, "errors").errors
    e = as_finite(errors, "errors")
    if e.ndim != 1:
        raise ValueError(f"errors must be a 1-D history (or an IKResult), got shape {e.shape}")
    return e


def convergence_order(errors, lo=1e-10, hi=1e-1, floor=1e-13):
    r"""Measure the convergence order from an error history.

    Near a solution :math:`\lVert e_{k+1} \rVert \approx C \lVert e_k \rVert^p`; the order p is
    the slope of log‖e_{k+1}‖ against log‖e_k‖ (least squares), fitted over the asymptotic
    part: the pairs with ‖e_k‖ in [lo, hi] and ‖e_{k+1}‖ in [floor, hi], above round-off
    (≈ 1e-15 here). Newton with α = 1 gives p ≈ 2; damped Newton p ≈ 1 with rate ≈ 1 − α;
    gradient descent p ≈ 1.

    Parameters
    ----------
    errors : IKResult or array_like, shape (k,)
        ``IKResult.errors``. Solve with a small ``tol`` (e.g. 1e-10) so the history reaches
        the window. Newton's quadratic phase is short (a few steps from 1e-1 to round-off);
        widen ``hi`` if it leaves fewer than two pairs.
    lo, hi : float
        The window for ‖e_k‖, 0 < lo < hi.
    floor : float, default 1e-13
        ‖e_{k+1}‖ below this is round-off and not used; 0 < floor <= lo.

    Returns
    -------
    Order

    Raises
    ------
    ValueError
        If fewer than two pairs fall in the window.

    Examples
    --------
    >>> convergence_order([1e-1, 1e-2, 1e-4, 1e-8, 1e-16]).order.round(6)
    np.float64(2.0)
    >>> convergence_order(0.5 ** np.arange(40)).rate.round(6)
    np.float64(0.5)
    """
    e = _errors(errors)
    lo, hi, floor = positive(lo, "lo"), positive(hi, "hi"), positive(floor, "floor")
    if not lo < hi:
        raise ValueError(f"lo must be below hi, got lo = {lo:g}, hi = {hi:g}")
    if not floor <= lo:
        raise ValueError(f"floor must be at most lo, got floor = {floor:g}, lo = {lo:g}")
    a, b = e[:-1], e[1:]
    keep = (a >= lo) & (a <= hi) & (b >= floor) & (b <= hi)
    if keep.sum() < 2:
        raise ValueError(f"errors has {int(keep.sum())} pair(s) (‖e_k‖, ‖e_k+1‖) in the window "
                         f"‖e_k‖ in [{lo:g}, {hi:g}], ‖e_k+1‖ in [{floor:g}, {hi:g}], need at least 2: "
                         "solve with a smaller tol, or widen the window")
    x, y = np.log(a[keep]), np.log(b[keep])
    order = np.polyfit(x, y, 1)[0]
    return Order(order, np.exp(np.mean(y - x)), np.column_stack([a[keep], b[keep]]))


def predicted_rate(arm, result):
    r"""The linear rate the linearisation at the solution predicts.

    Newton: :math:`|1 - \alpha|` (0 means faster than linear: quadratic at α = 1).
    Gradient descent: :math:`\max_i |1 - \alpha \sigma_i^2|` over the singular values of
    :math:`J(q^*)`, the spectral radius of :math:`I - \alpha J J^T`.

    Parameters
    ----------
    arm : Arm
    result : IKResult
        A converged single-start run; q* is its last iterate.

    Returns
    -------
    float

    Examples
    --------
    >>> from planar_arm import PS05_ARM, sheet, ik
    >>> r = ik.gradient_descent(PS05_ARM, [5, 10], sheet.q0(), tol=1e-10)
    >>> round(predicted_rate(PS05_ARM, r), 3), round(float(convergence_order(r).rate), 3)
    (0.639, 0.639)
    """
    r = _single(result)
    if r.method == "newton":
        return abs(1.0 - r.alpha)
    S = pinv.svd(arm.jacobian(r.q, pose=r.pose, check_limits=False)).S
    return float(np.max(np.abs(1.0 - r.alpha * S**2)))


@_styled
def plot_order(results, fig=None, lo=1e-10, hi=1e-1):
    r"""log‖e_{k+1}‖ against log‖e_k‖ for each run, with reference slopes 1 and 2.

    The fitted window [lo, hi] is shaded; each run's legend entry gives its measured order
    and rate (see :func:`convergence_order`).

    Parameters
    ----------
    results : IKResult or sequence of IKResult
    fig : Figure, optional
    lo, hi : float

    Returns
    -------
    fig : Figure
    ax : Axes
    lines : list of Line2D
        One per result.
    """
    results = _results(results)
    if not results:
        raise ValueError("results must hold at least one IKResult")
    fig = _figure(fig)
    ax, ax_legend = fig.subplots(1, 2, width_ratios=[1, 0.8])
    _tidy(ax)
    ax_legend.axis("off")
    floor = 1e-16
    ref = np.geomspace(floor, 1e2, 50)
    ax.plot(ref, ref, color="0.55", ls="--", lw=1.8, label="slope 1 (linear)")
    ax.plot(ref, ref**2, color="0.55", ls=":", lw=2.2, label="slope 2 (quadratic)")
    ax.axvspan(lo, hi, color=_SKY, alpha=0.15, lw=0, label="fitted window")
    lines = []
    markers = ["o", "s", "^", "D", "v"]
    for j, (r, colour) in enumerate(zip(results, _colours(results))):
        e = np.maximum(r.errors, floor)
        try:
            o = convergence_order(r, lo, hi)
            text = f"order {o.order:.2f}" + (f", rate {o.rate:.3f}" if o.order < 1.5 else "")
        except ValueError:
            text = "too few points in the window"
        lines.append(ax.plot(e[:-1], e[1:], marker=markers[j % 5], ms=6, lw=1.5,
                             color=colour, label=f"{plotting.run_title(r)}: {text}")[0])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(floor, 1e2)
    ax.set_ylim(floor, 1e2)
    ax.set_box_aspect(1)                  # equal decades on both axes: slopes look like slopes
    decades = 10.0 ** np.arange(-15, 3, 3)
    ax.xaxis.set_major_locator(ticker.FixedLocator(decades))
    ax.yaxis.set_major_locator(ticker.FixedLocator(decades))
    ax.xaxis.set_minor_locator(ticker.NullLocator())
    ax.yaxis.set_minor_locator(ticker.NullLocator())
    ax.set_xlabel(r"$\Vert e_k \Vert$ (length units)")
    ax.set_ylabel(r"$\Vert e_{k+1} \Vert$ (length units)")
    fig.suptitle(r"Convergence order: the slope of $\log\Vert e_{k+1}\Vert$ against $\log\Vert e_k\Vert$")
    ax_legend.legend(handles=ax.get_legend_handles_labels()[0], loc="center left", frameon=False)
    return fig, ax, lines


# ---- 5. export for slides ----------------------------------------------------------------

_FORMATS = (".png", ".svg")


def _pixel_size(size, name="size"):
    try:
        w, h = size
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be (width, height) in pixels, got {size!r}") from None
    return count(w, f"{name}[0]", 16), count(h, f"{name}[1]", 16)


def _set_pixels(fig, size, width_in):
    """Size `fig` for exactly `size` pixels at dpi size[0]/width_in; returns the dpi."""
    dpi = size[0] / width_in
    # A hair over, so the renderer's int() truncation lands on the exact pixel count.
    fig.set_size_inches((size[0] + 1e-3) / dpi, (size[1] + 1e-3) / dpi)
    return dpi


def _enlarge(fig, min_font=14.0, min_linewidth=2.0):
    """Scale the fonts so the typical one reaches `min_font`, none below it; lines to `min_linewidth`."""
    axes_ticks = [(ax, name, axis) for ax in fig.axes for name, axis in (("x", ax.xaxis), ("y", ax.yaxis))]
    texts = [t for t in fig.findobj(mpl.text.Text) if t.get_text()]
    tick_sizes = [labels[0].get_fontsize() for _, _, axis in axes_ticks
                  if (labels := axis.get_majorticklabels())]
    sizes = [t.get_fontsize() for t in texts]
    if not sizes + tick_sizes:
        return
    scale = max(1.0, min_font / float(np.median(sizes + tick_sizes)))
    for t, size in zip(texts, sizes):
        t.set_fontsize(max(size * scale, min_font))
    for ax, name, axis in axes_ticks:
        labels = axis.get_majorticklabels()
        if labels:        # also the tick labels made later, at draw time
            ax.tick_params(axis=name, labelsize=max(labels[0].get_fontsize() *
                                                    (1 if labels[0] in texts else scale), min_font))
    for line in fig.findobj(Line2D):
        if line.get_linestyle() not in ("None", "none", "", " ") and line.get_linewidth() < min_linewidth:
            line.set_linewidth(min_linewidth)


def export(fig, path, projector=True, size=PROJECTOR_SIZE):
    r"""Save a figure as PNG or SVG (by the suffix of `path`), sized for a projector.

    With ``projector=True`` a copy of the figure is resized to `size` pixels (16:9 full HD by
    default, 12 in wide), its fonts scaled so that the typical one is at least 14 pt
    (≈ 31 px at 1080 p) and none is smaller, and its lines thickened to at least 2 pt; the
    figure itself is left untouched. With ``projector=False`` the figure
    is saved as it is (its own size and dpi).

    Parameters
    ----------
    fig : Figure
    path : str or Path
        Ending in ``.png`` or ``.svg``; parent folders are created.
    projector : bool, default True
    size : (int, int), default (1920, 1080)
        Width and height in pixels (for SVG, the same size at 96 px per inch of the page).

    Returns
    -------
    Path
        The written file.
    """
    if not isinstance(fig, Figure):
        raise ValueError(f"fig must be a matplotlib.figure.Figure, got {type(fig).__name__}")
    path = Path(path)
    if path.suffix.lower() not in _FORMATS:
        raise ValueError(f"path must end in {' or '.join(_FORMATS)}, got {str(path)!r}")
    size = _pixel_size(size)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not projector:
        fig.savefig(path)
        return path
    copy = plotting.StaticBackground.remove_from(pickle.loads(pickle.dumps(fig)))
    FigureCanvasAgg(copy)
    if copy.get_layout_engine() is None:
        copy.set_layout_engine("constrained")
    dpi = _set_pixels(copy, size, width_in=12.0)
    _enlarge(copy)
    copy.savefig(path, dpi=dpi)
    return path


def export_gif(result, arm, path, fps=4, max_frames=40, dpi=100, hold=4):
    r"""Animate IK runs as a GIF for slides: the arm at each iterate beside ‖e_k‖.

    Built from :class:`planar_arm.plotting.IKFigure` in projector mode (one arm panel per
    run, one shared error axes). Long runs are subsampled to at most `max_frames` frames
    (the first and last kept, :func:`planar_arm.plotting.frame_indices`); the last frame
    is held for `hold` extra frames.

    Parameters
    ----------
    result : IKResult or sequence of IKResult
        Single-start runs with history (e.g. Newton and gradient descent from one start).
    arm : Arm
    path : str or Path
        Ending in ``.gif``; parent folders are created.
    fps : float, default 4
    max_frames : int, default 40
    dpi : float, default 100
        Pixels per inch of the projector-mode figure (about 1100 × 540 px for one run at
        100, wider for more), with 17 pt (≈ 24 px) text.
    hold : int, default 4

    Returns
    -------
    Path
    """
    results = _results(result, "result")
    if not results:
        raise ValueError("result must hold at least one IKResult")
    path = Path(path)
    if path.suffix.lower() != ".gif":
        raise ValueError(f"path must end in .gif, got {str(path)!r}")
    fps = positive(fps, "fps")
    max_frames = count(max_frames, "max_frames", 2)
    hold = count(hold, "hold", 0)
    dpi = positive(dpi, "dpi")
    path.parent.mkdir(parents=True, exist_ok=True)
    K = max(r.nit for r in results)
    frames = plotting.frame_indices(K, max_frames, hold)

    ikf = plotting.IKFigure(arm, [plotting.run_title(r) for r in results], projector=True, offscreen=True)
    fig = ikf.figure
    fig.set_dpi(dpi)

    def caption(k):
        # One line per run (one long line overflows the figure); k is in each panel's corner.
        lines = []
        for r in results:
            i = min(k, r.nit)
            a1, a2, l2 = arm.to_degrees(r.qs[i])
            lines.append(f"{ik.METHOD_NAMES.get(r.method, r.method)}: α1 = {a1:.1f}°, α2 = {a2:.1f}°, "
                         f"l2 = {l2:.2f}, ‖e‖ = {r.errors[i]:.2g}".replace("-", "−"))
        return "\n".join(lines)

    title = fig.suptitle(caption(0), fontsize=plotting.PROJECTOR.font)   # laid out with its lines
    for i, r in enumerate(results):
        ikf.set_result(r, i)
    # Lay out once and cache the unchanging parts (axes, ticks, labels): each frame then
    # costs only the moving artists. Frames come from the canvas's own draw, which is what
    # the cache works with (savefig would redraw everything twice).
    plotting.finish(fig, ikf.static)
    images = []
    for k in frames:
        ikf.show(k)
        title.set_text(caption(k))
        fig.canvas.draw()
        rgb = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
        # Fast octree quantisation: Pillow's default median cut costs as much as the drawing.
        images.append(rgb.quantize(colors=255, method=Image.Quantize.FASTOCTREE))
    # As matplotlib's PillowWriter writes them.
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return path
