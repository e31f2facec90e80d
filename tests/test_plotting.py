"""The figures of planar_arm.plotting: the convergence lab's figures, export, GIFs."""
import re
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from matplotlib.colors import to_hex
from PIL import Image

from planar_arm import PS05_ARM, closed_form, convergence, deg, ik, plotting, sheet

ARM = PS05_ARM
T = np.array([5.0, 10.0])
Q0 = deg(90, 0, 8)


@pytest.fixture(scope="module")
def gradient_sweep():
    return convergence.step_sweep(ARM, T, sheet.q0(), "gradient", alphas=np.geomspace(2e-3, 0.05, 12))

def test_family_plot_draws_the_family_and_updates_paths_in_place():
    rn = ik.newton(ARM, T, Q0, alpha=0.1)
    rg = ik.gradient_descent(ARM, T, Q0)
    plot = plotting.plot_family(T, [rn, rg])
    fam = convergence.family_degrees(T)
    x, y = plot.branches[0][1].get_data()                  # α2 curve of branch 1
    assert_allclose(x, fam.l2)
    assert_allclose(y, fam.a2[1])
    for j, r in enumerate((rn, rg)):
        end = np.array(plot.ends[j][0].get_data()).ravel()
        assert_allclose(end, [r.q[2], np.degrees(r.q[1])])
    other = ik.newton(ARM, T, deg(-30, 60, 6))
    line = plot.paths[0][1]
    plot.update([other, rg])
    assert plot.paths[0][1] is line
    assert_allclose(np.array(plot.ends[0][1].get_data()).ravel(), [other.q[2], np.degrees(other.q[0])])
    with pytest.raises(ValueError, match="must hold 2 results"):
        plot.update([other])
    with pytest.raises(ValueError, match=r"results must solve the plotted target \[5.0, 10.0\]"):
        plot.update([ik.newton(ARM, [8.0, 3.0], Q0), rg])


def test_family_plot_follows_a_new_target():
    plot = plotting.plot_family(T)
    t = np.array([-6.0, 9.0])
    plot.update(target=t)
    x, y = plot.branches[1][0].get_data()                  # α1 curve of branch 0
    keep = ~np.isnan(y)
    fam = closed_form.position_family(t, l2=x[keep])
    assert_allclose(np.radians(y[keep]), ik.wrap_angle(fam.q[0, :, 0]), atol=1e-9)
    r = ik.gradient_descent(ARM, t, Q0)
    with pytest.raises(ValueError, match="must hold 0 results"):
        plot.update([r])


def test_paths_are_split_at_the_seam_of_the_angle():
    x, y = plotting.lab.seam_path([0, 1], [170, -170])       # a 20° step across ±180°
    assert np.isnan(y).sum() == 1
    assert_allclose(y[~np.isnan(y)], [170, 180, -180, -170])
    assert_allclose(x[~np.isnan(x)], [0, 0.5, 0.5, 1])


def test_a_run_that_starts_on_the_seam_starts_on_the_edge_its_path_goes_on_from():
    """α2 = −180° (Home on its slider) is the seam: its start was drawn at +180°, its path at −180°."""
    q0 = deg(90, -180, 8)
    runs = [ik.newton(ARM, T, q0), ik.gradient_descent(ARM, T, q0)]
    plot = plotting.plot_family(T, runs).show(0)
    for r, (path, _), (start, _), (marker, _) in zip(runs, plot.paths, plot.starts, plot.markers):
        x, y = path.get_data()
        assert y[0] == -180 and y[1] > -180 and not np.isnan(y[:2]).any(), y[:3]   # no crossing at the start
        assert_allclose(start.get_xydata(), [[8, -180]])
        assert_allclose(marker.get_xydata(), [[8, -180]])
    assert_allclose(plotting.lab.seam_path([0, 1], [-170, 180])[1], [-170, -180])   # and arriving on it


