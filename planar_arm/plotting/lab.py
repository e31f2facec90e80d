r"""The convergence lab's figures: the solution family, basins, step-size sweeps, orders.

The numbers come from :mod:`planar_arm.convergence`; here they are drawn, in the same
style as every other figure (:mod:`~planar_arm.plotting.theme`). The figures a widget
changes return their artists in a small object whose ``update`` / ``show`` change them in
place (:class:`FamilyPlot`, :class:`BasinPlot`). Angles are degrees on every axis.
"""

import reprlib

import matplotlib as mpl
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .. import closed_form, ik, sheet
from .._validate import choice, count, positive
from ..convergence import (BASIN_VIEWS, BRANCHES, LABELS, BasinMap, StepSweep, as_position,
                           convergence_order, family_degrees, runs_with_history)
from .artists import run_title
from .theme import (BLACK, BLUE, BRANCH_COLOURS, GREEN, GREY, LIGHT, ORANGE, PURPLE, SKY, VERMILLION,
                    YELLOW, legend, new_figure, run_colours, style, style_axes, style_colorbar)

__all__ = ["LAB_SIZE", "BASIN_SIZE", "seam_path", "FamilyPlot", "plot_family", "BasinPlot", "plot_basins",
           "plot_sweep", "plot_order"]

#: Width and height in inches of a lab figure (before projector mode's scale).
LAB_SIZE = (9.0, 5.2)
#: ... and of the basin explorer's: one square map with its legend beside it (not compact).
BASIN_SIZE = (7.4, 5.2)
#: A basin map's colour per label (:data:`planar_arm.convergence.LABELS`): all Okabe–Ito, no two
#: alike under deuteranopia or protanopia (grey and purple were; grey also looked like converged).
LABEL_COLOURS = (BLUE, ORANGE, VERMILLION, BLACK, SKY, YELLOW, GREEN)
#: How a step-size sweep shades each kind of failure, and its legend entry.
KIND_SHADES = {"slow": ("#BDBDBD", "too slow for the cap"), "unstable": (VERMILLION, "wanders or diverges"),
               "stuck": (PURPLE, "stuck (limit, stall)")}


def lab_figure(fig, projector=None):
    """`fig` cleared for a new drawing with constrained layout, or a new offscreen lab figure."""
    if fig is None:
        fig = new_figure(LAB_SIZE, projector, offscreen=True)
    elif not isinstance(fig, mpl.figure.Figure):
        raise ValueError(f"fig must be a matplotlib.figure.Figure or None, got {fig!r}")
    fig.clear()
    fig.set_layout_engine("constrained")
    return fig


def title(fig, text, projector=None, **kwargs):
    """The figure's title in the style's size (`kwargs` to ``Figure.suptitle``); returns the Text."""
    return fig.suptitle(text, fontsize=1.15 * style(projector).font, **kwargs)


def on_cylinder(y_deg):
    """Angles in degrees along a path (axis 0) as the angle's cylinder shows them: wrapped to
    (−180°, 180°], but a point on the seam at −180° where its neighbour (the point before it; for the
    first, the one after) is negative. A run that starts at α2 = −180° starts at the bottom edge, where
    its path goes on.

    Examples
    --------
    >>> on_cylinder([-180, -170]), on_cylinder([-180, 170]), on_cylinder([-170, 180])
    (array([-180., -170.]), array([180., 170.]), array([-170., -180.]))
    """
    y = 180.0 - (180.0 - np.asarray(y_deg, float)) % 360.0
    before = np.concatenate([y[1:2], y[:-1]])
    return np.where((y == 180.0) & (before < 0), -180.0, y)


