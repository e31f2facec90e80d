r"""Drawings of the arm, the solver's iterates and the Jacobian that update in place.

Every drawing is a small class that creates its matplotlib artists once, on any Axes,
and changes them with ``set_data`` / ``set_offsets`` in ``update``; nothing here
rebuilds a figure.

* :class:`ArmArtist` — links, joints, the prismatic joint with its travel, the
  end-effector and its orientation, optionally the frames F0…Fm;
* :class:`WorkspaceArtist`, :class:`TargetArtist` — the disc of radius ``arm.reach``, the target t;
* :class:`IterateArtist` — ghosts of the earlier iterates and the end-effector path;
* :class:`ErrorCurve` — :math:`\lVert t - K(q_k) \rVert` per iteration on a log axis;
* :class:`VelocityArtist` — the columns of J as velocity arrows and the manipulability ellipse;
* :class:`IKFigure` — all of the above for one or more IK runs, shown at iteration k.
"""

import numpy as np
from matplotlib import patheffects, ticker
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba_array
from matplotlib.lines import Line2D
from matplotlib.patches import Circle
from matplotlib.transforms import Bbox, TransformedBbox

from .. import ik, pinv
from .._validate import as_finite, count, positive, texts
from ..arm import as_arm
from ..convergence import runs_with_history
from .theme import (ARROWS, BLACK, BLUE, CURVES, CYLINDER, FRAME_X, FRAME_Y, GHOST, GRID, GRIPPER, JOINT_FACE,
                    LINK, PURPLE, ROD, TARGET, TRAVEL, legend, new_figure, nice_ticks, run_colours, style,
                    style_axes)

__all__ = ["arm_axes", "segments", "ArmArtist", "WorkspaceArtist", "TargetArtist", "IterateArtist",
           "ErrorCurve", "VelocityArtist", "IKFigure", "run_title"]


def arm_axes(ax, arm, title=None, projector=None):
    """Prepare `ax` for drawing `arm`: equal aspect, limits just beyond the reach, a light grid."""
    s = style(projector)
    r = 1.15 * as_arm(arm).reach
    ax.set(xlim=(-r, r), ylim=(-r, r), aspect="equal", adjustable="box", xlabel="x", ylabel="y")
    ax.grid(True, color=GRID, linewidth=0.2 * s.line)
    ax.set_axisbelow(True)
    if title:
        ax.set_title(title)
    style_axes(ax, projector)
    # As many ticks as the panel has room for ("auto": −20, 0, 20 in the race's panels at 70 % of their
    # width, where every 10 ran together); compact: big numbers, at most four ticks.
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(nice_ticks(3 if s.compact else "auto"))


def segments(pairs):
    """[(p, q), ...] -> (x, y) for one Line2D, segments separated by NaN."""
    pts = np.reshape([(p, q, (np.nan, np.nan)) for p, q in pairs], (-1, 2))
    return pts[:, 0], pts[:, 1]


