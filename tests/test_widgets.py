"""The widget factories, headless: build each, move sliders by setting .value, read what is drawn."""
import io
import re

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from numpy.testing import assert_allclose
from PIL import Image

from planar_arm import PS05_ARM, ik, plotting, sheet, widgets

ARM = PS05_ARM
Q0 = ARM.from_degrees(sheet.Q0_DEG)


def pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).astype(int)


def png_size(data):
    return Image.open(io.BytesIO(data)).size


@pytest.fixture
def ik_w():
    return widgets.ik_explorer()


# ---- forward kinematics -------------------------------------------------------------
def test_fk_explorer_at_the_sheets_start_points_straight_up():
    w = widgets.fk_explorer()
    assert_allclose(w.arm_artist.end_point, [0, 18], atol=1e-12)
    assert_allclose(w.arm_artist.links.get_xydata()[1], [0, 10], atol=1e-12)  # the elbow
    assert "18" in w.numbers.value and "90°" in w.numbers.value
    assert [s.description for s in w.sliders.values()] == ["α1 (°)", "α2 (°)", "l2"]
    assert (w.sliders["l2"].min, w.sliders["l2"].max) == (5, 10)


@pytest.mark.parametrize("q_deg", [(30, 50, 6.5), (-120, 170, 10), (0, -90, 5)])
def test_fk_explorer_draws_K_of_the_slider_values(q_deg):
    w = widgets.fk_explorer()
    for name, v in zip(("a1", "a2", "l2"), q_deg):
        w.sliders[name].value = v
    q = ARM.from_degrees(q_deg)
    assert_allclose(w.q, q)
    assert_allclose(w.arm_artist.end_point, ARM.position(q), atol=1e-9)
    assert_allclose(w.arm_artist.gripper.get_xydata()[1:3].mean(0), ARM.position(q), atol=1e-9)
    x, y = ARM.position(q)
    product = ARM.frames(q)[-1]
    assert widgets._number(x) in w.numbers.value and widgets._number(y) in w.numbers.value
    assert all(widgets._number(v) in w.matrices.value for v in product.ravel())
    assert f"R(α2 = {widgets._number(q_deg[1])}°)" in w.matrices.value and "T(10)" in w.matrices.value


def test_fk_explorer_l2_slider_is_held_in_its_limits_and_the_prismatic_travel_is_drawn():
    w = widgets.fk_explorer()
    w.sliders["l2"].value = 12.0
    assert w.sliders["l2"].value == 10.0
    assert_allclose(w.arm_artist.end_point, [0, 20], atol=1e-12)
    band = w.arm_artist.travel.get_xydata()
    assert_allclose(band[:2], [[0, 15], [0, 20]], atol=1e-12)  # l2 ∈ [5, 10] beyond the elbow (0, 10)


def test_fk_explorer_frames_toggle_and_label_coinciding_frames_once():
    w = widgets.fk_explorer()
    labels = [t.get_text() for t in w.arm_artist.frame_labels]
    assert labels == ["F0", "F1", "F2 = F3", "", "F4"]  # at α2 = 0 frames 2 and 3 are one
    w.show_frames.value = False
    assert not w.arm_artist.frame_x.get_visible()
    w.sliders["a2"].value = 40
    w.show_frames.value = True  # hidden frames are brought up to date when shown again
    assert [t.get_text() for t in w.arm_artist.frame_labels] == ["F0", "F1", "F2", "F3", "F4"]
    assert_allclose(w.arm_artist.frame_x.get_segments()[-1][0], ARM.position(w.q), atol=1e-12)


def test_fk_explorer_rejects_a_start_outside_the_limits():
    with pytest.raises(ValueError, match="q0_deg.*l2 = 12"):
        widgets.fk_explorer(q0_deg=(90, 0, 12))
    with pytest.raises(ValueError, match="q0_deg"):
        widgets.fk_explorer(q0_deg=(90, 0))


# ---- the Jacobian -------------------------------------------------------------------
def test_jacobian_explorer_draws_the_columns_and_the_ellipse_of_J():
    w = widgets.jacobian_explorer()
    w.sliders["a1"].value, w.sliders["a2"].value = 40, -60
    q = w._joints()
    J = ARM.jacobian(q)
    assert_allclose(w.J, J)
    v = w.velocity
    assert_allclose(np.column_stack([v.arrows.U, v.arrows.V]), J.T)
    assert_allclose(v.arrows.get_offsets(), np.repeat(ARM.position(q)[None], 3, 0))
    ring = v.ellipse.get_xydata() - ARM.position(q)
    radii = np.linalg.norm(ring, axis=1)
    S = np.linalg.svd(J, compute_uv=False)
    assert_allclose([radii.max(), radii.min()], v.scale * S, rtol=2e-3)
    assert "full rank 2" in w.status.value
    assert widgets._number(S[0]) in w.numbers.value


