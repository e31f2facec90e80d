"""Figures and animations out of the notebook: slides (PNG, SVG), GIFs and offline HTML.

* :func:`export` saves any figure sized for a projector, the figure itself left as it was;
* :func:`animation` steps an :class:`~planar_arm.plotting.IKFigure` through a run's
  iterates (``.to_jshtml()`` plays in static HTML without a kernel);
* :func:`save_gif` writes the same frames as an animated GIF for slides.
"""

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.text import Text
from PIL import Image

from .. import ik
from ..convergence import runs_with_history
from .._validate import count, positive
from .artists import IKFigure, run_title
from .theme import StaticBackground, finish, freeze_layout

__all__ = ["PROJECTOR_SIZE", "export", "frame_indices", "animation", "save_gif"]

#: Pixel size of a slide: full HD.
PROJECTOR_SIZE = (1920, 1080)
FORMATS = (".png", ".svg")


def pixel_size(size, name="size"):
    """(width, height) in whole pixels, each at least 16."""
    try:
        w, h = size
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be (width, height) in pixels, got {size!r}") from None
    return count(w, f"{name}[0]", 16), count(h, f"{name}[1]", 16)


def _file_path(path, suffixes):
    """`path` as a Path ending in one of `suffixes`; ValueError otherwise."""
    try:
        path = Path(path)
    except TypeError:
        raise ValueError(f"path must be a file name (a str or a Path), got {path!r}") from None
    if path.suffix.lower() not in suffixes:
        raise ValueError(f"path must end in {' or '.join(suffixes)}, got {str(path)!r}")
    return path


def export(fig, path, projector=True, size=PROJECTOR_SIZE, min_font=14.0):
    r"""Save a figure as PNG or SVG (by the suffix of `path`), sized for a projector.

    With ``projector=True`` the figure is saved at exactly `size` pixels (16:9 full HD by
    default), laid out anew for that shape, at a resolution that makes its typical font
    at least `min_font` points on a 12 in wide page (≈ 31 px at 1080 p): everything —
    text, lines, markers — grows by the same factor. Its size, layout and resolution are
    put back afterwards. With ``projector=False`` the figure is saved as it is.

    Parameters
    ----------
    fig : Figure
    path : str or Path
        Ending in ``.png`` or ``.svg``; parent folders are created.
    projector : bool, default True
    size : (int, int), default (1920, 1080)
        Width and height in pixels (for SVG, the same size at 96 px per inch of the page).
    min_font : float, default 14

    Returns
    -------
    Path
        The written file.
    """
    if not isinstance(fig, Figure):
        raise ValueError(f"fig must be a matplotlib.figure.Figure, got {type(fig).__name__}")
    path = _file_path(path, FORMATS)
    (w, h), min_font = pixel_size(size), positive(min_font, "min_font")
    path.parent.mkdir(parents=True, exist_ok=True)
    if not projector:
        fig.savefig(path)
        return path
    fonts = [t.get_fontsize() for t in fig.findobj(Text) if t.get_text()]
    width_in = 12.0 / max(1.0, min_font / float(np.median(fonts))) if fonts else 12.0
    dpi = w / width_in
    kept = fig.get_size_inches().copy(), fig.get_layout_engine(), [ax.get_position() for ax in fig.axes]
    try:  # a hair over, so the renderer's int() truncation lands on the exact pixel count
        fig.set_size_inches((w + 1e-3) / dpi, (h + 1e-3) / dpi, forward=False)
        fig.set_layout_engine("constrained")
        with StaticBackground.paused_in(fig):     # laid out and drawn with every part
            fig.draw_without_rendering()          # a fixed box aspect fits on the second pass
            fig.savefig(path, dpi=dpi)
    finally:
        fig.set_size_inches(kept[0], forward=False)
        fig.set_layout_engine(kept[1])
        for ax, box in zip(fig.axes, kept[2]):
            ax.set_position(box)
    return path


def frame_indices(nit, max_frames=50, hold=0):
    """At most `max_frames` iterations out of 0…nit, evenly spread, always with 0 and nit,
    then nit `hold` more times (a pause at the end of a loop).

    Examples
    --------
    >>> frame_indices(4)
    array([0, 1, 2, 3, 4])
    >>> frame_indices(152, 5, hold=2)
    array([  0,  38,  76, 114, 152, 152, 152])
    """
    nit, max_frames = count(nit, "nit", 0, ik.MAX_ITER), count(max_frames, "max_frames", 2)
    frames = np.unique(np.round(np.linspace(0, nit, min(nit + 1, max_frames))).astype(int))
    return np.concatenate([frames, np.full(count(hold, "hold"), nit)])