# ---- the arm -------------------------------------------------------------------------
class ArmArtist:
    r"""The arm at q: links, joints, the prismatic joint's travel, the gripper, optionally the frames.

    A fixed link is a dark bar. A prismatic joint is a sleeve of its lower-limit length, a
    rod out to the current length, and a pale band with end caps marking its travel
    [lower, upper], so one sees where l2 sits in [5, 10]. Revolute joints are white
    circles, the base a triangle; the gripper opens along the end-effector's heading θ.
    Frames :math:`F_k = A_1\cdots A_k` (from :meth:`Arm.frames`) are small red (x) /
    green (y) axis pairs.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    arm : Arm
    q : array_like, shape (n,), optional
        Initial joint vector (radians, lengths); default zero angles, lengths at their lower limits.
    frames : bool
        Draw the frames F0…Fm.
    color : str, optional
        Colour of the fixed links (ghost arms use grey).
    alpha : float
        Opacity of everything.
    projector : bool, optional

    Attributes
    ----------
    links, sleeves, rods, travel, joints, base, end, gripper : Line2D
    frame_x, frame_y : LineCollection
    frame_labels : list of Text
    q : ndarray, shape (n,)
        The joint vector drawn.
    """

    def __init__(self, ax, arm, q=None, frames=False, color=LINK, alpha=1.0, projector=None):
        s = self.style = style(projector)
        self.ax, self.arm = ax, as_arm(arm)
        self._size = 0.06 * arm.reach
        lw, ms = s.line, s.marker

        def line(z, *fmt, **kw):          # stacked from zorder 4 up: the travel at the bottom
            return ax.plot([], [], *fmt, zorder=4 + z, alpha=alpha, **kw)[0]

        self.travel = line(0, color=TRAVEL, lw=1.4 * lw, solid_capstyle="butt")
        self.sleeves = line(0.1, color=CYLINDER, lw=1.9 * lw, solid_capstyle="butt")
        self.links = line(0.2, color=color, lw=lw, solid_capstyle="round")
        self.rods = line(0.3, color=ROD, lw=0.7 * lw, solid_capstyle="round")
        self.base = line(0.4, "^", color=color, ms=1.5 * ms)
        self.joints = line(0.5, "o", mfc=JOINT_FACE, mec=color, mew=0.5 * lw, ms=ms, ls="none")
        self.gripper = line(0.6, color=GRIPPER, lw=0.7 * lw, solid_joinstyle="miter")
        self.end = line(0.7, "o", color=GRIPPER, ms=0.6 * ms)
        self.frame_x = LineCollection([], colors=FRAME_X, linewidths=0.45 * lw, zorder=4.8)
        self.frame_y = LineCollection([], colors=FRAME_Y, linewidths=0.45 * lw, zorder=4.8)
        ax.add_collection(self.frame_x, autolim=False)
        ax.add_collection(self.frame_y, autolim=False)
        self.frame_labels = [ax.text(0, 0, "", fontsize=0.8 * s.font, color="#444444",
                                     ha="center", va="center", zorder=4.9, clip_on=True)
                             for _ in range(len(arm.elements) + 1)]
        self.show_frames = bool(frames)
        self.update(arm.clip(np.zeros(arm.n)) if q is None else q)

    @property
    def show_frames(self):
        """Whether the frames F0…Fm are drawn."""
        return self._show_frames

    @show_frames.setter
    def show_frames(self, on):
        self._show_frames = bool(on)
        for a in (self.frame_x, self.frame_y, *self.frame_labels):
            a.set_visible(self._show_frames)
        if self._show_frames and hasattr(self, "q"):
            self.update(self.q)

    @property
    def end_point(self):
        """The drawn end-effector position, shape (2,)."""
        return np.asarray(self.end.get_xydata()[0], float)

    def update(self, q):
        """Draw the arm at `q` (radians and lengths, shape (n,)); returns self."""
        q = self.arm.check(q, check_limits=False)
        F = self.arm.frames(q, check_limits=False)
        P, X, Y = F[:, :2, 2], F[:, :2, 0], F[:, :2, 1]
        links, sleeves, rods, travel, joints = [], [], [], [], []
        for i, e in enumerate(self.arm.elements):
            if e.kind == "link":
                links.append((P[i], P[i + 1]))
            elif e.kind == "revolute":
                joints.append(P[i])
            else:
                lo, hi = e.limits
                c = 0.5 * self._size * Y[i]
                a, b = P[i] + lo * X[i], P[i] + hi * X[i]
                sleeves.append((P[i], a))
                rods.append((P[i], P[i + 1]))
                travel += [(a, b), (a - c, a + c), (b - c, b + c)]
        for line, pairs in ((self.links, links), (self.sleeves, sleeves), (self.rods, rods),
                            (self.travel, travel)):
            line.set_data(*segments(pairs))
        self.joints.set_data(*np.reshape(joints, (-1, 2)).T)
        self.base.set_data([P[0, 0]], [P[0, 1]])
        e, x, y, g = P[-1], X[-1], Y[-1], self._size
        jaw = np.array([e + g * (x + 0.5 * y), e + 0.5 * g * y, e - 0.5 * g * y, e + g * (x - 0.5 * y)])
        self.gripper.set_data(jaw[:, 0], jaw[:, 1])
        self.end.set_data([e[0]], [e[1]])
        if self._show_frames:
            self._update_frames(P, X, Y)
        self.q = q
        return self

    def _update_frames(self, P, X, Y):
        f = 2.5 * self._size        # 0.15 of the reach: long enough to see beside the links
        self.frame_x.set_segments(np.stack([P, P + f * X], axis=1))
        self.frame_y.set_segments(np.stack([P, P + f * Y], axis=1))
        # Frames at one origin share one label: "F2 = F3" where they coincide, "F0, F1" where
        # only their origins do. It goes away from the arm there, its text running outward.
        origin, spot = np.round(P, 6), np.round(np.hstack([P, X]), 6)
        for k, text in enumerate(self.frame_labels):
            here = np.flatnonzero(np.all(origin == origin[k], axis=1))
            if here[0] != k:                             # labelled with the first frame here
                text.set_text("")
                continue
            same = {}                                    # the frames here, grouped by their axes
            for j in here:
                same.setdefault(tuple(spot[j]), []).append(f"F{j}")
            text.set_text(", ".join(" = ".join(names) for names in same.values()))
            away = self._away_from_arm(origin, here, Y[here[-1]])
            text.set_position(P[k] + 0.9 * f * away)
            text.set_horizontalalignment("left" if away[0] > 0.3 else "right" if away[0] < -0.3 else "center")
            text.set_verticalalignment("bottom" if away[1] > 0.3 else "top" if away[1] < -0.3 else "center")

    @staticmethod
    def _away_from_arm(origin, here, y):
        """A unit vector pointing away from the arm parts that meet at the frames `here` (their
        shared origin): the link or base before, the link after. Where they run straight
        through, or at the tip, −y of the last frame there."""
        p = origin[here[0]]
        before = origin[: here[0]][np.any(origin[: here[0]] != p, axis=1)]
        after = origin[here[-1] + 1:][np.any(origin[here[-1] + 1:] != p, axis=1)]
        towards = [before[-1] if len(before) else p - (0.0, 1.0)] + list(after[:1])   # the base is below
        if len(towards) == 1:                  # the tip: beside the rod, not on its travel beyond
            return -y
        d = -sum((t - p) / np.hypot(*(t - p)) for t in towards)
        return d / np.hypot(*d) if np.hypot(*d) > 0.3 else -y