@pytest.mark.parametrize("by", convergence.BASIN_VIEWS)
def test_basin_plot_shows_each_view_and_updates_in_place(by):
    a = convergence.basin_map(ARM, T, n=16)
    b = convergence.basin_map(ARM, T, n=16, method="gradient")
    plot = plotting.plot_basins([a, b], by=by)
    assert len(plot.images) == 2
    assert [s.get_xydata().tolist() for s in plot.starts] == [[[90, 0]]] * 2      # the sheet's (α1, α2)
    assert plot.legend.texts[-1].get_text() == "the sheet's start"
    image = plot.images[1]
    shown = np.ma.filled(image.get_array(), -99)
    if by == "branch":
        assert_array_equal(shown, b.label)
    elif by == "nit":
        assert_array_equal(shown[b.result.success], b.nit[b.result.success])
    else:
        assert np.all(shown[b.label < 2] == -1)
    c = convergence.basin_map(ARM, T, n=16, method="gradient", alpha=0.003)
    plot.update([a, c])
    assert plot.images[1] is image
    if by == "branch":
        assert_array_equal(image.get_array(), c.label)
    with pytest.raises(ValueError, match="by must be one of"):
        plotting.plot_basins(a, by="colour")


def test_a_negative_target_in_a_title_has_the_tick_labels_minus_sign():
    t = (-12.5, 10)
    basins = plotting.plot_basins(convergence.basin_map(ARM, t, n=8))
    assert basins.fig.get_suptitle().endswith("target (−12.5, 10)")
    family = plotting.plot_family(t)
    assert family.title.get_text() == "Solutions of K(q) = (−12.5, 10) in joint space"
    family.update(target=(5, -10))
    assert family.title.get_text() == "Solutions of K(q) = (5, −10) in joint space"


def test_sweep_plot_has_log_axes_and_the_bounds(gradient_sweep):
    fig, axes = plotting.plot_sweep(gradient_sweep)
    assert axes[0].get_xscale() == "log"
    verticals = [line.get_xdata()[0] for line in axes[0].get_lines() if len(set(line.get_xdata())) == 1
                 and len(line.get_xdata()) == 2]
    assert any(np.isclose(v, gradient_sweep.bound_start) for v in verticals)
    assert any(np.isclose(v, gradient_sweep.bound_solution) for v in verticals)


def test_order_plot_reports_each_measured_order():
    runs = [ik.newton(ARM, T, Q0, tol=1e-10), ik.gradient_descent(ARM, T, Q0, tol=1e-10)]
    fig, ax, lines = plotting.plot_order(runs, hi=1.0)
    assert len(lines) == 2
    assert "order 1.84" in lines[0].get_label() and "order 1.00" in lines[1].get_label()
    slopes = [line.get_label() for line in ax.get_lines()[:2]]
    assert slopes == ["slope 1 (linear)", "slope 2 (quadratic)"]


def test_order_plot_is_laid_out_whole_on_its_first_draw():
    """A plain savefig (one draw) keeps the axis labels inside the figure: constrained layout
    fits the square box on its second pass, which plot_order runs."""
    fig, ax, _ = plotting.plot_order([ik.newton(ARM, T, Q0)])
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for label in (ax.xaxis.label, ax.yaxis.label):
        box = label.get_window_extent(renderer)
        assert box.x0 >= 0 and box.y0 >= 0, (label.get_text(), box)