def test_jacobian_explorer_warns_near_the_pose_singularity():
    w = widgets.jacobian_explorer(pose=True)
    assert w.J.shape == (3, 3) and "full rank 3" in w.status.value
    w.sliders["a2"].value = 90
    assert "close to singular" in w.status.value
    assert w.svd.S[-1] < 1e-9 * w.svd.S[0]
    w.pose.value = False
    assert w.J.shape == (2, 3) and "full rank 2" in w.status.value


# ---- inverse kinematics -------------------------------------------------------------
def test_ik_explorer_defaults_are_the_sheets_newton_run(ik_w):
    r = ik_w.result
    assert (r.method, r.alpha, r.nit, r.status) == ("newton", 0.1, 153, "converged")
    assert_allclose(r.qs[0], Q0)
    assert_allclose(r.target, sheet.TARGET)
    assert "converged in 153 iterations" in ik_w.status.value
    assert ik_w.play.max == ik_w.sliders["k"].max == 153
    assert ik_w.sliders["k"].value == 153
    assert len(ik_w.iterates.path.get_xdata()) == r.nit + 1
    assert_allclose(ik_w.iterates.path.get_xydata(), r.positions)
    assert_allclose(ik_w.target_artist.marker.get_xydata()[0], sheet.TARGET)
    assert ik_w.sliders["x"].continuous_update is False and ik_w.sliders["k"].continuous_update is True
    assert ik_w.sliders["alpha"].value == pytest.approx(0.1)


@pytest.mark.parametrize("k", [0, 1, 20, 153])
def test_ik_explorer_iteration_slider_shows_q_k(ik_w, k):
    ik_w.sliders["k"].value = k
    r = ik_w.result
    assert_allclose(ik_w.arm_artist.end_point, ARM.position(r.qs[k]), atol=1e-9)
    assert len(ik_w.iterates.trail.get_xdata()) == k + 1
    assert len(ik_w.iterates.ghost_lines.get_segments()) == min(k, ik_w.iterates.ghosts)
    assert_allclose(ik_w.error_curve.markers[0].get_xydata()[0], [k, r.errors[k]])
    a1, a2, l2 = ARM.to_degrees(r.qs[k])
    assert widgets._number(a1) in ik_w.table.value and widgets._number(l2) in ik_w.table.value
    if k < r.nit:
        assert widgets._number(ARM.to_degrees(r.dqs[k])[0]) in ik_w.table.value
    else:
        assert "—" in ik_w.table.value  # no step after the last iterate
    assert f"k = {k}" == ik_w.ik_figure.labels[0].get_text()


def test_ik_explorer_first_step_matches_the_sheet(ik_w):
    ik_w.sliders["k"].value = 0
    dq = ARM.to_degrees(ik.newton_step(ARM.jacobian(Q0), np.subtract(sheet.TARGET, (0, 18))))
    assert_allclose(dq[:2], [-13.290, -5.907], atol=1e-3)
    assert widgets._number(dq[0]) in ik_w.table.value


def test_ik_explorer_resolves_on_every_heavy_control(ik_w):
    ik_w.sliders["alpha"].value = 1.0
    assert ik_w.result.alpha == 1.0 and ik_w.result.nit <= 12 and ik_w.play.max == ik_w.result.nit
    ik_w.sliders["y"].value = 4.0
    assert_allclose(ik_w.result.target, [5, 4])
    assert_allclose(ik_w.target_artist.marker.get_xydata()[0], [5, 4])
    ik_w.sliders["l2"].value = 6.0
    assert_allclose(ik_w.result.qs[0], ARM.from_degrees([90, 0, 6]))
    ik_w.sliders["max_iter"].value = 3
    assert ik_w.result.nit == 3 and ik_w.result.status == "max_iter"
    assert "iteration cap reached" in ik_w.status.value and ik_w.play.max == 3