class WorkspaceArtist:
    """The reachable workspace: the disc of radius ``arm.reach`` around the base.

    Attributes
    ----------
    disc : matplotlib.patches.Circle
    """

    def __init__(self, ax, arm, projector=None):
        s = style(projector)
        self.disc = Circle((0, 0), as_arm(arm).reach, facecolor="#eef2f7", edgecolor="#9aa8bb",
                           linestyle="--", linewidth=0.3 * s.line, zorder=0)
        ax.add_patch(self.disc)


class TargetArtist:
    """The target t = (x, y), or a pose (x, y, θ) drawn with its heading: a line in the star's
    colours, yellow outlined in black (no run's colour), 0.225 of the reach long.

    Attributes
    ----------
    marker, heading : Line2D
    """

    def __init__(self, ax, target=None, reach=20.0, projector=None):
        s = style(projector)
        self._size = 0.09 * positive(reach, "reach")
        self.marker = ax.plot([], [], "*", color=TARGET, ms=1.6 * s.marker, mec=BLACK,
                              mew=0.25 * s.line, zorder=8)[0]
        outline = [patheffects.Stroke(linewidth=0.7 * s.line, foreground=BLACK), patheffects.Normal()]
        self.heading = ax.plot([], [], color=TARGET, lw=0.4 * s.line, solid_capstyle="butt", zorder=7.9,
                               path_effects=outline)[0]
        # Both are clipped to the axes' box grown by a tenth, so that a target at its edge (the target
        # sliders' ends) is drawn whole, and kept out of the layout, as lines clipped to the axes' own
        # box are: constrained layout would make room for them, and a target outside the limits (04's
        # zoom) collapsed the axes.
        near = TransformedBbox(Bbox([[-0.1, -0.1], [1.1, 1.1]]), ax.transAxes)
        for line in (self.marker, self.heading):
            line.set(clip_box=near, in_layout=False)
        if target is not None:
            self.update(target)

    def update(self, target):
        """Move the target; `target` has shape (2,) or (3,) (θ in radians). Returns self."""
        t = as_finite(target, "target")
        if t.shape not in ((2,), (3,)):
            raise ValueError(f"target must have shape (2,) or (3,), got {t.shape}")
        self.marker.set_data([t[0]], [t[1]])
        if t.size == 3:
            tip = t[:2] + 2.5 * self._size * np.array([np.cos(t[2]), np.sin(t[2])])
            self.heading.set_data([t[0], tip[0]], [t[1], tip[1]])
        else:
            self.heading.set_data([], [])
        return self