def test_every_figure_colours_a_run_by_its_method():
    """Newton and gradient descent keep their colours from the race to the lab's figures; a
    method's second run takes another colour."""
    newton, gradient = ik.newton(ARM, T, Q0, alpha=0.1), ik.gradient_descent(ARM, T, Q0)
    colours = [to_hex(plotting.theme.METHOD_COLOURS[m]) for m in ("newton", "gradient")]
    race = plotting.IKFigure(ARM, ("Newton", "gradient descent")).set_results([newton, gradient])
    legend = race.error_curve.legend
    for i, colour in enumerate(colours):
        drawn = [race.iterates[i].path, race.iterates[i].trail, race.error_curve.lines[i],
                 race.error_curve.markers[i], legend.legend_handles[i]]
        assert [to_hex(a.get_color()) for a in drawn] == [colour] * 5
    single = plotting.IKFigure(ARM, ("",)).set_results([gradient])
    assert to_hex(single.error_curve.lines[0].get_color()) == colours[1]
    # The target takes a colour no run has (green, gradient descent's, hid it on its path).
    runs = {to_hex(c) for c in [*plotting.theme.METHOD_COLOURS.values(), *plotting.theme.OTHER_RUNS]}
    assert {to_hex(t.marker.get_color()) for t in race.targets}.isdisjoint(runs)
    family = plotting.plot_family(T, [newton, gradient])
    assert [to_hex(pair[0].get_color()) for pair in family.paths] == colours
    fig, ax, lines = plotting.plot_order([newton, ik.newton(ARM, T, Q0, alpha=0.5), gradient])
    drawn = [to_hex(line.get_color()) for line in lines]
    assert drawn[0] == colours[0] and drawn[2] == colours[1] and drawn[1] not in colours


def test_export_writes_a_projector_sized_png_and_leaves_the_figure_alone(tmp_path):
    plot = plotting.plot_basins(convergence.basin_map(ARM, T, n=12))
    before = tuple(plot.fig.get_size_inches())
    path = plotting.export(plot.fig, tmp_path / "slides" / "basins.png")
    assert path.stat().st_size > 10_000
    with Image.open(path) as im:
        assert im.size == (1920, 1080)
        assert len(im.getcolors(1 << 20)) > 10                   # not a blank canvas
    assert tuple(plot.fig.get_size_inches()) == before
    small = plotting.export(plot.fig, tmp_path / "small.png", size=(1280, 720))
    with Image.open(small) as im:
        assert im.size == (1280, 720)


def test_an_exported_slide_of_square_panels_keeps_its_texts_apart(tmp_path):
    # Boxes of every text as drawn into the file: the suptitle, the panels' titles and
    # x labels, the legend. A box aspect needs two layout passes, and one left them on
    # top of each other (the suptitle over the panel titles, the x labels over the legend).
    plot = plotting.plot_basins([convergence.basin_map(ARM, T, n=12),
                                 convergence.basin_map(ARM, T, n=12, method="gradient")])
    boxes = []

    def record(event):
        r = event.renderer
        texts = plot.fig.texts + [t for ax in plot.fig.axes for t in (ax.title, ax.xaxis.label)]
        boxes[:] = [(t.get_text(), t.get_window_extent(r)) for t in texts if t.get_text()]
        boxes.append(("legend", plot.legend.get_window_extent(r)))

    plot.fig.canvas.mpl_connect("draw_event", record)
    plotting.export(plot.fig, tmp_path / "basins.png")
    assert len(boxes) == 6
    for i, (a, box) in enumerate(boxes):
        for b, other in boxes[i + 1:]:
            assert not box.overlaps(other), f"{a!r} overlaps {b!r} on the slide"


def test_export_enlarges_small_fonts(tmp_path):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(4, 3))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1], lw=0.5)
    ax.set_title("tiny", fontsize=6)
    path = plotting.export(fig, tmp_path / "tiny.svg")
    text = path.read_text()
    assert text.startswith("<?xml") and "<svg" in text
    assert ax.title.get_fontsize() == 6                          # the original is unchanged


def test_export_validates(tmp_path):
    fig = plotting.plot_sweep(convergence.step_sweep(ARM, T, Q0, alphas=[0.01]))[0]
    with pytest.raises(ValueError, match=r"path must end in \.png or \.svg, got '.*\.jpg'"):
        plotting.export(fig, tmp_path / "a.jpg")
    with pytest.raises(ValueError, match=r"size\[0\] must be an integer >= 16"):
        plotting.export(fig, tmp_path / "a.png", size=(0, 10))
    with pytest.raises(ValueError, match="fig must be a matplotlib.figure.Figure"):
        plotting.export("figure", tmp_path / "a.png")