def seam_path(x, y_deg, marks=False):
    """A path (x, angle) drawn on the angle's cylinder (:func:`on_cylinder`), split at the seam.

    Each step goes the short way round (at most 180°), the view of the joint space as a torus.
    NaN entries break the path. With `marks`, also the indices of the given points in it (where
    the seam's crossings are not), for ``Line2D.set_markevery``.

    Examples
    --------
    >>> x, y = seam_path([0, 1], [170, -170])          # a 20° step across ±180°
    >>> y
    array([ 170.,  180.,   nan, -180., -170.])
    """
    points, given, prev = [], [], None
    for xi, yw in zip(np.asarray(x, float), on_cylinder(y_deg)):
        if not (np.isfinite(xi) and np.isfinite(yw)):
            if prev is not None:
                points.append((np.nan, np.nan))
            prev = None
            continue
        if prev is not None:
            px, py = prev
            d = 180.0 - (180.0 - (yw - py)) % 360.0          # the short way, in (−180, 180]
            if not -180.0 <= py + d <= 180.0:
                edge = 180.0 if d > 0 else -180.0
                xc = px + (edge - py) / d * (xi - px)
                points += [(xc, edge), (np.nan, np.nan), (xc, edge - 360.0 * np.sign(d))]
        prev = (xi, yw)
        given.append(len(points))
        points.append(prev)
    xs, ys = np.reshape(points, (-1, 2)).T
    return (xs, ys, given) if marks else (xs, ys)


# ---- the solution family ---------------------------------------------------------------
def point_text(t):
    """The target in a title, with the minus sign of the tick labels: '(−12.7, 22)', not '(-12.7, 22)'."""
    return f"({t[0]:g}, {t[1]:g})".replace("-", "−")


def family_title(t, compact=False):
    solutions = f"K(q) = {point_text(t)}"
    return solutions if compact else f"Solutions of {solutions} in joint space"