def test_ik_explorer_method_change_takes_the_sheets_step_size(ik_w):
    ik_w.method.value = "gradient"
    assert ik_w.sliders["alpha"].value == pytest.approx(sheet.ALPHA_GRADIENT)
    assert (ik_w.result.method, ik_w.result.nit) == ("gradient", 42)
    assert ik_w.inverse.disabled
    assert_allclose(ARM.to_degrees(ik_w.result.qs[1])[[0, 2]], [38.43, 7.92], atol=5e-3)
    ik_w.method.value = "newton"
    assert (ik_w.result.nit, ik_w.inverse.disabled) == (153, False)


def test_ik_explorer_out_of_reach_says_so(ik_w):
    ik_w.sliders["x"].value = 21.0
    assert ik_w.result.status == "out_of_reach"
    assert "out of reach" in ik_w.status.value
    assert ik_w.play.max == ik_w.result.nit
    assert len(ik_w.iterates.path.get_xdata()) == ik_w.result.nit + 1


def test_ik_explorer_keeps_the_last_good_drawing_when_a_combination_is_invalid(ik_w):
    before, end = ik_w.result, ik_w.arm_artist.end_point.copy()
    ik_w.inverse.value = "inv"  # J is 2×3: no plain inverse
    assert ik_w.result is before
    assert "needs a square Jacobian" in ik_w.status.value and "last valid state" in ik_w.status.value
    assert_allclose(ik_w.arm_artist.end_point, end)
    ik_w.inverse.value = "svd"
    assert ik_w.result is not before and ik_w.result.inverse == "svd" and ik_w.result.success