def test_save_gif_has_one_frame_per_shown_iterate(tmp_path):
    rn = ik.newton(ARM, T, Q0)
    rg = ik.gradient_descent(ARM, T, Q0)
    path = plotting.save_gif([rn, rg], ARM, tmp_path / "iterates.gif", max_frames=6, hold=2, dpi=60,
                             projector=True)
    with Image.open(path) as im:
        assert im.n_frames >= 5                # 6 iterates shown (held frames merge with the last)
        w, h = im.size
        assert w > 2 * h > 0                   # three panels side by side
        im.seek(0)
        first = np.asarray(im.convert("RGB"))
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("RGB"))
    assert np.any(first != last)


def test_save_gif_validates(tmp_path):
    with pytest.raises(ValueError, match=r"path must end in \.gif"):
        plotting.save_gif(ik.newton(ARM, T, Q0), ARM, tmp_path / "a.png")
    with pytest.raises(ValueError, match="single-start solve"):
        plotting.save_gif(ik.solve_batch(ARM, T, Q0[None]), ARM, tmp_path / "a.gif")
    with pytest.raises(ValueError, match="arm must be a planar_arm.Arm"):    # refused before any folder is made
        plotting.save_gif(ik.newton(ARM, T, Q0), "PS05", tmp_path / "slides" / "a.gif")
    assert not (tmp_path / "slides").exists()


@pytest.mark.parametrize("option, message", [
    ({"fps": 0.001}, "fps must be in 0.01 … 100"),     # OverflowError: a delay of 1000 s is no GIF's
    ({"fps": 1000}, "fps must be in 0.01 … 100"),      # a delay of 1 ms: written as none at all
    ({"dpi": 5}, "dpi must be in 10 … 400"),           # RuntimeError from FreeType: text under a pixel
    ({"dpi": 1e300}, "dpi must be in 10 … 400"),       # TypeError from the Agg canvas
])
def test_save_gif_refuses_what_a_gif_cannot_hold(tmp_path, option, message):
    with pytest.raises(ValueError, match=message):
        plotting.save_gif(ik.newton(ARM, T, Q0), ARM, tmp_path / "a.gif", max_frames=2, **option)
    assert not (tmp_path / "a.gif").exists()


def test_family_plot_marks_iterate_k_and_follows_a_new_target_and_step_size():
    rn, rg = ik.newton(ARM, T, Q0, alpha=0.1), ik.gradient_descent(ARM, T, Q0)
    plot = plotting.plot_family(T, [rn, rg])
    assert all(m.get_xydata().size == 0 for pair in plot.markers for m in pair)   # nothing until show
    plot.show(30)
    for r, (m2, m1) in zip((rn, rg), plot.markers):
        j = min(30, r.nit)
        assert_allclose(m2.get_xydata()[0], [r.qs[j, 2], np.degrees(ik.wrap_angle(r.qs[j, 1]))])
        assert_allclose(m1.get_xydata()[0], [r.qs[j, 2], np.degrees(ik.wrap_angle(r.qs[j, 0]))])
    assert plot.label.get_text() == "k = 30"
    plot.show(100)
    assert plot.label.get_text() == "k = 100 (gradient descent ended at 42)"
    t = [-6.0, 9.0]
    rn1, rg1 = ik.newton(ARM, t, Q0, alpha=1.0), ik.gradient_descent(ARM, t, Q0)
    plot.update([rn1, rg1], target=t)
    assert plot.title.get_text() == "Solutions of K(q) = (−6, 9) in joint space"
    assert plot.legend.texts[2].get_text() == "Newton, α = 1"
    assert_allclose(plot.markers[0][0].get_xydata()[0][0], rn1.q[2])   # still at k = 100: the end
    # A mismatched target changes nothing.
    with pytest.raises(ValueError, match="results must solve the plotted target"):
        plot.update([rn, rg], target=[1.0, 2.0])
    assert_allclose(plot.target, t)