class FamilyPlot:
    """The solution family in joint space with iterate paths: see :func:`plot_family`.

    :meth:`update` takes new runs and/or a new target, :meth:`show` marks iterate k; both
    change the artists in place.

    Attributes
    ----------
    fig : Figure
    axes : tuple of Axes
        (α2 against l2, α1 against l2).
    target : ndarray, shape (2,)
    branches : list of list of Line2D
        ``branches[i][b]``: branch b's curve on axes i.
    paths, starts, ends, markers : list of list of Line2D
        ``paths[j][i]``: result j's iterate path on axes i; ``starts``/``ends`` its first/last
        iterate; ``markers`` its iterate k (empty until :meth:`show`).
    title : Text
        The figure's title, which names the target.
    label : Text
        "k = …" at the top right, above the axes (empty until :meth:`show`).
    legend : Legend
    results : list of IKResult
    k : int or None
        The iteration :meth:`show` marks.
    """

    def __init__(self, fig, target, results, l2=None, projector=None):
        s = self.style = style(projector)
        target = as_position(target)
        results = [] if isinstance(results, list) and not results else runs_with_history(results, "results")
        self.fig, self.target, self.l2, self.k, self.results, self.legend = fig, target, l2, None, [], None
        self.axes = tuple(style_axes(ax, projector) for ax in fig.subplots(1, 2, sharex=True))
        self.branches = [self.draw_axes(ax, name, s) for ax, name in zip(self.axes, ("α2", "α1"))]
        self.paths, self.starts, self.ends, self.markers = [], [], [], []
        for j, colour in enumerate(run_colours(results)):
            self.paths.append([ax.plot([], [], color=colour, ls=("-", "--", "-.", ":")[j % 4], marker="o",
                                       ms=0.33 * s.marker, lw=0.4 * s.line)[0] for ax in self.axes])
            self.starts.append([ax.plot([], [], ls="none", marker="s", ms=0.9 * s.marker, mfc="white",
                                        mec=colour, mew=0.5 * s.line)[0] for ax in self.axes])
            self.ends.append([ax.plot([], [], ls="none", marker="*", ms=1.5 * s.marker, mec="white",
                                      color=colour, mew=0.2 * s.line)[0] for ax in self.axes])
            # A ring, so that the end's star shows through it at the last iterate.
            self.markers.append([ax.plot([], [], ls="none", marker="o", ms=1.25 * s.marker, mfc="none",
                                         mec=colour, mew=0.4 * s.line, zorder=5)[0] for ax in self.axes])
        self.title = title(fig, family_title(target, s.compact), projector, x=0.01, ha="left")
        self.label = fig.text(0.99, 0.99, "", ha="right", va="top", fontsize=s.font)
        self.update(results or None, target)
        tight = dict(handlelength=1.5, columnspacing=1.0) if s.compact else {}
        self.legend = legend(fig, self.legend_handles(s), "lower center", projector,
                             ncols=4 if fig.get_figwidth() >= 11 and not s.compact else 3, **tight)

    def draw_axes(self, ax, name, s):
        """The two branch curves (empty) on `ax`, its labels, limits and l2's limits; the curves."""
        lines = [ax.plot([], [], color=colour, lw=1.35 * s.line, alpha=0.45, solid_capstyle="round",
                         label=("" if s.compact else "solutions, ") + f"branch {branch}")[0]
                 for colour, branch in zip(BRANCH_COLOURS, BRANCHES)]
        lo, hi = closed_form.L2_LIMITS
        ax.set(xlabel="l2 (length units)", ylabel=f"{name} (degrees)", ylim=(-192, 192),   # ±180° inside
               xlim=(lo - 0.3, hi + 0.3), xticks=np.arange(lo, hi + 1),
               yticks=np.arange(-180, 181, 90 if s.compact else 45))
        ax.set_title("" if s.compact else f"{name} against l2", fontsize=1.05 * s.font)  # else the y label
        ax.grid(True, alpha=0.3)
        for edge in (lo, hi):
            ax.axvline(edge, color=GREY, ls=":", lw=0.3 * s.line)
        return lines

    def legend_handles(self, s):
        """Branches, runs, start and end (and, unless compact, the l2 limits' lines)."""
        limits = [] if s.compact else [Line2D([], [], color=GREY, ls=":", lw=0.3 * s.line, label="l2 limits")]
        return self.branches[0] + [p[0] for p in self.paths] + [
            Line2D([], [], ls="none", marker="s", ms=0.9 * s.marker, mfc="white", mec="0.3",
                   mew=0.5 * s.line, label="start"),
            Line2D([], [], ls="none", marker="*", ms=1.5 * s.marker, color="0.3",
                   label="end" if s.compact else "where it ended")] + limits

    def check(self, results, t):
        """`results` as a list, each solving t, as many as drawn; raises ValueError otherwise."""
        results = runs_with_history(results, "results")
        for r in results:
            if r.target.shape != (2,) or not np.allclose(r.target, t):
                raise ValueError(f"results must solve the plotted target {t.tolist()}, "
                                 f"got a run to {r.target.tolist()}")
        if len(results) != len(self.paths):
            raise ValueError(f"results must hold {len(self.paths)} results (as at creation), "
                             f"got {len(results)}")
        return results

    def update(self, results=None, target=None):
        """Redraw in place: new iterate paths (as many results as at creation) and/or a new target.

        Parameters
        ----------
        results : IKResult or sequence of IKResult, optional
        target : array_like, shape (2,), optional
        """
        t = self.target if target is None else as_position(target)
        results = None if results is None else self.check(results, t)   # check all, then change
        if target is not None:
            self.target = t
            fam = family_degrees(t, self.l2)
            for lines, angles in zip(self.branches, (fam.a2, fam.a1)):
                for b in range(2):
                    lines[b].set_data(*seam_path(fam.l2, angles[b]))
            self.title.set_text(family_title(t, self.style.compact))
        if results is not None:
            self.results = results
            for j, r in enumerate(results):
                qd = on_cylinder(np.degrees(r.qs[:, :2]))
                for i, col in enumerate((1, 0)):
                    xs, ys, given = seam_path(r.qs[:, 2], qd[:, col], marks=True)
                    # Dots at the iterates, not at the seam's crossings.
                    self.paths[j][i].set(data=(xs, ys), markevery=given, label=run_title(r))
                    self.starts[j][i].set_data(r.qs[:1, 2], qd[:1, col])
                    self.ends[j][i].set_data(r.qs[-1:, 2], qd[-1:, col])
                if self.legend is not None:
                    self.legend.texts[2 + j].set_text(run_title(r))
            if self.k is not None:
                self.show(self.k)
        return self

    @property
    def static(self):
        """What changes only with the runs or the target, not with k (for :func:`~.theme.finish`)."""
        lines = [line for group in (self.branches, self.paths, self.starts, self.ends) for pair in group
                 for line in pair]
        return [self.title, self.legend, *lines]

    def set_results(self, results):
        """New runs, to their own target (:meth:`update` with both); returns self."""
        return self.update(results, target=runs_with_history(results, "results")[0].target)

    def show(self, k):
        """Mark iterate k on every path (clipped to each run's length); returns self."""
        self.k = count(k, "k")
        for r, markers in zip(self.results, self.markers):
            j = int(np.clip(self.k, 0, r.nit))
            qd = on_cylinder(np.degrees(r.qs[:, :2]))[j]
            for marker, col in zip(markers, (1, 0)):
                marker.set_data([r.qs[j, 2]], [qd[col]])
        ended = [f"{run_title(r, short=True)} ended at {r.nit}" for r in self.results if r.nit < self.k]
        self.label.set_text(f"k = {self.k}" + (f" ({', '.join(ended)})" if ended else ""))
        return self