# ---- iterates ------------------------------------------------------------------------
class IterateArtist:
    r"""The history of an IK run at iteration k: faint ghost arms of earlier iterates and the path.

    ``path`` holds every end-effector position :math:`K(q_0)…K(q_n)` (n + 1 points,
    faint); ``trail`` the part travelled up to k, one dot per iterate.

    Parameters
    ----------
    ax : Axes
    arm : Arm
    ghosts : int
        At most this many ghost arms, spread evenly over 0…k−1.
    color : str
        Colour of the path.

    Attributes
    ----------
    path, trail : Line2D
    ghost_lines : LineCollection
    """

    def __init__(self, ax, arm, ghosts=8, color=BLUE, projector=None):
        s = style(projector)
        self.arm, self.ghosts = as_arm(arm), count(ghosts, "ghosts")
        self.ghost_lines = LineCollection([], linewidths=0.5 * s.line, zorder=2, capstyle="round")
        ax.add_collection(self.ghost_lines, autolim=False)
        self.path = ax.plot([], [], "-", color=color, lw=0.3 * s.line, alpha=0.35, zorder=3)[0]
        self.trail = ax.plot([], [], ".-", color=color, lw=0.45 * s.line, ms=0.55 * s.marker,
                             zorder=3.5)[0]
        self._points = self._xy = None

    def set_color(self, color):
        """Draw the path and the trail in `color`."""
        self.path.set_color(color)
        self.trail.set_color(color)

    def set_result(self, result):
        """Take the history of `result` (an :class:`~planar_arm.ik.IKResult`); returns self."""
        result = runs_with_history(result, "result", single=True)[0]
        self._points = self.arm.points(result.qs, check_limits=False)  # (n + 1, m + 1, 2)
        self._xy = result.positions[:, :2]
        self.path.set_data(self._xy[:, 0], self._xy[:, 1])
        return self

    def update(self, k):
        """Show iterates 0…k (k clipped to the run's length); returns self."""
        k = min(count(k, "k"), len(self._xy) - 1)
        self.trail.set_data(self._xy[: k + 1, 0], self._xy[: k + 1, 1])
        idx = np.unique(np.round(np.linspace(0, k - 1, min(k, self.ghosts))).astype(int)) if k else []
        self.ghost_lines.set_segments(list(self._points[idx]))
        rgba = to_rgba_array(GHOST).repeat(len(idx), 0)
        rgba[:, 3] = np.linspace(0.12, 0.45, len(idx))
        self.ghost_lines.set_color(rgba)
        return self