def test_basin_plot_nit_scale_follows_the_maps_and_the_legend_can_name_every_label():
    fast = convergence.basin_map(ARM, T, n=12)
    slow = convergence.basin_map(ARM, T, n=12, alpha=0.2)
    plot = plotting.plot_basins(fast, by="nit")
    plot.update(slow)
    assert plot.images[0].norm.vmax == slow.nit.max() > fast.nit.max()
    names = [t.get_text() for t in plotting.plot_basins(fast, legend="all").fig.legends[0].texts]
    assert names[:-2] == list(convergence.LABELS)
    assert names[-2:] == ["exact solutions", "the sheet's start"]
    present = [t.get_text() for t in plotting.plot_basins(fast).fig.legends[0].texts]
    assert len(present) < len(names)
    with pytest.raises(ValueError, match="legend must be one of"):
        plotting.plot_basins(fast, legend="some")


@pytest.mark.parametrize("projector", [False, True])
def test_the_iteration_colour_bar_has_the_text_sizes_of_the_axes(projector):
    plot = plotting.plot_basins(convergence.basin_map(ARM, T, n=12), by="nit", projector=projector)
    bar, panel = plot.fig.axes[-1], plot.axes[0]
    assert bar.get_ylabel() == "iterations to converge"
    assert bar.yaxis.label.get_fontsize() == panel.xaxis.label.get_fontsize() == plotting.style(projector).font
    sizes = {t.get_fontsize() for ax in (bar, panel) for t in ax.get_yticklabels()}
    assert sizes == {0.85 * plotting.style(projector).font}


@pytest.mark.filterwarnings("ignore:Passing unrecognized arguments:DeprecationWarning")  # ipympl's toolbar
def test_gif_and_animation_frames_never_make_a_widget_canvas(tmp_path, monkeypatch):
    # Under %matplotlib widget plotting.new_figure gives an ipympl canvas (a widget the browser
    # would hear about, frame by frame): save_gif and animation must draw on Agg and make none.
    import matplotlib
    # importing ipympl's backend makes it matplotlib's backend: put the old one back afterwards
    monkeypatch.setitem(matplotlib.rcParams, "backend", matplotlib.rcParams["backend"])
    from ipympl.backend_nbagg import Canvas
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    made = []
    init = Canvas.__init__

    def counted(self, *args, **kwargs):
        made.append(self)
        init(self, *args, **kwargs)

    monkeypatch.setattr(Canvas, "__init__", counted)
    monkeypatch.setattr(plotting.theme, "is_ipympl", lambda: True)
    assert isinstance(plotting.new_figure().canvas, Canvas) and len(made) == 1   # the setting bites
    made.clear()
    run = ik.newton(ARM, T, Q0)
    path = plotting.save_gif(run, ARM, tmp_path / "a.gif", max_frames=3, dpi=40)
    anim = plotting.animation(run, ARM, max_frames=3)
    assert "<img" in anim.to_jshtml()
    assert made == []
    assert type(anim.ik_figure.figure.canvas) is FigureCanvasAgg
    with Image.open(path) as im:
        assert im.n_frames >= 3


def test_export_of_a_live_widget_figure_keeps_its_axes(tmp_path):
    """Widget figures cache their static parts; the exported copy must draw them itself."""
    from planar_arm import widgets
    path = plotting.export(widgets.ik_explorer().ik_figure.figure, tmp_path / "w.png", size=(1280, 720))
    pixels = np.asarray(Image.open(path).convert("L"))
    assert pixels.shape == (720, 1280)
    assert (pixels[:, :80] < 160).sum() > 500          # the y tick labels of the arm panel