def frames_and_figure(results, arm, max_frames, hold, projector):
    """The iterations to show (:func:`frame_indices`) and an offscreen :class:`IKFigure` holding
    `results`, one panel each."""
    frames = frame_indices(max(r.nit for r in results), max_frames, hold)
    ikf = IKFigure(arm, [run_title(r) for r in results], projector=projector, offscreen=True)
    return frames, ikf.set_results(results)


def animation(result, arm, max_frames=50, interval=120, hold=0, projector=None):
    """The iterates of `result` (or of several results side by side) as a FuncAnimation.

    Use ``.to_jshtml()`` for static HTML (it plays offline) or :func:`save_gif`.

    Parameters
    ----------
    result : IKResult or sequence of IKResult
        Several results get one panel each, stepped together (a finished run holds its
        last iterate).
    arm : Arm
    max_frames : int
        Subsample the iterations to at most this many frames (≈ 9 KiB each in HTML).
    interval : float
        Milliseconds per frame.
    hold : int
        Repeat the last frame this many times (a pause at the end of a loop).
    projector : bool, optional

    Returns
    -------
    FuncAnimation
        Its figure is not managed by pyplot; ``anim.ik_figure`` is the :class:`IKFigure`.
    """
    from matplotlib.animation import FuncAnimation
    frames, ikf = frames_and_figure(runs_with_history(result), arm, max_frames, hold, projector)
    # Frames are written with savefig, which the cached StaticBackground does not serve:
    # lay the figure out once and draw every frame whole.
    freeze_layout(ikf.figure)
    anim = FuncAnimation(ikf.figure, ikf.show, frames=frames, blit=False, repeat=True,
                         interval=positive(interval, "interval"), cache_frame_data=False)
    anim.ik_figure = ikf
    return anim


def caption(results, arm, k):
    """Where each run is at iteration k, one line per run (one long line would overflow)."""
    lines = []
    for r in results:
        i = min(k, r.nit)
        a1, a2, l2 = arm.to_degrees(r.qs[i])
        lines.append(f"{run_title(r, short=True)}: α1 = {a1:.1f}°, α2 = {a2:.1f}°, "
                     f"l2 = {l2:.2f}, ‖e‖ = {r.errors[i]:.2g}".replace("-", "−"))
    return "\n".join(lines)


def _within(x, name, lo, hi):
    """A number in lo … hi, for save_gif: a GIF holds each frame's delay as 1 … 65535 hundredths of a
    second (fps), and below 10 dpi text is under a pixel, which FreeType refuses (above 400, huge frames)."""
    x = positive(x, name)
    if not lo <= x <= hi:
        raise ValueError(f"{name} must be in {lo:g} … {hi:g}, got {x:g}")
    return x


def save_gif(result, arm, path, max_frames=40, fps=4, dpi=100, hold=4, projector=True):
    r"""Animate IK runs as a GIF for slides: the arm at each iterate beside ‖e_k‖, with a caption.

    Built from :class:`~planar_arm.plotting.IKFigure` (one arm panel per run, one shared
    error axes). Long runs are subsampled to at most `max_frames` frames (the first and
    last kept, :func:`frame_indices`); the last frame is held for `hold` extra frames.
    Above the panels, each run's q_k and ‖e_k‖.

    Parameters
    ----------
    result : IKResult or sequence of IKResult
        Single-start runs with history (e.g. Newton and gradient descent from one start).
    arm : Arm
    path : str or Path
        Ending in ``.gif``; parent folders are created.
    max_frames : int, default 40
    fps : float in 0.01 … 100, default 4
    dpi : float in 10 … 400, default 100
        Pixels per inch of the figure (in projector mode about 1000 × 490 px for one run
        at 100, wider for more, with 17 pt text).
    hold : int, default 4
    projector : bool, default True
        Sized for a projector, as :func:`export` (False: the notebook's size, about 700 × 340 px).

    Returns
    -------
    Path
    """
    results = runs_with_history(result)
    path = _file_path(path, (".gif",))
    fps, dpi = _within(fps, "fps", 0.01, 100), _within(dpi, "dpi", 10, 400)
    frames, ikf = frames_and_figure(results, arm, max_frames, hold, projector)
    fig = ikf.figure
    fig.set_dpi(dpi)
    title = fig.suptitle(caption(results, arm, 0), fontsize=ikf.style.font)   # laid out with its lines
    finish(fig, ikf.static)           # each frame then costs only the moving artists
    images = []
    for k in frames:
        ikf.show(k)
        title.set_text(caption(results, arm, k))
        fig.canvas.draw()
        rgb = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
        # Fast octree quantisation: Pillow's default median cut costs as much as the drawing.
        images.append(rgb.quantize(colors=255, method=Image.Quantize.FASTOCTREE))
    path.parent.mkdir(parents=True, exist_ok=True)        # only once there is a GIF to write
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return path