def plot_family(target, results=None, fig=None, l2=None, projector=None):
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
        Drawn into (cleared first); default a new figure of :data:`LAB_SIZE`.
    l2 : array_like, shape (k,), optional
        Where to sample the family; default 201 points over [5, 10].
    projector : bool, optional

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
    t = as_position(target)
    results = [] if results is None else runs_with_history(results, "results")
    return FamilyPlot(lab_figure(fig, projector), t, results, l2, projector)


# ---- basins of attraction ----------------------------------------------------------------
def basin_values(m, by):
    """What a basin panel colours: the label, iterations (masked where not converged) or failures."""
    if by == "nit":
        return np.ma.masked_where(~m.result.success, np.maximum(m.nit, 1))
    if by == "failure":
        return np.where(m.label < 2, -1, m.label)
    return m.label


def basin_colours(by, maps):
    """(cmap, norm) of a basin view."""
    if by == "nit":
        return mpl.colormaps["viridis"].with_extremes(bad=VERMILLION), LogNorm(1, nit_top(maps))
    if by == "failure":                  # values: −1 converged, 2… failures (0 and 1 never occur)
        cmap = ListedColormap([LIGHT] * 3 + list(LABEL_COLOURS[2:]))
        return cmap, BoundaryNorm(np.arange(-1.5, len(LABELS)), cmap.N)
    return ListedColormap(LABEL_COLOURS), BoundaryNorm(np.arange(-0.5, len(LABELS)), len(LABEL_COLOURS))


def nit_top(maps):
    return max(max(int(m.result.nit.max()) for m in maps), 10)


def many(items, kind, name):
    """One `kind` or a non-empty sequence of them, as a list."""
    listed = list(items) if isinstance(items, (list, tuple)) else [items]
    if not listed or not all(isinstance(i, kind) for i in listed):
        raise ValueError(f"{name} must be a {kind.__name__} or a non-empty sequence of them, "
                         f"got {reprlib.repr(items)}")
    return listed


