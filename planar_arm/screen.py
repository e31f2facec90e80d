r"""A figure that takes the room it has on screen: in projector mode as wide as its column and as
tall as the screen; on a laptop its own size, narrower where its column is narrower.

ipympl 0.10 takes a canvas's size from the kernel only (the figure's inches × dpi); the
page resizes it only while the reader drags its corner. HiDPI it handles itself: the page
sends its device pixel ratio and the kernel renders that many more pixels. So the page
must tell the kernel how much room there is. :func:`fit_to_room` adds two hidden widgets
to an explorer: a :class:`~ipywidgets.Text` that a few lines of JavaScript (run by an
:class:`~ipywidgets.HTML` widget's image when it loads) keep set to the room left for the
figure, ``"width height"`` in CSS pixels, on first display and whenever the window or the
output area changes size; and, on each change, the kernel resizes the same figure (its
artists stay, they are not rebuilt) and lays it out again.

The room is measured in the page: the width of the figure's column (the element with
class ``planar-arm-figure``), and the height of the screen (the notebook panel in
JupyterLab, the window in Voilà) less what that column shows besides the figure.
"""

import html
import math

import ipywidgets as widgets
from matplotlib.text import Text

from . import plotting
from ._validate import scalar

__all__ = ["ROOM_JS", "LARGEST", "SMALLEST", "SMALLEST_PLAIN", "fit_to_room", "smallest_text", "page_script"]

#: Keeps ``.planar-arm-room input`` set to the room for the figure (a :func:`page_script` body).
ROOM_JS = """
  const room = root.querySelector('.planar-arm-room input');
  const column = root.querySelector('.planar-arm-figure');
  const panel = root.closest('.jp-WindowedPanel-outer, .jp-Notebook');
  let sent = '';
  const measure = () => {
    const figure = column.firstElementChild.getBoundingClientRect();
    const box = column.getBoundingClientRect(), top = root.getBoundingClientRect().top;
    const screen = panel ? panel.clientHeight : window.innerHeight;
    const above = (box.top - top) + (panel ? 0 : Math.min(48, top + window.scrollY));
    const w = Math.floor(column.clientWidth - 8);    // ipympl's canvas and its box: 2 px margins each side
    const left = Math.floor(screen - above - 16 - (box.height - figure.height));
    const h = left > 0 ? left : screen - 16;    // controls fill the screen: the figure below, a screen tall
    if (w > 0 && h > 0 && `${w} ${h}` !== sent) {
      sent = room.value = `${w} ${h}`;
      room.dispatchEvent(new Event('input', {bubbles: true}));
    }
  };
  new ResizeObserver(measure).observe(root.parentElement);
  window.addEventListener('resize', measure);
  measure();
"""

#: The largest room taken, (width, height) in CSS pixels: a 4K screen's; a larger figure would
#: only make every frame slower to draw.
LARGEST = (3840, 2160)

#: The narrowest figure, as a fraction of its first width (below about 0.4 the race's three panels
#: no longer fit their tick labels).
SMALLEST = 0.45

#: On a laptop (not in projector mode) the narrowest figure, as a fraction of its first width. The
#: basin map's text keeps 90 % of its size there; narrower, it would be drawn at fewer pixels per
#: inch, text and all, so a figure with less room beside its controls goes under them instead.
SMALLEST_PLAIN = 0.7

_PIXEL = "data:image/gif;base64,R0lGODlhAQABAIAAAAAAAP///yH5BAEAAAAALAAAAAABAAEAAAIBRAA7"


def fit_to_room(view, smallest=SMALLEST, grow=True):
    """Widgets that keep `view`'s figure as large as the room on screen allows, at its aspect ratio.

    Parameters
    ----------
    view : planar_arm.widgets.FigureView
        Its widget must sit first in a column with class ``planar-arm-figure``.
    smallest : float
        The narrowest figure, as a fraction of its first width, however little room there is
        (:data:`SMALLEST`). The largest is :data:`LARGEST`; a room that is not two finite numbers
        changes nothing.
    grow : bool
        True (projector mode): the figure fills the room, as wide as its column and as tall as
        the screen. False (a laptop): it keeps its first size where its column is wide enough and
        narrows where it is not, whatever the screen's height (the page scrolls).

    Returns
    -------
    list of ipywidgets.Widget
        Hidden; put them into the explorer's layout. The Text's ``placeholder`` says the
        figure's smallest text on screen, in CSS pixels (:func:`smallest_text`), for tests.
    """
    smallest = scalar(smallest, "smallest")
    if not 0 < smallest <= 1:
        raise ValueError(f"smallest must be a fraction in (0, 1] of the figure's width, got {smallest:g}")
    w, h = view.figure.get_size_inches()
    aspect, narrowest, first = w / h, smallest * w * view.figure.dpi, w * view.figure.dpi
    room = widgets.Text(layout=widgets.Layout(display="none"))
    room.add_class("planar-arm-room")
    shown = [round(first)]          # the figure's width on screen, CSS pixels

    def resize(change):
        try:
            width, height = (float(v) for v in change["new"].split())
        except ValueError:
            return
        if not (math.isfinite(width) and math.isfinite(height)):
            return
        widest = min(LARGEST[0], min(height, LARGEST[1]) * aspect) if grow else first
        width = max(narrowest, min(width, widest))
        if round(width) != shown[0]:    # (a laptop's wide window: the first size, already drawn)
            view.resize(width, width / aspect)
            shown[0] = round(width)
        room.placeholder = f"{smallest_text(view.figure):.1f}"

    room.observe(resize, "value")
    return [page_script(ROOM_JS), room]


def page_script(body):
    """A hidden widget that runs the JavaScript `body` in the page once its explorer is there,
    with ``root`` the explorer's element (``.planar-arm``).

    (An HTML widget's own ``<script>`` does not run; an image's ``onload`` does, in JupyterLab,
    Voilà and JupyterLite alike. The image is inside the explorer, which may reach the page
    after it: the script waits a frame at a time until it finds the explorer.)
    """
    js = ("const start = (img) => {\n  const root = img.closest('.planar-arm');\n"
          "  if (!root) return requestAnimationFrame(() => start(img));\n" + body + "};\nstart(this);\n")
    return widgets.HTML(f'<img src="{_PIXEL}" alt="" style="display:none" onload="{html.escape(js)}">',
                        layout=widgets.Layout(display="none"))


def smallest_text(fig):
    """The size on screen of `fig`'s smallest visible text, in CSS pixels.

    A font size of p points is p × dpi / 72 pixels of the figure's picture, which the page
    shows at one CSS pixel per device pixel (ipympl's ``device_pixel_ratio``).
    """
    ratio = getattr(fig.canvas, "device_pixel_ratio", 1)
    with plotting.drawing_lock(fig), plotting.StaticBackground.paused_in(fig):
        sizes = [t.get_fontsize() for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    return min(sizes) * fig.dpi / 72 / ratio