@pytest.mark.parametrize("projector", [False, True])
@pytest.mark.parametrize("width", [None, 0.67])
def test_the_legend_of_several_runs_sits_under_every_panel(projector, width):
    # Gradient descent toward (−10.5, 10) stalls at ‖e‖ ≈ 5.6 for all 500 iterations: a legend in
    # the error panel's corner had it run through it, and covered the panel once the figure narrowed.
    t = np.array([-10.5, 10.0])
    runs = [ik.newton(ARM, t, Q0, alpha=0.1), ik.gradient_descent(ARM, t, Q0)]
    assert runs[1].status == "max_iter" and runs[1].errors.min() > 1
    f = plotting.IKFigure(ARM, ("Newton", "gradient descent"), projector=projector).set_results(runs)
    if width:                                             # the projector race after a far target
        f.figure.set_size_inches(f.figure.get_size_inches() * width)
    plotting.finish(f.figure)
    f.figure.canvas.draw()
    renderer = f.figure.canvas.get_renderer()
    box = f.error_curve.legend.get_window_extent(renderer)
    assert f.figure.bbox.contains(box.x0, box.y0) and f.figure.bbox.contains(box.x1, box.y1)
    for ax in f.axes:                                     # below every panel and its tick labels
        assert box.y1 <= ax.get_tightbbox(renderer).y0 + 1, f"the legend overlaps {ax.get_title()!r}"
    assert [t.get_text() for t in f.error_curve.legend.get_texts()] == ["Newton", "gradient descent"]


def test_one_error_curve_has_no_legend_and_fills_the_height():
    f = plotting.IKFigure(ARM, ("",)).set_results([ik.newton(ARM, T, Q0, alpha=0.1)])
    assert f.error_curve.legend is None and not f.figure.legends
    assert f.axes[-1].get_ylim() == (1e-8, 100.0)   # the decade below tol/20; the decade above 2‖e0‖ = 19
    assert 1e-6 in f.axes[-1].get_yticks()                  # tol's decade is labelled


def test_the_error_axis_reaches_below_the_last_error_of_a_fast_run():
    # Newton with α = 1 ends far below tol: 1.6e-7 from the sheet's start, 1.1e-8 for the pose
    # (5, 10, 5°). The axis must show the last iterate's dot, not stop just below tol: the first
    # stays above 1e-8, the decade below tol/20; the second needs the round-off floor 1e-16.
    runs = [ik.newton(ARM, T, Q0), ik.newton(ARM, [5.0, 10.0, np.radians(5.0)], Q0)]
    f = plotting.IKFigure(ARM, ("",))
    for r, expected in zip(runs, (1e-8, 1e-16)):
        bottom, top = f.set_results([r]).axes[-1].get_ylim()
        assert bottom == expected and bottom <= r.errors.min() / 3 and top >= 2 * r.errors.max()
        assert 1e-6 in f.axes[-1].get_yticks()               # tol's decade is labelled
    slow = ik.newton(ARM, T, Q0, alpha=0.1)
    assert f.set_results([slow]).axes[-1].get_ylim() == (1e-8, 100.0)


def test_the_tolerance_line_is_labelled_and_follows_tol():
    f = plotting.IKFigure(ARM, ("",)).set_results([ik.newton(ARM, T, Q0, tol=1e-4)])
    label = f.error_curve.tol_label
    assert label.get_text() == "tol"
    assert label.get_position()[1] == 1e-4 == f.error_curve.tol_line.get_ydata()[0]
    assert label in f.static                                   # drawn once, with the cached axes


# Machado, Oliveira and Fernandes (2009), severity 1, on linear RGB.
DICHROMACY = {"deuteranopia": [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413],
                               [-0.011820, 0.042940, 0.968881]],
              "protanopia": [[0.152286, 1.052583, -0.204868], [0.114503, 0.786281, 0.099216],
                             [-0.003882, -0.048116, 1.051998]]}


def linear(rgb):
    """sRGB in [0, 1] to linear light."""
    return np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)