class BasinPlot:
    """Basin maps side by side, one panel each: see :func:`plot_basins`; :meth:`update` swaps maps.

    Attributes
    ----------
    fig : Figure
    axes : list of Axes
    images : list of AxesImage
        One per map; ``images[i].set_data`` takes an (n, n) array.
    solutions : list of Line2D
        The exact solutions at the maps' l2 (stars).
    starts : list of Line2D
        The sheet's start (α1, α2) = (90°, 0°) (squares).
    by : str
    legend : Legend
    title_break : str
        Between a panel's run and its l2 in its title: a new line, or ", ".
    """

    def __init__(self, fig, maps, by, every_label, projector=None):
        s = style(projector)
        self.fig, self.by = fig, by
        fig.get_layout_engine().set(wspace=0.06)       # keep "180" and "−180" of neighbours apart
        self.axes = [style_axes(ax, projector)
                     for ax in np.atleast_1d(fig.subplots(1, len(maps), sharex=True, sharey=True))]
        h = 360.0 / maps[0].a1.size
        extent = (-180 - h / 2, 180 - h / 2, -180 - h / 2, 180 - h / 2)    # each cell centred on its start
        cmap, norm = basin_colours(by, maps)
        self.images, self.solutions, self.starts = [], [], []
        for ax, m in zip(self.axes, maps):
            self.images.append(ax.imshow(basin_values(m, by), origin="lower", extent=extent, cmap=cmap,
                                         norm=norm, interpolation="nearest", aspect="auto"))
            self.solutions.append(ax.plot([], [], ls="none", marker="*", ms=1.65 * s.marker,
                                          color="white", mec="black", mew=0.4 * s.line,
                                          label="exact solutions")[0])     # (at the l2 in the title)
            self.starts.append(ax.plot(*sheet.Q0_DEG[:2], ls="none", marker="s", ms=0.9 * s.marker,
                                       mfc="white", mec="black", mew=0.4 * s.line,
                                       label="the sheet's start")[0])          # (α1, α2) = (90°, 0°)
            # A square box, as the ranges are equal (compact: the shape the room allows).
            ax.set(xlabel="start α1 (degrees)", xticks=np.arange(-180, 181, 90),
                   yticks=np.arange(-180, 181, 90), xlim=extent[:2], ylim=extent[2:],
                   box_aspect=None if s.compact else 1)
        self.axes[0].set_ylabel("start α2 (degrees)")
        handles = self.legend_handles(maps, every_label, projector)
        beside = len(maps) == 1      # a square panel leaves room at the side: the legend goes there
        self.legend = legend(fig, handles, "left center" if beside else "lower center", projector,
                             ncols=1 if beside else min(len(handles), 5))
        # Each panel's title on two lines where a panel is narrow for one: the big text's, or one
        # panel beside its legend.
        self.title_break = "\n" if s.compact or beside else ", "
        where = "," if s.compact else ": where each start (α1, α2) ends,"
        t = maps[0].target
        title(fig, f"Basins of attraction{where} target {point_text(t)}", projector)
        self.update(maps)

    def legend_handles(self, maps, every_label, projector):
        """The legend's entries; with the iteration view, also its colour bar."""
        marks = [self.solutions[0], self.starts[0]]
        if self.by == "nit":
            style_colorbar(self.fig.colorbar(self.images[0], ax=self.axes, shrink=0.85, pad=0.02),
                           "iterations to converge", projector)
            return [Patch(facecolor=VERMILLION, edgecolor="0.3", label="did not converge"), *marks]
        present = set(np.unique(np.concatenate([m.label.ravel() for m in maps])))
        shown = [i for i in range(len(LABELS)) if i in present or i < 2 or every_label]
        handles = []
        if self.by == "failure":
            handles = [Patch(facecolor=LIGHT, edgecolor="0.3", label="converged")]
            shown = [i for i in shown if i >= 2]
        return handles + [Patch(facecolor=LABEL_COLOURS[i], edgecolor="0.3", label=LABELS[i])
                          for i in shown] + marks

    def update(self, maps):
        """Show new maps (same count and grid size as at creation) in place; returns self.

        Each panel shows its map, the exact solutions at its l2 (stars) and its run in the title.
        """
        maps = many(maps, BasinMap, "maps")
        if len(maps) != len(self.images):
            raise ValueError(f"maps must hold {len(self.images)} maps (as at creation), got {len(maps)}")
        for ax, im, sol, m in zip(self.axes, self.images, self.solutions, maps):
            im.set_data(basin_values(m, self.by))
            fam = family_degrees(m.target, [m.l2])
            sol.set_data(fam.a1[:, 0], fam.a2[:, 0])
            ax.title.set_text(f"{run_title(m.result)}{self.title_break}start l2 = {m.l2:.3g}")
        if self.by == "nit":     # the colour scale follows the new maps: one norm, the panels' and the bar's
            self.images[0].norm.vmax = nit_top(maps)
        return self


def plot_basins(maps, by="branch", fig=None, legend="present", projector=None):
    r"""Colour each start of basin maps by the branch it reached, its iteration count, or its failure.

    Stars mark the exact solutions at each map's l2, a square the sheet's start (90°, 0°).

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
    projector : bool, optional

    Returns
    -------
    BasinPlot

    Examples
    --------
    >>> from planar_arm import PS05_ARM, convergence
    >>> p = plot_basins(convergence.basin_map(PS05_ARM, [5, 10], n=10), by="nit")
    >>> p.images[0].get_array().shape
    (10, 10)
    """
    maps = many(maps, BasinMap, "maps")
    choice(by, "by", BASIN_VIEWS)
    choice(legend, "legend", ("present", "all"))
    return BasinPlot(lab_figure(fig, projector), maps, by, legend == "all", projector)


