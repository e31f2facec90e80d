r"""Every figure of the course: artists that update in place, one style, one palette, export.

* :mod:`~planar_arm.plotting.theme` — the :class:`Style` (plain or projector), the palette,
  :func:`new_figure` and the cache that keeps a redraw fast (:func:`finish`);
* :mod:`~planar_arm.plotting.artists` — the arm, the target, the iterates, the error curve,
  the Jacobian's arrows, and :class:`IKFigure` composed of them;
* :mod:`~planar_arm.plotting.lab` — the convergence lab's figures: the solution family,
  basins of attraction, step-size sweeps, convergence order;
* :mod:`~planar_arm.plotting.export` — slides (:func:`export`), animations
  (:func:`animation`, :func:`save_gif`).

**Projector mode**: :func:`set_projector` (or ``projector=True`` on any constructor)
makes fonts, lines, markers and figures large enough to read in a lecture hall.

Examples
--------
>>> from planar_arm import PS05_ARM, deg
>>> fig = new_figure((4, 4))
>>> ax = fig.add_subplot()
>>> arm_axes(ax, PS05_ARM)
>>> artist = ArmArtist(ax, PS05_ARM, deg(90, 0, 8))
>>> artist.end_point.round(9) + 0.0
array([ 0., 18.])
"""

from .artists import (ArmArtist, ErrorCurve, IKFigure, IterateArtist, TargetArtist, VelocityArtist,
                      WorkspaceArtist, arm_axes, run_title)
from .export import PROJECTOR_SIZE, animation, export, frame_indices, save_gif
from .lab import BASIN_SIZE, LAB_SIZE, BasinPlot, FamilyPlot, plot_basins, plot_family, plot_order, plot_sweep
from .theme import (PLAIN, PROJECTOR, StaticBackground, Style, drawing_lock, finish, freeze_layout,
                    new_figure, relayout, set_projector, style, subplots)

__all__ = ["Style", "PLAIN", "PROJECTOR", "set_projector", "style", "new_figure", "subplots", "freeze_layout",
           "StaticBackground", "finish", "arm_axes", "ArmArtist", "WorkspaceArtist", "TargetArtist",
           "IterateArtist", "ErrorCurve", "VelocityArtist", "IKFigure", "FamilyPlot", "plot_family",
           "LAB_SIZE", "BASIN_SIZE", "BasinPlot", "plot_basins", "plot_sweep", "plot_order", "PROJECTOR_SIZE",
           "export", "frame_indices", "run_title", "animation", "save_gif", "relayout", "drawing_lock"]
