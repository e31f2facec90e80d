"""Figures sized to the room on screen (planar_arm.screen), headless: set the room as the page would."""
import io

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from numpy.testing import assert_allclose
from PIL import Image

from planar_arm import plotting, screen, widgets


def room_of(w):
    """The hidden Text the page writes the room into."""
    return next(c for c in w.children if "planar-arm-room" in c._dom_classes)


def png_size(w):
    return Image.open(io.BytesIO(w.view.widget.value)).size


def pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).astype(int)


@pytest.fixture(scope="module")
def race():
    return widgets.race(projector=True)


def test_the_figure_takes_the_width_it_is_given_at_its_aspect_ratio(race):
    (w0, h0), dpi = race.figure.get_size_inches(), race.figure.dpi
    room_of(race).value = "900 600"                       # width-limited: 900 / 3.07 < 600
    assert png_size(race) == (900, round(900 * h0 / w0))
    assert race.view.widget.width == "900"
    room_of(race).value = "2000 300"                      # height-limited
    assert png_size(race) == (round(300 * w0 / h0), 300)
    room_of(race).value = "100 50"                        # never narrower than 0.45 of its first width
    width, height = png_size(race)
    assert width == round(0.45 * w0 * dpi) and abs(height - width * h0 / w0) <= 1


def test_a_room_that_is_not_two_numbers_changes_nothing(race):
    room_of(race).value = "800 400"
    before = race.figure.get_size_inches()
    room_of(race).value = "wide"
    assert_allclose(race.figure.get_size_inches(), before)


@pytest.mark.parametrize("room", ["inf inf", "nan 500", "-inf 400"])
def test_a_room_that_is_not_finite_changes_nothing(race, room):
    room_of(race).value = "800 400"
    before = race.figure.get_size_inches()
    room_of(race).value = room
    assert_allclose(race.figure.get_size_inches(), before)


def test_a_room_larger_than_a_4k_screen_is_taken_as_one(race):
    (w0, h0) = race.figure.get_size_inches()
    room_of(race).value = "1e9 1e9"                       # the race is wide: 3840 pixels
    width, height = png_size(race)
    assert width == screen.LARGEST[0] and abs(height - width * h0 / w0) <= 1
    room_of(race).value = "900 600"


def test_a_resized_figure_keeps_its_artists_and_updates_in_place(race):
    links = race.arm_artists[0].links
    room_of(race).value = "1000 700"
    race.sliders["x"].value = 6.0
    assert race.arm_artists[0].links is links and race.figure.axes[0].lines
    assert_allclose(race.results[0].target, [6.0, 10.0])
    assert_allclose(race.arm_artists[0].end_point, race.results[0].positions[-1][:2], atol=1e-9)


def test_a_resized_figure_is_laid_out_again_decorations_keep_their_size():
    w = widgets.ik_explorer(projector=True)
    left = lambda: w.figure.axes[0].get_position().x0 * w.figure.get_size_inches()[0]  # noqa: E731
    before = left()
    room_of(w).value = f"{2 * w.figure.get_size_inches()[0] * w.figure.dpi:.0f} 2000"
    assert left() == pytest.approx(before, abs=0.1)      # inches of margin for the tick labels
    cached = pixels(w.figure)                            # the static parts' cache, redrawn
    with w.background.paused():                          # drawn as ordinary artists
        differ = np.any(pixels(w.figure) != cached, axis=-1)
    assert differ.mean() < 0.005


def test_a_small_room_lowers_the_resolution_a_little_then_draws_the_first_layout(monkeypatch):
    w = widgets.family_explorer(projector=True)
    first = [ax.get_position().bounds for ax in w.figure.axes]
    (w0, h0), dpi, text = w.figure.get_size_inches(), w.figure.dpi, screen.smallest_text(w.figure)
    room_of(w).value = f"{0.45 * w0 * dpi:.0f} 2000"      # its own resolution does not fit, 80 % does
    assert w.figure.dpi == pytest.approx(0.8 * dpi)
    assert float(room_of(w).placeholder) == pytest.approx(0.8 * text, abs=0.1)      # not 45 %: readable
    relayout = plotting.relayout                           # where no layout fits: the first, smaller
    monkeypatch.setattr(plotting, "relayout", lambda fig: relayout(fig) and False)
    room_of(w).value = f"{0.46 * w0 * dpi:.0f} 2000"
    assert_allclose(w.figure.get_size_inches(), (w0, h0))
    assert w.figure.dpi == pytest.approx(0.46 * dpi, rel=1e-3)
    assert_allclose([ax.get_position().bounds for ax in w.figure.axes], first, atol=0.01)  # laid out anew
    monkeypatch.undo()
    room_of(w).value = f"{w0 * dpi + 200:.0f} 2000"    # more room than designed: same text, more room
    assert w.figure.dpi == dpi and w.figure.get_size_inches()[0] > w0


def test_projector_layout_has_the_figure_column_and_the_room_script():
    w = widgets.ik_explorer(projector=True)
    top = w.children[1]
    column = top.children[1]
    assert "planar-arm-figure" in column._dom_classes
    assert column.children[:2] == (w.view.widget, w.status)
    assert w.play in column.children[2].children           # the Play row under the figure
    assert w.table not in column.children and w.table in w.children
    scripts = [c.value for c in w.children if "onload" in str(getattr(c, "value", ""))]
    assert any("ResizeObserver" in s and "start(this);" in s for s in scripts)     # wrapped by page_script