class ErrorCurve:
    r"""The error :math:`\lVert t - K(q_k) \rVert` against k on a log axis, for one or more runs.

    A dot and a vertical cursor mark the current iteration; a dotted line the tolerance.
    With several runs a legend under the figure names them (inside the axes, wherever it sat,
    some run's curve would pass under it).

    Parameters
    ----------
    ax : Axes
    labels : sequence of str, optional
        One label per run (a legend is drawn when there are several).
    colors : sequence of str, optional

    Attributes
    ----------
    lines, markers : list of Line2D
    cursor, tol_line : Line2D
    tol_label : Text
        "tol" above the tolerance's line.
    legend : Legend or None
        With several runs.
    """

    def __init__(self, ax, labels=(None,), colors=CURVES, projector=None):
        s = style(projector)
        self.ax, labels = ax, texts(labels, "labels")
        ax.set_yscale("log")
        ax.set(xlim=(0, 1), ylim=(1e-7, 1e2), xlabel="iteration k", title="error ‖t − K(q$_k$)‖")
        ax.grid(True, which="major", color=GRID, linewidth=0.2 * s.line)
        self.tol_line = ax.axhline(1e-6, color="#888888", ls=":", lw=0.4 * s.line)
        self.tol_label = ax.text(0.045, 1e-6, "tol", transform=ax.get_yaxis_transform(), ha="left",
                                 va="bottom", fontsize=s.small, color="#666666")   # right of k = 0
        self.cursor = ax.axvline(0, color="#888888", lw=0.3 * s.line)
        self.lines, self.markers = [], []
        for label, color in zip(labels, colors):
            self.lines.append(ax.plot([], [], color=color, lw=0.6 * s.line, label=label)[0])
            self.markers.append(ax.plot([], [], "o", color=color, ms=0.9 * s.marker)[0])
        self.legend = (legend(ax.figure, self.lines, "lower center", projector, ncols=len(self.lines))
                       if len(self.lines) > 1 else None)
        style_axes(ax, projector)
        self._errors = [None] * len(self.lines)
        self._limits = (0.0, 0.0)  # x max, y max
        self._most_ticks = 4 if s.compact else 6   # compact: large numbers in narrow panels

    def set_color(self, i, color):
        """Draw curve `i` (its line, its dot and its legend entry) in `color`."""
        self.lines[i].set_color(color)
        self.markers[i].set_color(color)
        if self.legend:
            self.legend.legend_handles[i].set_color(color)

    def set_result(self, result, i=0):
        """Plot the errors of `result` as curve `i` and rescale; returns self."""
        result = runs_with_history(result, "result", single=True)[0]
        i = count(i, "i", 0, len(self.lines) - 1)
        e = np.asarray(result.errors, float)
        self._errors[i] = e
        self.lines[i].set_data(np.arange(len(e)), e)
        self.tol_line.set_ydata([result.tol, result.tol])
        self.tol_label.set_y(result.tol)
        every = np.concatenate([x for x in self._errors if x is not None] + [[result.tol]])
        every = every[np.isfinite(every)]
        n = max(1, max(len(x) - 1 for x in self._errors if x is not None))
        # Round limits that change rarely, so the cached axes stay valid: 1, 2, 5 × 10^k
        # iterations, kept while the data fill more than a quarter of them; whole decades.
        xmax, top = self._limits
        if not xmax / 4 <= n <= xmax:
            nice = 10.0 ** np.floor(np.log10(n)) * np.array([1, 2, 5, 10])
            xmax = nice[np.argmax(nice >= n)]
            # No tick at the right end: its number (2000, once the cap is raised) would stick out
            # of the figure, whose layout was made for shorter ones and is not redone. Up to 10 it
            # is short, and the only number a run of 1 or 5 steps has besides 0.
            ticks = nice_ticks(self._most_ticks, integer=True).tick_values(0, xmax)
            self.ax.xaxis.set_major_locator(ticker.FixedLocator(ticks[(ticks < xmax) | (xmax <= 10)]))
        low, top = self._log_axis(every, result.tol, top)
        self._limits = xmax, top
        self.ax.set_xlim(-0.03 * xmax, 1.04 * xmax)      # room for the dot at n = xmax
        self.ax.set_ylim(10.0 ** low, top)
        return self

    def _log_axis(self, errors, tol, top):
        """The y axis for `errors` (finite, tol among them): sets its ticks, every few decades
        through tol's own, and returns its bottom decade and its top.

        The bottom is the decade below tol/20, or the round-off floor 1e-16 where an error lies
        lower (a quadratic tail drops fast): two levels, not one per run. The top stays while
        the errors fit under it and reach within two decades of it.
        """
        low = np.floor(np.log10(tol / 20))
        if errors[errors > 0].min() < 2 * 10.0 ** low:
            low = -16.0
        if not top / 100 <= errors.max() <= top:
            top = 10.0 ** np.ceil(np.log10(errors.max() * 2))
        stride, tol_decade = np.ceil((np.log10(top) - low) / 6), np.floor(np.log10(tol))
        first = tol_decade - stride * np.floor((tol_decade - low) / stride)
        ticks = 10.0 ** np.arange(first, np.log10(top) + 0.5, stride)
        self.ax.yaxis.set_major_locator(ticker.FixedLocator(ticks))
        return low, top

    def update(self, k):
        """Mark iteration k on every curve (each clipped to its run's length); returns self."""
        k = count(k, "k")
        self.cursor.set_xdata([k, k])
        for e, marker in zip(self._errors, self.markers):
            if e is not None:
                j = int(np.clip(k, 0, len(e) - 1))
                marker.set_data([j], [e[j]])
        return self