def test_no_event_handler_raises_into_the_notebook(ik_w, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("solver exploded")
    monkeypatch.setattr(ik, "solve", broken)
    before = ik_w.result
    ik_w.sliders["x"].value = 1.0
    assert "solver exploded" in ik_w.status.value and ik_w.result is before


def test_ik_explorer_pose_and_the_singular_start():
    w = widgets.ik_explorer(pose=True)
    assert w.result.pose and w.result.success and "theta" in w.sliders
    w.sliders["theta"].value = 20
    assert_allclose(w.result.target[2], np.radians(20))
    w.sliders["a2"].value = 90  # det J = l1 cos α2 = 0
    assert w.result.status == "singular" and "singular Jacobian" in w.status.value
    assert w.play.max == 1 and w.result.nit == 0  # a slider needs max > min; k stays 0
    assert "theta" not in widgets.ik_explorer().sliders


@pytest.mark.parametrize("kwargs, name", [
    ({"method": "newtn"}, "method"), ({"alpha": 0}, "alpha"), ({"alpha": 5.0}, "alpha"),
    ({"max_iter": 0}, "max_iter"), ({"target": (1, 2, 3)}, "target"), ({"target": (40, 0)}, "x"),
    ({"q0_deg": (90, 0, 4)}, "l2"), ({"inverse": "inv"}, "inverse"), ({"inverse": "lu"}, "inverse"),
])
def test_ik_explorer_rejects_bad_arguments_naming_them(kwargs, name):
    with pytest.raises(ValueError, match=name):
        widgets.ik_explorer(**kwargs)


# ---- the race -----------------------------------------------------------------------
def test_race_steps_both_runs_with_one_play():
    w = widgets.race()
    newton, gradient = w.results
    assert (newton.method, newton.nit, gradient.method, gradient.nit) == ("newton", 153, "gradient", 42)
    assert w.play.max == 153
    assert "Newton: converged in 153" in w.status.value and "gradient descent: converged in 42" in w.status.value
    w.sliders["k"].value = 30
    assert_allclose(w.arm_artists[0].end_point, ARM.position(newton.qs[30]), atol=1e-9)
    assert_allclose(w.arm_artists[1].end_point, ARM.position(gradient.qs[30]), atol=1e-9)
    w.sliders["k"].value = 100
    assert_allclose(w.arm_artists[1].end_point, ARM.position(gradient.qs[42]), atol=1e-9)
    assert w.ik_figure.labels[1].get_text() == "k = 42 (done)"
    w.sliders["alpha_newton"].value = 1.0
    assert w.results[0].nit <= 12 and w.play.max == 42


# ---- persistence, drawing, display --------------------------------------------------
@pytest.mark.parametrize("factory, events", [
    (widgets.fk_explorer, [("a1", 10), ("l2", 6)]),
    (widgets.jacobian_explorer, [("a2", 70), ("l2", 9)]),
    (widgets.ik_explorer, [("x", 3.0), ("k", 5), ("alpha", 1.0)]),
    (widgets.race, [("y", 6.0), ("k", 7)]),
])
def test_figures_and_artists_persist_across_events(factory, events):
    w = factory()
    fig, canvas, view = w.figure, w.figure.canvas, w.view.widget
    children = [list(ax.get_children()) for ax in fig.axes]
    for key, value in events:
        w.sliders[key].value = value
    assert w.figure is fig and w.figure.canvas is canvas and w.view.widget is view
    assert [list(ax.get_children()) for ax in fig.axes] == children
    assert view in w.children[0].children or view in w.children


def test_headless_view_is_a_png_image_refreshed_on_events(ik_w):
    view = ik_w.view
    assert view.mode == "image" and isinstance(view.widget, widgets.widgets.Image)
    first = view.widget.value
    assert first[:8] == b"\x89PNG\r\n\x1a\n"
    assert png_size(first) == tuple(int(round(v)) for v in ik_w.figure.get_size_inches() * ik_w.figure.dpi)
    ik_w.sliders["k"].value = 3
    assert view.widget.value != first


def test_static_background_gives_the_same_picture_as_a_plain_draw():
    r = ik.solve(ARM, sheet.TARGET, Q0, "newton", 0.1)

    def figure(cached):
        f = plotting.IKFigure(ARM, ("Newton",))
        f.set_result(r)
        plotting.finish(f.figure, f.static) if cached else plotting.freeze_layout(f.figure)
        return f

    cached, plain = figure(True), figure(False)
    for f in (cached, plain):
        pixels(f.figure)
        f.show(40)
    differ = np.any(pixels(cached.figure) != pixels(plain.figure), axis=-1)
    assert differ.mean() < 0.005  # only where a moving line crosses an axis line
    for f in (cached, plain):  # new limits (a zoom) must redraw the cached parts
        f.axes[0].set_xlim(-5, 12)
    differ = np.any(pixels(cached.figure) != pixels(plain.figure), axis=-1)
    assert differ.mean() < 0.005


def test_projector_mode_enlarges_figures_fonts_and_controls():
    plain = widgets.ik_explorer()
    plotting.set_projector(True)
    try:
        big = widgets.ik_explorer()
    finally:
        plotting.set_projector(False)
    ratio = big.figure.get_size_inches() / plain.figure.get_size_inches()
    assert_allclose(ratio, plotting.PROJECTOR.scale)
    assert big.figure.axes[0].title.get_fontsize() > 1.5 * plain.figure.axes[0].title.get_fontsize()
    assert big.arm_artist.links.get_linewidth() > plain.arm_artist.links.get_linewidth()
    assert "planar-arm-projector" in big._dom_classes and "<style>" in big.children[0].value
    assert big.sliders["x"].layout.width == plotting.PROJECTOR.widget_width
    assert widgets.fk_explorer(projector=True).figure.get_size_inches()[0] > 7
    with pytest.raises(ValueError, match="on"):
        plotting.set_projector("yes")


# ---- static exports -----------------------------------------------------------------
def test_animation_subsamples_the_iterates_and_plays_as_html():
    r = ik.solve(ARM, sheet.TARGET, Q0, "newton", 0.1)
    anim = plotting.animation(r, ARM, max_frames=6)
    frames = list(anim.new_frame_seq())
    assert frames[0] == 0 and frames[-1] == 153 and len(frames) == 6
    html = anim.to_jshtml()
    assert html.count("data:image/png;base64") == 6
    assert_allclose(anim.ik_figure.arm_artists[0].end_point, ARM.position(r.q), atol=1e-9)


def test_save_gif_writes_the_frames(tmp_path):
    r = ik.solve(ARM, sheet.TARGET, Q0, "gradient", 0.01)
    path = plotting.save_gif(r, ARM, tmp_path / "gd.gif", max_frames=3, hold=1, dpi=30)
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames >= 3  # identical held frames may be merged
        assert gif.size == (210, 102)  # the 7.0 × 3.4 in figure at 30 dpi


def test_static_mode_shows_an_offline_animation(monkeypatch):
    """For the static site (PLANAR_ARM_STATIC=1) the IK widgets display a jshtml player."""
    from planar_arm import widgets
    race = widgets.race()
    assert "application/vnd.jupyter.widget-view+json" in race._repr_mimebundle_()
    monkeypatch.setenv("PLANAR_ARM_STATIC", "1")
    bundle = race._repr_mimebundle_()
    assert set(bundle) == {"text/html", "text/plain"}
    frames = set(re.findall(r'frames\[(\d+)\] = "data:image/png', bundle["text/html"]))
    assert 10 < len(frames) <= 40
    assert len(bundle["text/html"]) < 3_000_000
    assert "converged" in bundle["text/plain"]