@pytest.mark.parametrize("name", ["ik_explorer", "basin_explorer", "race"])
def test_a_plain_figure_keeps_its_size_and_narrows_only_where_its_column_is_narrower(name):
    """JupyterLite at 1366 × 900 with its file browser open leaves an explorer 934 px: the IK
    explorer's 700 px figure narrows to the 606 px beside its controls instead of wrapping under them."""
    w = getattr(widgets, name)(**({"n": 20} if name == "basin_explorer" else {}))
    beside = name != "race"
    column = w.children[0].children[1] if beside else w.children[1]
    assert "planar-arm-figure" in column._dom_classes and column.children == (w.view.widget,)
    (w0, h0), dpi = w.figure.get_size_inches(), w.figure.dpi
    text, png = screen.smallest_text(w.figure), w.view.widget.value
    room_of(w).value = "2000 2000"                        # a wide window: the first drawing stays
    assert w.view.widget.value is png
    narrower = round(0.85 * w0 * dpi)                     # 595 px for the IK explorer (it had 606 there)
    room_of(w).value = f"{narrower} 100"                  # narrower: narrower, the screen's height aside
    assert png_size(w) == (narrower, round(narrower * h0 / w0))
    assert screen.smallest_text(w.figure) == pytest.approx(text, rel=0.1)   # text kept (or 90 %)
    room_of(w).value = "100 50"                           # never so narrow that the text shrinks
    assert png_size(w)[0] == round(screen.SMALLEST_PLAIN * w0 * dpi)
    assert screen.smallest_text(w.figure) == pytest.approx(text, rel=0.1)
    assert not overlapping_texts(w.figure)                # the race's arm panels: −20, 0, 20 there
    # beside the controls, the column is never narrower than that: with less room it goes under them
    assert column.layout.min_width == (f"{screen.SMALLEST_PLAIN * w0 * dpi:.0f}px" if beside else "0")


# The rooms the page measured for each projector explorer ("width height" in CSS pixels,
# .planar-arm-room's value in tests/browser/test_projector.py's projector.txt): Voilà and
# JupyterLab (side panel collapsed) at 1280×720 and 1920×1080, and Lab at 1400×1000 with the
# file browser open (the race).
ROOMS = {"fk_explorer": ["886 668", "1526 1028", "736 547", "1376 907"],
         "jacobian_explorer": ["886 668", "1526 1028", "736 527", "1376 907"],
         "ik_explorer": ["886 628", "1526 988", "736 507", "1376 867"],
         "race": ["1246 464", "1886 824", "1096 343", "1736 703", "964 479"],
         "family_explorer": ["886 556", "1526 968", "736 409", "1376 821"],
         "basin_explorer": ["886 622", "1526 1008", "736 501", "1376 887"]}
MIN_TEXT_PX = 18


def fits(fig):
    """Laid out at its size with nothing outside it and no axes collapsed (plotting.relayout),
    and no legend of the figure over an axes' ticks, labels or title."""
    if not plotting.relayout(fig):
        return False
    with plotting.StaticBackground.paused_in(fig):
        fig.draw_without_rendering()
        renderer = fig.canvas.get_renderer()
        return not any(legend.get_window_extent(renderer).overlaps(ax.get_tightbbox(renderer))
                       for legend in fig.legends for ax in fig.axes)


@pytest.mark.parametrize("name", list(ROOMS))
def test_every_projector_figure_text_is_at_least_18_px_in_the_rooms_of_a_projector(name):
    kw = {"n": 30} if name == "basin_explorer" else {}
    w = getattr(widgets, name)(projector=True, **kw)
    for value in ROOMS[name]:
        room_of(w).value = value
        views = ["branch", "nit", "failure"] if name == "basin_explorer" else [None]
        for by in views:
            if by is not None:
                w.colour_by.value = by
            text = screen.smallest_text(w.figure)
            print(f"{name} in {value}{f' by {by}' if by else ''}: {png_size(w)}, smallest text {text:.1f} px")
            assert text >= MIN_TEXT_PX, (name, value, by, text)
            assert fits(w.figure), (name, value, by)
            assert float(room_of(w).placeholder) == pytest.approx(text, abs=0.05)
        if name == "basin_explorer":
            w.colour_by.value = "branch"


@pytest.mark.parametrize("smallest", [None, "abc", 0.0, 2.0, 10**400])
def test_the_smallest_fraction_is_checked(smallest):
    view = widgets.fk_explorer().view
    with pytest.raises(ValueError, match="smallest must be (a fraction in|a number)"):
        screen.fit_to_room(view, smallest)


def overlapping_texts(fig):
    """Pairs of the axes' titles, and of each axes' tick labels, that overlap as drawn."""
    with plotting.StaticBackground.paused_in(fig):
        fig.draw_without_rendering()
        renderer = fig.canvas.get_renderer()
        groups = [[ax.title for ax in fig.axes]] + [ax.get_xticklabels() for ax in fig.axes]
        pairs = []
        for texts in groups:
            boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in texts if t.get_text()]
            pairs += [(a, b) for i, (a, box) in enumerate(boxes) for b, other in boxes[i + 1:]
                      if box.overlaps(other)]
        return pairs


@pytest.mark.parametrize("alphas", [{}, {"alpha_newton": 0.000112, "alpha_gradient": 0.0001}])
def test_the_projector_race_titles_and_ticks_stay_apart(alphas):
    w = widgets.race(projector=True, **alphas)
    for value in ROOMS["race"] + ["665 225"]:  # Lab at 150 % on 1280 × 720
        room_of(w).value = value
        assert overlapping_texts(w.figure) == [], value
    # the panels name the methods as the legend does; the step sizes are on the sliders above
    assert [ax.get_title() for ax in w.ik_figure.axes[:2]] == ["Newton", "gradient descent"]