def cielab(rgb):
    """CIE L*a*b* (D65) of sRGB colours in [0, 1], shape (n, 3)."""
    xyz = linear(rgb) @ np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722],
                             [0.0193, 0.1192, 0.9505]]).T / [0.95047, 1.0, 1.08883]
    f = np.where(xyz > 0.008856, np.cbrt(xyz), 7.787 * xyz + 16 / 116)
    return np.stack([116 * f[:, 1] - 16, 500 * (f[:, 0] - f[:, 1]), 200 * (f[:, 1] - f[:, 2])], axis=1)


@pytest.mark.parametrize("vision", DICHROMACY)
def test_a_basin_map_tells_its_labels_apart_without_red_green(vision):
    """Every two labels (and the failure view's converged grey) at least 15 ΔE apart as a
    dichromat sees them; grey "stuck at a limit" and purple "stalled" were 8 apart."""
    from matplotlib.colors import to_rgb
    from planar_arm.plotting.lab import LABEL_COLOURS
    from planar_arm.plotting.theme import LIGHT
    rgb = np.array([to_rgb(c) for c in (*LABEL_COLOURS, LIGHT)])
    seen = np.clip(linear(rgb) @ np.array(DICHROMACY[vision]).T, 0, 1)       # linear light
    seen = np.where(seen <= 0.0031308, 12.92 * seen, 1.055 * seen ** (1 / 2.4) - 0.055)   # to sRGB
    lab = cielab(seen)
    gaps = np.linalg.norm(lab[:, None] - lab[None], axis=-1)[np.triu_indices(len(lab), 1)]
    assert gaps.min() >= 15, gaps.min()


@pytest.mark.filterwarnings("ignore:Passing unrecognized arguments to super\\(Toolbar\\)")   # ipympl's pyplot
@pytest.mark.parametrize("projector", [False, True])
def test_a_notebooks_own_plot_grows_with_projector_mode_and_styles_its_legend(projector):
    """Projector mode's fonts in a plot of the plain size ran the 05 and 02 titles into each
    other and off the edge, under legends fixed at 8 pt."""
    import matplotlib.pyplot as plt
    plotting.set_projector(projector)
    try:
        fig, (left, right) = plotting.subplots(1, 2, figsize=(9, 3.8))
        right.plot([0, 1], label="a curve")
        right.legend()
        plotting.theme.style_axes(right)
        s = plotting.style()
        assert_allclose(fig.get_size_inches(), (10.6, 3.8 * 10.6 / 9) if projector else (9, 3.8))
        assert right.get_legend().get_texts()[0].get_fontsize() == 0.85 * s.font
        assert fig.get_layout_engine() is not None
        narrow, _ = plotting.subplots(figsize=(6, 3.5))         # room to grow by the whole scale
        assert_allclose(narrow.get_size_inches(), np.multiply((6, 3.5), s.scale))
        with pytest.raises(ValueError, match="figsize must be"):
            plotting.subplots(figsize=(9, -1))
    finally:
        plotting.set_projector(False)
        plt.close("all")


@pytest.mark.parametrize("projector", [False, True])
def test_the_iteration_axis_keeps_its_numbers_inside_when_the_cap_grows(projector):
    """The layout is made for the first run (k up to 200); a run of 2000 iterations put '2000'
    at the right edge, cut off in projector mode."""
    short = ik.newton(ARM, T, Q0, alpha=0.1)
    long = ik.newton(ARM, T, Q0, alpha=1e-4, max_iter=2000)
    fig = plotting.IKFigure(ARM, ("",), projector=projector).set_results([short])
    plotting.finish(fig.figure)
    fig.set_results([long]).show(long.nit)
    renderer = fig.figure.canvas.get_renderer()
    fig.figure.draw(renderer)
    right = max(t.get_window_extent(renderer).x1 for t in fig.error_curve.ax.get_xticklabels()
                if t.get_visible() and t.get_text())
    assert right <= fig.figure.bbox.x1, f"a tick number ends at {right:.0f} px of {fig.figure.bbox.x1:.0f}"