# ---- the Jacobian --------------------------------------------------------------------
class VelocityArtist:
    r"""The columns of J as velocity arrows at the end-effector, and the manipulability ellipse.

    Column i of :math:`J(q)` is the end-effector velocity per unit of joint i. The arrow of a
    revolute joint is :math:`s\,J_{:,i}`, the displacement for a turn of s rad; that of a
    prismatic joint is its column times half the joint's travel (2.5 for l2 ∈ [5, 10]), the
    displacement as it slides from the middle of its range to a limit: at s length units (a
    unit vector times s) it would be too short to see. The legend gives each arrow's factor.
    The ellipse is :math:`\{s\,J\,\Delta q : \lVert\Delta q\rVert \le 1\}`, with semi-axes
    :math:`s\,\sigma_1, s\,\sigma_2` along the columns of U (from :func:`planar_arm.pinv.svd`).

    Parameters
    ----------
    ax : Axes
    arm : Arm
    scale : float
        s above.

    Attributes
    ----------
    gains : ndarray, shape (n,)
        Each arrow's factor: s, or half a prismatic joint's travel.
    arrows : matplotlib.quiver.Quiver
    legend : Legend
        Names the arrows, under the axes (static: pass it to :func:`finish`).
    ellipse, axes_lines : Line2D
    J : ndarray, shape (2, n)
        The Jacobian drawn.
    svd : planar_arm.pinv.SVD
    """

    def __init__(self, ax, arm, q=None, scale=0.5, projector=None):
        s = style(projector)
        self.arm, self.scale = as_arm(arm), positive(scale, "scale")
        n = arm.n
        self.gains = np.where(arm.revolute_mask, self.scale, (arm.limits[:, 1] - arm.limits[:, 0]) / 2)
        colors = [ARROWS[i % len(ARROWS)] for i in range(n)]
        self.arrows = ax.quiver(np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), color=colors,
                                angles="xy", scale_units="xy", scale=1, width=0.002 * s.line, zorder=9)
        self.ellipse = ax.plot([], [], color=PURPLE, lw=0.5 * s.line, zorder=8.5)[0]
        handles = [Line2D([], [], color=c, lw=0.8 * s.line, label=f"∂K/∂{j.label} × {g:g}")
                   for j, c, g in zip(arm.joints, colors, self.gains)]
        handles.append(Line2D([], [], color=PURPLE, lw=0.5 * s.line, label=f"{self.scale:g} J Δq, ‖Δq‖ ≤ 1"))
        # Below the axes: inside, wherever it sat, some pose would put the arm or the ellipse under it.
        self.legend = legend(ax.figure, handles, "lower center", projector, ncols=2 if s.compact else 4,
                             handlelength=1.2, columnspacing=1.0)
        self.axes_lines = ax.plot([], [], color=PURPLE, lw=0.3 * s.line, ls="--", zorder=8.5)[0]
        phi = np.linspace(0, 2 * np.pi, 73)
        self._circle = np.stack([np.cos(phi), np.sin(phi)])
        if q is not None:
            self.update(q)

    def update(self, q):
        """Draw J(q) at K(q); returns self."""
        p, J = self.arm.kinematics(q, check_limits=False)
        self.J, self.svd = J, pinv.svd(J)
        self.arrows.set_offsets(np.repeat(p[None], self.arm.n, 0))
        self.arrows.set_UVC(*(J * self.gains))
        US = self.svd.U * self.svd.S[None, :]  # semi-axes σ_i u_i as columns
        ring = p[:, None] + self.scale * US @ self._circle
        self.ellipse.set_data(ring[0], ring[1])
        self.axes_lines.set_data(*segments([(p - self.scale * u, p + self.scale * u) for u in US.T]))
        return self


# ---- IK runs, composed --------------------------------------------------------------
def run_title(result, short=False):
    """A run's name in titles and legends: method and step size, e.g. 'Newton, α = 0.1', or
    the method alone if `short` ('gradient descent': the projector race, whose step sizes are
    on its sliders, above)."""
    if not isinstance(result, ik.IKResult):
        raise ValueError(f"result must be an IKResult, got {type(result).__name__}")
    name = ik.METHOD_NAMES.get(result.method, result.method)
    return name if short else f"{name}, α = {result.alpha:.3g}"