# ---- step-size sweep ---------------------------------------------------------------------
def draw_sweep(ax, sweep, s):
    """One sweep on `ax`: failures shaded, converged runs by branch, the bounds."""
    a = sweep.alphas
    edges = np.sqrt(a[:-1] * a[1:])                 # each α's cell: between geometric midpoints
    lo_edges, hi_edges = np.concatenate([[a[0] / 1.1], edges]), np.concatenate([edges, [a[-1] * 1.1]])
    for kind, (colour, _) in KIND_SHADES.items():
        for i in np.nonzero(sweep.kind == kind)[0]:
            ax.axvspan(lo_edges[i], hi_edges[i], color=colour, alpha=0.35, lw=0)
    cap, conv = max(r.nit for r in sweep.results), sweep.converged
    for b in range(2):
        sel = sweep.branch == b
        ax.plot(a[sel], sweep.nit[sel], ls="none", marker="o", ms=0.67 * s.marker, color=BRANCH_COLOURS[b],
                mec="white", mew=0.1 * s.line, zorder=3)                  # above the bounds' lines
    ax.plot(a[conv], sweep.nit[conv], color="0.4", lw=0.25 * s.line, zorder=1)
    ax.plot(a[~conv], np.full((~conv).sum(), cap), ls="none", marker="x", ms=0.75 * s.marker,
            mew=0.5 * s.line, color="0.2")
    if sweep.method == "gradient":
        ax.axvline(sweep.bound_start, color="black", ls="--", lw=0.4 * s.line)
        ax.axvline(sweep.bound_solution, color="black", ls="-.", lw=0.4 * s.line)
    else:
        ax.axvline(2.0, color="black", ls=(0, (1, 1)), lw=0.5 * s.line)
    ax.set(xscale="log", yscale="log", xlim=(lo_edges[0], hi_edges[-1]), ylim=(None, cap * 1.6),
           xlabel="step size α", title=ik.METHOD_NAMES[sweep.method])
    ax.grid(True, alpha=0.3)


def sweep_handles(sweeps, s):
    """The sweeps' legend: the branches, not converged, the kinds of failure that occur, the bounds drawn."""
    handles = [Line2D([], [], ls="none", marker="o", ms=0.67 * s.marker, color=BRANCH_COLOURS[b],
                      label=f"converged to {BRANCHES[b]}") for b in range(2)]
    handles.append(Line2D([], [], ls="none", marker="x", ms=0.75 * s.marker, mew=0.5 * s.line, color="0.2",
                          label="not converged"))
    handles += [Patch(color=KIND_SHADES[k][0], alpha=0.35, label=KIND_SHADES[k][1])
                for k in KIND_SHADES if any(k in sw.kind for sw in sweeps)]
    if any(sw.method == "gradient" for sw in sweeps):
        handles += [Line2D([], [], color="black", ls=ls, lw=0.4 * s.line,
                           label=f"bound 2/σ$_\\max^2$, {where}")
                    for ls, where in (("--", "start"), ("-.", "solution"))]
    if any(sw.method == "newton" for sw in sweeps):
        handles.append(Line2D([], [], color="black", ls=(0, (1, 1)), lw=0.5 * s.line,
                              label="Newton's bound α = 2"))
    return handles