@pytest.mark.parametrize("given", ["abc", 5, None, (), [1, 2]])
def test_wrong_maps_or_sweeps_are_quoted_as_given(given):
    for plot, name in ((plotting.plot_basins, "maps"), (plotting.plot_sweep, "sweeps")):
        with pytest.raises(ValueError, match=f"{name} must be a .* non-empty sequence of them, got "
                                             + re.escape(repr(given))):
            plot(given)


def test_family_paths_mark_the_iterates_and_not_where_they_cross_the_seam():
    r = ik.gradient_descent(PS05_ARM, (21, 5), sheet.q0())     # out of reach: it wanders across ±180°
    fam = plotting.plot_family((21, 5), [r])
    for line, col in zip(fam.paths[0], (1, 0)):
        xs, ys = line.get_data()
        marked = np.column_stack([xs, ys])[line.get_markevery()]
        expected = np.column_stack([r.qs[:, 2], np.degrees(ik.wrap_angle(r.qs[:, col]))])
        assert len(xs) > len(r.qs)                                 # the path does cross the seam
        assert_allclose(marked, expected, atol=1e-9)


def test_a_pose_targets_heading_is_drawn_in_no_runs_colour_and_long_enough_to_see():
    from planar_arm.plotting import theme
    ax = plotting.new_figure(offscreen=True).subplots()
    heading = plotting.TargetArtist(ax, [5, 10, np.radians(60)]).heading
    (x0, x1), (y0, y1) = heading.get_data()
    assert np.hypot(x1 - x0, y1 - y0) >= 4 and np.degrees(np.arctan2(y1 - y0, x1 - x0)) == pytest.approx(60)
    runs = {to_hex(c) for c in [*theme.METHOD_COLOURS.values(), *theme.OTHER_RUNS]}
    assert to_hex(heading.get_color()) not in runs


@pytest.mark.parametrize("target", [T, (1.0, 17.55)])
def test_the_targets_star_leaves_the_layout_alone(target):
    """The star reaches past the axes' edge (whole at the sliders' ends) but takes no part in
    constrained layout: on the edge it would push the axes in; outside the limits, where 04's zoom
    leaves t = (5, 10), an unclipped star collapsed the axes (with a warning)."""
    def positions(target):
        fig = plotting.new_figure((9, 4.5), offscreen=True)
        fig.set_layout_engine("constrained")
        axes = fig.subplots(1, 2)
        for ax in axes:
            if target is not None:
                plotting.TargetArtist(ax, target)
            ax.set(xlim=(-0.3, 1.0), ylim=(16.9, 18.2), xticks=[], yticks=[])     # no labels beyond the axes
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            fig.canvas.draw()
        return [ax.get_position().bounds for ax in axes]

    assert_allclose(positions(target), positions(None))


@pytest.mark.parametrize("max_iter, last", [(1, 1), (5, 5), (153, 150)])
def test_the_error_axis_numbers_a_short_runs_last_iteration(max_iter, last):
    ax = plotting.new_figure(offscreen=True).subplots()
    curve = plotting.ErrorCurve(ax)
    curve.set_result(ik.newton(PS05_ARM, [5, 10], sheet.q0(), alpha=0.1, max_iter=max_iter))
    assert ax.get_xticks().max() == last


@pytest.mark.filterwarnings("ignore:Passing unrecognized arguments to super\\(Toolbar\\)")   # ipympl's pyplot
def test_projector_mode_thickens_a_notebook_plots_default_lines_and_restores_them():
    import matplotlib.pyplot as plt
    try:
        plotting.set_projector(True)
        line, = plotting.subplots()[1].plot([0, 1], [0, 1])
        assert line.get_linewidth() > 2 and line.get_markersize() > 6
    finally:
        plotting.set_projector(False)
    line, = plotting.subplots()[1].plot([0, 1], [0, 1])
    assert (line.get_linewidth(), line.get_markersize()) == (1.5, 6.0)
    plt.close("all")