class IKFigure:
    """One or more IK runs side by side, each at iteration k, with their error curves.

    One row of axes: an arm panel per run (workspace, target, ghosts, path, arm at
    :math:`q_k`) and one error axes shared by all runs.

    Parameters
    ----------
    arm : Arm
    titles : sequence of str
        One title per run (its panel and its error curve).
    fig : Figure, optional
        Default :func:`new_figure` of a size fitting the panels.
    projector : bool, optional
    offscreen : bool, default False
        Passed to :func:`new_figure`: an Agg canvas even under ipympl.
    short_titles : bool, default False
        Name each panel by its run's method alone, without the step size (for a figure whose
        step sizes are shown beside it, as on the race's sliders).

    Attributes
    ----------
    figure : Figure
    axes : list of Axes
        The arm panels, then the error axes.
    arm_artists, iterates, targets : list
        One :class:`ArmArtist`, :class:`IterateArtist`, :class:`TargetArtist` per run.
    labels : list of Text
        "k = …" in each panel's corner.
    static : list of Artist
        The artists that never change (for :func:`finish`).
    error_curve : ErrorCurve
    results : list of IKResult or None
    k : int
    style : Style
    """

    def __init__(self, arm, titles=("IK",), fig=None, projector=None, offscreen=False,
                 short_titles=False):
        s = self.style = style(projector)
        self.short_titles = bool(short_titles)
        n = len(texts(titles, "titles"))
        self.arm = as_arm(arm)
        side = 3.4 if n == 1 else 3.0  # a panel's size: the race's three panels fit a notebook too
        self.figure = fig if fig is not None else new_figure((side * (n + 1) + 0.2, side), projector,
                                                             offscreen)
        self.axes = list(self.figure.subplots(1, n + 1, width_ratios=[1] * n + [1.1]))
        self.arm_artists, self.iterates, self.targets, self.labels, self.static = [], [], [], [], []
        for ax, title in zip(self.axes, titles):             # runs are coloured by set_results
            arm_axes(ax, arm, title, projector)
            self.static.append(WorkspaceArtist(ax, arm, projector).disc)
            # k in the lower left corner, outside the reach disc: runs from the sheet's start
            # begin at its top, K(q0) = (0, 18)
            self.labels.append(ax.text(0.03, 0.03, "", transform=ax.transAxes, ha="left", va="bottom",
                                       fontsize=s.font, zorder=10))
            self.targets.append(TargetArtist(ax, None, arm.reach, projector))
            self.iterates.append(IterateArtist(ax, arm, projector=projector))
            self.arm_artists.append(ArmArtist(ax, arm, projector=projector))
        self.error_curve = ErrorCurve(self.axes[-1], titles if n > 1 else (None,), projector=projector)
        self.static += [a for a in (self.error_curve.tol_label, self.error_curve.legend) if a is not None]
        self.results = [None] * n
        self.k = 0

    def set_results(self, results):
        """Take `results` (one per panel), name each panel by its method and step size (the
        method alone with `short_titles`) and colour each run by its method (:func:`run_colours`);
        returns self (:meth:`show` draws them at an iteration)."""
        results = runs_with_history(results, "results")
        if len(results) > len(self.results):
            raise ValueError(f"results must hold at most {len(self.results)} run(s), one per panel, "
                             f"got {len(results)}")
        for i, (r, ax, color) in enumerate(zip(results, self.axes, run_colours(results))):
            self.results[i] = r
            self.targets[i].update(r.target)
            self.iterates[i].set_result(r).set_color(color)
            self.error_curve.set_result(r, i).set_color(i, color)
            ax.title.set_text(run_title(r, short=self.short_titles))
        return self

    def show(self, k):
        """Show every run at iteration k (clipped to each run's length); returns self."""
        self.k = k = count(k, "k")
        for r, it, artist, label in zip(self.results, self.iterates, self.arm_artists, self.labels):
            if r is not None:
                j = int(np.clip(k, 0, r.nit))
                it.update(j)
                artist.update(r.qs[j])
                label.set_text(f"k = {j}" + (" (end)" if j < k else ""))
        self.error_curve.update(k)
        return self