def plot_sweep(sweeps, fig=None, projector=None):
    r"""Iterations to converge against α (log axes), one panel per sweep, failures shaded.

    Converged runs are dots coloured by the branch they reached; α where the run did not
    converge is shaded (grey: too slow for the cap, vermillion: unstable). Vertical lines mark
    the local bound at the start and at the solution.

    Parameters
    ----------
    sweeps : StepSweep or sequence of StepSweep
    fig : Figure, optional
    projector : bool, optional

    Returns
    -------
    fig : Figure
    axes : list of Axes

    Examples
    --------
    >>> from planar_arm import PS05_ARM, convergence, sheet
    >>> s = convergence.step_sweep(PS05_ARM, [5, 10], sheet.q0(), alphas=[0.001, 0.01, 0.05])
    >>> fig, axes = plot_sweep(s)
    >>> axes[0].get_xscale()
    'log'
    """
    sweeps, s = many(sweeps, StepSweep, "sweeps"), style(projector)
    fig = lab_figure(fig, projector)
    axes = list(np.atleast_1d(fig.subplots(1, len(sweeps), sharey=True)))
    for ax, sweep in zip(axes, sweeps):
        draw_sweep(ax, sweep, s)
        style_axes(ax, projector)
    axes[0].set_ylabel("iterations to converge")
    legend(fig, sweep_handles(sweeps, s), "lower center", projector, ncols=4)
    title(fig, "Iterations to converge against the step size α", projector)
    return fig, axes


# ---- convergence order -------------------------------------------------------------------
def order_label(r, lo, hi):
    """A run's legend entry: its name and its measured order (and rate, when linear)."""
    try:
        o = convergence_order(r, lo, hi)
        text = f"order {o.order:.2f}" + (f", rate {o.rate:.3f}" if o.order < 1.5 else "")
    except ValueError:
        text = "too few points in the window"
    return f"{run_title(r)}: {text}"


def plot_order(results, fig=None, lo=1e-10, hi=1e-1, projector=None):
    r"""log‖e_{k+1}‖ against log‖e_k‖ for each run, with reference slopes 1 and 2.

    The fitted window [lo, hi] is shaded; each run's legend entry gives its measured order
    and rate (see :func:`planar_arm.convergence.convergence_order`).

    Parameters
    ----------
    results : IKResult or sequence of IKResult
    fig : Figure, optional
    lo, hi : float
    projector : bool, optional

    Returns
    -------
    fig : Figure
    ax : Axes
    lines : list of Line2D
        One per result.
    """
    results, s = runs_with_history(results, "results"), style(projector)
    lo, hi = positive(lo, "lo"), positive(hi, "hi")
    fig = lab_figure(fig, projector)
    ax, ax_legend = fig.subplots(1, 2, width_ratios=[1, 0.8])
    ax_legend.axis("off")
    floor, decades = 1e-16, 10.0 ** np.arange(-15, 3, 3)
    ref = np.geomspace(floor, 1e2, 50)
    ax.plot(ref, ref, color="0.55", ls="--", lw=0.35 * s.line, label="slope 1 (linear)")
    ax.plot(ref, ref**2, color="0.55", ls=":", lw=0.4 * s.line, label="slope 2 (quadratic)")
    ax.axvspan(lo, hi, color=SKY, alpha=0.15, lw=0, label="fitted window")
    lines = []
    for j, (r, colour) in enumerate(zip(results, run_colours(results))):
        e = np.maximum(r.errors, floor)
        # hollow markers of their own shape, lines of their own dashes: runs of similar rates lie on top
        # of each other (Newton at α = 0.5, rate 0.5, and gradient descent at 0.634), and both still show
        lines.append(ax.plot(e[:-1], e[1:], marker="os^Dv"[j % 5], ms=0.6 * s.marker, lw=0.3 * s.line,
                             ls=("-", "--", "-.", ":")[j % 4], mfc="none", mew=0.3 * s.line, color=colour,
                             label=order_label(r, lo, hi))[0])
    # A square box: equal decades on both axes, so that slopes look like slopes.
    ax.set(xscale="log", yscale="log", xlim=(floor, 1e2), ylim=(floor, 1e2), box_aspect=1,
           xlabel=r"$\Vert e_k \Vert$ (length units)", ylabel=r"$\Vert e_{k+1} \Vert$ (length units)")
    ax.grid(True, alpha=0.3)
    style_axes(ax, projector).set(xticks=decades, yticks=decades)    # every third decade
    title(fig, r"Convergence order: the slope of $\log\Vert e_{k+1}\Vert$ against $\log\Vert e_k\Vert$",
          projector)
    ax_legend.legend(handles=ax.get_legend_handles_labels()[0], loc="center left", frameon=False,
                     fontsize=s.small)
    fig.draw_without_rendering()    # constrained layout fits a fixed box aspect only on its second pass
    return fig, ax, lines
