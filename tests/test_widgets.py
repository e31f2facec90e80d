"""The widget factories, headless: build each, move sliders by setting .value, read what is drawn."""
import base64
import html
import io
import re

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from PIL import Image

from planar_arm import (PS05_ARM, Arm, closed_form, convergence, deg, ik, link, pinv, plotting, prismatic, revolute,
                        sheet, widgets)

ARM = PS05_ARM
Q0 = ARM.from_degrees(sheet.Q0_DEG)


def pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).astype(int)


def png_size(data):
    return Image.open(io.BytesIO(data)).size


def status_text(w):
    """The status line's text as the reader sees it: one line of text per line, tags dropped."""
    return html.unescape(re.sub(r"<[^>]+>", "", w.status.value.replace("</div>", "\n")))


def status_lines(w):
    """Each line of the status as (its colour, its text as seen)."""
    lines = re.findall(r'<div style="color:([^"]+)">(.*?)</div>', w.status.value)
    return [(color, html.unescape(re.sub(r"<[^>]+>", "", text))) for color, text in lines]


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
    assert widgets.number(x) in w.numbers.value and widgets.number(y) in w.numbers.value
    assert all(widgets.number(v) in w.matrices.value for v in product.ravel())
    assert f"R(α2 = {widgets.number(q_deg[1])}°)" in w.matrices.value and "T(10)" in w.matrices.value


def test_a_matrix_is_drawn_in_square_brackets_not_between_bars():
    """Bars either side, as the tables had, are how a determinant is written."""
    html = widgets.matrix_html(np.arange(6).reshape(2, 3), "M", head=["a", "b", "c"], rows=["x", "y"])
    rows = re.findall(r"<tr>(.*?)</tr>", html)
    cells = [re.findall(r"<t([dh])(?: style=\"([^\"]*)\")?>([^<]*)</t[dh]>", r) for r in rows]
    assert [len(r) for r in cells] == [6, 6, 6]         # heading (or blank), bracket, 3 numbers, bracket
    for i, row in enumerate(cells[1:]):
        (_, left, _), numbers, (_, right, _) = row[1], row[2:5], row[5]
        assert [n[2] for n in numbers] == [str(3 * i + j) for j in range(3)]
        assert not any("border" in n[1] for n in numbers)
        assert "border-left:2px" in left and "border-right:2px" in right
        for edge in (left, right):          # the ticks: at the top of the first row, the bottom of the last
            assert ("border-top" in edge, "border-bottom" in edge) == (i == 0, i == 1)


def test_fk_explorer_l2_slider_is_held_in_its_limits_and_the_prismatic_travel_is_drawn():
    w = widgets.fk_explorer()
    w.sliders["l2"].value = 12.0
    assert w.sliders["l2"].value == 10.0
    assert_allclose(w.arm_artist.end_point, [0, 20], atol=1e-12)
    band = w.arm_artist.travel.get_xydata()
    assert_allclose(band[:2], [[0, 15], [0, 20]], atol=1e-12)  # l2 ∈ [5, 10] beyond the elbow (0, 10)


@pytest.mark.parametrize("l2, on_slider", [(5 - 1e-12, 5), (10 + 1e-12, 10)])
def test_a_start_on_a_limit_up_to_round_off_is_taken_as_the_arm_takes_it(l2, on_slider):
    """arm.check accepts l2 a hair outside [5, 10]; the slider refused it ("l2 = 5 is outside [5, 10]")."""
    assert widgets.fk_explorer(q0_deg=(0, 0, l2)).sliders["l2"].value == on_slider
    assert widgets.ik_explorer(q0_deg=(0, 0, l2)).result.qs[0, 2] == on_slider


def test_fk_explorer_frames_toggle_and_label_coinciding_frames_once():
    w = widgets.fk_explorer()
    labels = [t.get_text() for t in w.arm_artist.frame_labels]
    assert labels == ["F0, F1", "", "F2 = F3", "", "F4"]  # one label an origin; at α2 = 0 F2 is F3
    w.show_frames.value = False
    assert not w.arm_artist.frame_x.get_visible()
    w.sliders["a2"].value = 40
    w.show_frames.value = True  # hidden frames are brought up to date when shown again
    assert [t.get_text() for t in w.arm_artist.frame_labels] == ["F0, F1", "", "F2, F3", "", "F4"]
    assert_allclose(w.arm_artist.frame_x.get_segments()[-1][0], ARM.position(w.q), atol=1e-12)


@pytest.mark.parametrize("projector", [False, True])
@pytest.mark.parametrize("q_deg", [(90, 0, 8), (30, 45, 7), (0, 180, 10), (90, 0, 5), (0, -180, 5), (0, 0, 10)])
def test_fk_explorer_frame_labels_keep_off_the_arm(q_deg, projector):
    w = widgets.fk_explorer(q0_deg=q_deg, projector=projector)
    w.figure.canvas.draw()
    renderer, ax = w.figure.canvas.get_renderer(), w.arm_artist.ax
    along = np.linspace(0, 1, 100)[:, None, None]   # points along the link, sleeve, rod, l2's travel, gripper
    points = []
    a = w.arm_artist
    for line in (a.links, a.sleeves, a.rods, a.travel, a.gripper):
        xy = ax.transData.transform(line.get_xydata())
        points.append((xy[:-1] + along * (xy[1:] - xy[:-1])).reshape(-1, 2))
    x, y = np.concatenate(points).T
    inside = ax.get_window_extent(renderer)
    for text in w.arm_artist.frame_labels:
        if text.get_text():
            box = text.get_window_extent(renderer)
            on = (x > box.x0) & (x < box.x1) & (y > box.y0) & (y < box.y1)
            assert not on.any(), f"{text.get_text()!r} lies on the arm at q = {q_deg}"
            assert inside.x0 <= box.x0 and box.x1 <= inside.x1, f"{text.get_text()!r} leaves the axes"


def test_fk_explorer_names_its_frames_as_the_figure_does():
    """The checkbox says F0…F4 for the sheet's arm, as the figure labels them (it said F0…Fm)."""
    assert widgets.fk_explorer().show_frames.description == "frames F0…F4"
    short = Arm(revolute("a"), link(5.0))
    assert widgets.fk_explorer(short, q0_deg=[0]).show_frames.description == "frames F0…F2"


def test_fk_explorer_says_what_went_wrong_until_the_next_good_event():
    w = widgets.fk_explorer()
    assert status_text(w).strip() == ""
    w.sliders["a1"].value = np.nan                      # (code can set it; the slider cannot)
    assert "q_deg must be finite" in status_text(w) and "last valid state" in status_text(w)
    w.sliders["a1"].value = 30.0
    assert status_text(w).strip() == ""
    assert_allclose(w.arm_artist.end_point, PS05_ARM.position(deg(30, 0, 8)), atol=1e-12)


def test_fk_explorer_rejects_a_start_outside_the_limits():
    with pytest.raises(ValueError, match="q0_deg.*l2 = 12"):
        widgets.fk_explorer(q0_deg=(90, 0, 12))
    with pytest.raises(ValueError, match="q0_deg"):
        widgets.fk_explorer(q0_deg=(90, 0))
    with pytest.raises(ValueError, match=r"^q0_deg must have shape \(3,\), got \(1, 3\)$"):
        widgets.fk_explorer(q0_deg=[[90, 0, 8]])


# ---- the Jacobian -------------------------------------------------------------------
def test_jacobian_explorer_draws_the_columns_and_the_ellipse_of_J():
    w = widgets.jacobian_explorer()
    w.sliders["a1"].value, w.sliders["a2"].value = 40, -60
    q = w.controls.q(ARM)
    J = ARM.jacobian(q)
    assert_allclose(w.J, J)
    v = w.velocity
    assert_allclose(np.column_stack([v.arrows.U, v.arrows.V]), (J * [0.5, 0.5, 2.5]).T)
    assert_allclose(v.arrows.get_offsets(), np.repeat(ARM.position(q)[None], 3, 0))
    ring = v.ellipse.get_xydata() - ARM.position(q)
    radii = np.linalg.norm(ring, axis=1)
    S = np.linalg.svd(J, compute_uv=False)
    assert_allclose([radii.max(), radii.min()], v.scale * S, rtol=2e-3)
    assert "full rank 2" in status_text(w)
    assert widgets.number(S[0]) in w.numbers.value


def test_jacobian_explorer_shows_the_prismatic_column_and_stays_in_the_axes():
    # At s = 0.5 the l2 column, a unit vector, was half a unit long: hidden under the gripper.
    w = widgets.jacobian_explorer(q0_deg=(90, 0, 10))          # stretched out: l2's arrow points up
    v, ax = w.velocity, w.arm_artist.ax
    assert [t.get_text() for t in v.legend.texts] == ["∂K/∂α1 × 0.5", "∂K/∂α2 × 0.5", "∂K/∂l2 × 2.5",
                                                     "0.5 J Δq, ‖Δq‖ ≤ 1"]
    heads = v.arrows.get_offsets() + np.column_stack([v.arrows.U, v.arrows.V])
    assert_allclose(heads[2], [0, 22.5], atol=1e-12)
    pixels = np.diff(ax.transData.transform([[0, 20], [0, 22.5]]), axis=0)[0, 1]
    assert pixels > 20 and heads[:, 1].max() < ax.get_ylim()[1]


@pytest.mark.parametrize("projector", [False, True])
def test_jacobian_explorer_legend_covers_nothing_in_the_axes(projector):
    w = widgets.jacobian_explorer(projector=projector)      # at q0 the ellipse spans y = 18, x ±10
    w.figure.canvas.draw()
    renderer = w.figure.canvas.get_renderer()
    legend, axes = w.velocity.legend.get_window_extent(renderer), w.arm_artist.ax.get_window_extent(renderer)
    assert legend.y1 < axes.y0 and w.figure.bbox.contains(legend.x0, legend.y0)


def test_jacobian_explorer_arrows_are_coloured_apart_from_the_arm():
    w = widgets.jacobian_explorer()
    arrows = {tuple(c) for c in w.velocity.arrows.get_facecolor()}
    a = w.arm_artist
    arm = {tuple(matplotlib.colors.to_rgba(line.get_color())) for line in (a.links, a.rods, a.sleeves, a.gripper)}
    assert len(arrows) == ARM.n and not arrows & arm       # the α2 arrow was the rod's orange


def test_jacobian_explorer_warns_near_the_pose_singularity():
    w = widgets.jacobian_explorer(pose=True)
    assert w.J.shape == (3, 3) and "full rank 3" in status_text(w)
    w.sliders["a2"].value = 89                       # full rank, σ3/σ1 ≈ 1.5e-4
    assert "close to singular: σ3 = 0.0021 ≈ 0" in status_text(w)
    ratio = f"{w.svd.S[-1] / w.svd.S[0]:.3g}"        # the status line and the numbers beside it: one name
    assert f"σ3/σ1 = {ratio}" in status_text(w) and f"σ<sub>3</sub>/σ<sub>1</sub> = {ratio}" in w.numbers.value
    assert "σ<sub>3</sub> = 0.0021<br>" in w.numbers.value           # as the status line: not 0.002 (or 0)
    assert "would amplify errors by 6.6e+03" in status_text(w)
    w.sliders["a2"].value = 90
    assert "singular: σ3 = 0 to round-off" in status_text(w)
    assert w.svd.S[-1] < 1e-9 * w.svd.S[0]
    w.pose.value = False
    assert w.J.shape == (2, 3) and "full rank 2" in status_text(w)


def test_jacobian_explorer_calls_a_rank_deficient_J_singular_without_round_off_figures():
    w = widgets.jacobian_explorer(q0_deg=(30, 90, 7), pose=True)      # det J = l1 cos α2 = 0
    assert int(w.svd.rank) == 2 and w.svd.S[-1] < 1e-15 * w.svd.S[0]
    text = status_text(w)
    assert text.startswith("⚠ singular: σ3 = 0 to round-off (rank 2 < 3)")
    assert "J⁻¹ does not exist" in text and "J⁺ cuts that direction" in text
    u = ", ".join(widgets.number(v) for v in w.svd.U[:, -1])
    assert f"the end-effector cannot move along (x, y, θ) = ({u}), θ in radians" in text   # the lost direction
    assert not re.search(r"e[+−-]\d", text) and "close to" not in text
    assert not re.search(r"e[+−-]\d", w.numbers.value)                 # σ3/σ1 and ∏σ: 0 as well


def test_jacobian_explorer_says_the_figure_draws_the_position_rows_when_pose_is_ticked():
    w = widgets.jacobian_explorer()
    assert "rows x, y only" not in w.numbers.value
    width = max(len(line) for line in re.sub("<[^>]+>", "\n", w.numbers.value).splitlines())
    w.pose.value = True                    # the numbers are the 3×3 J's, the ellipse is the 2×3 J's
    position_sigmas = pinv.svd(ARM.jacobian(deg(90, 0, 8))).S.round(3)
    assert w.svd.S.shape == (3,) and not np.allclose(w.svd.S[:2], position_sigmas, atol=1e-3)
    assert_allclose(w.velocity.svd.S, position_sigmas, atol=5e-4)
    lines = re.sub("<[^>]+>", "\n", w.numbers.value).splitlines()
    assert "arrows and ellipse: rows x, y only" in lines and "(their σ = 19.698, 1)" in lines
    assert max(map(len, lines)) <= max(width, len(w.pose.description))  # the column does not widen
    w.pose.value = False
    assert "rows x, y only" not in w.numbers.value


def test_jacobian_explorer_pose_label_keeps_d_theta_by_dq_together():
    w = widgets.jacobian_explorer()
    assert w.pose.description == "pose (x, y, θ): J with the row ∂θ/\u2060∂q"
    assert w.pose.description.replace("\u2060", "") == "pose (x, y, θ): J with the row ∂θ/∂q"


# ---- inverse kinematics -------------------------------------------------------------
def test_ik_explorer_defaults_are_the_sheets_newton_run(ik_w):
    r = ik_w.result
    assert (r.method, r.alpha, r.nit, r.status) == ("newton", 0.1, 153, "converged")
    assert_allclose(r.qs[0], Q0)
    assert_allclose(r.target, sheet.TARGET)
    assert "converged in 153 iterations" in status_text(ik_w)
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
    assert widgets.fixed(a1) in ik_w.table.value and widgets.fixed(l2) in ik_w.table.value
    if k < r.nit:
        assert widgets.fixed(ARM.to_degrees(r.dqs[k])[0]) in ik_w.table.value
    else:
        assert "—" in ik_w.table.value  # no step after the last iterate
    cells = re.findall(r"<td[^>]*>([^<]*)</td>", ik_w.table.value)
    assert len(cells) == 2 * ARM.n and all(re.fullmatch(r"−?\d+\.\d{3}|—", c) for c in cells), cells
    assert f"k = {k}" == ik_w.ik_figure.labels[0].get_text()


def test_ik_explorer_first_step_matches_the_sheet(ik_w):
    ik_w.sliders["k"].value = 0
    dq = ARM.to_degrees(ik.newton_step(ARM.jacobian(Q0), np.subtract(sheet.TARGET, (0, 18))))
    assert_allclose(dq[:2], [-13.290, -5.907], atol=1e-3)
    assert widgets.fixed(dq[0]) in ik_w.table.value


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
    assert "iteration cap reached" in status_text(ik_w) and ik_w.play.max == 3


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
    assert "out of reach" in status_text(ik_w)
    assert ik_w.play.max == ik_w.result.nit
    assert len(ik_w.iterates.path.get_xdata()) == ik_w.result.nit + 1


def test_ik_explorer_keeps_the_last_good_drawing_when_a_combination_is_invalid(ik_w):
    before, end = ik_w.result, ik_w.arm_artist.end_point.copy()
    ik_w.inverse.value = "inv"  # J is 2×3: no plain inverse
    assert ik_w.result is before
    assert "needs a square Jacobian" in status_text(ik_w) and "last valid state" in status_text(ik_w)
    assert_allclose(ik_w.arm_artist.end_point, end)
    ik_w.inverse.value = "svd"
    assert ik_w.result is not before and ik_w.result.inverse == "svd" and ik_w.result.success


def test_no_event_handler_raises_into_the_notebook(ik_w, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("solver exploded")
    monkeypatch.setattr(ik, "solve", broken)
    before = ik_w.result
    ik_w.sliders["x"].value = 1.0
    assert "solver exploded" in status_text(ik_w) and ik_w.result is before


def test_ik_explorer_draws_the_target_whole_at_the_sliders_ends():
    """At (22, 22) the star sticks out of the arm panel's box, drawn whole, and so does a pose's
    heading pointing out of it (θ = 30°)."""
    w = widgets.ik_explorer(pose=True)
    w.sliders["x"].value, w.sliders["y"].value, w.sliders["theta"].value = 22, 22, 30
    w.figure.canvas.draw()
    target, axes, renderer = w.ik_figure.targets[0], w.ik_figure.axes[0].bbox, w.figure.canvas.get_renderer()
    star, heading = target.marker.get_window_extent(renderer), target.heading.get_tightbbox(renderer)
    assert star.x1 > axes.x1 and star.y1 > axes.y1 and heading.x1 > axes.x1 + 5
    assert target.marker.get_clip_box().contains(star.x1, star.y1) and w.figure.bbox.contains(star.x1, star.y1)


def test_ik_explorer_pose_and_the_singular_start():
    w = widgets.ik_explorer(pose=True)
    assert w.result.pose and w.result.success and "theta" in w.sliders
    w.sliders["theta"].value = 20
    assert_allclose(w.result.target[2], np.radians(20))
    w.sliders["a2"].value = 90  # det J = l1 cos α2 = 0
    assert w.result.status == "singular" and "singular Jacobian" in status_text(w)
    assert w.play.max == 1 and w.result.nit == 0  # a slider needs max > min; k stays 0
    assert w.play.disabled and w.sliders["k"].disabled           # nothing to play (Play moved k to 1)
    w.sliders["a2"].value = 0
    assert w.result.nit > 0 and not w.play.disabled and not w.sliders["k"].disabled
    assert "theta" not in widgets.ik_explorer().sliders


@pytest.mark.parametrize("kwargs, name", [
    ({"method": "newtn"}, "method"), ({"alpha": 0}, "alpha"), ({"alpha": 5.0}, "alpha"),
    ({"max_iter": 0}, "max_iter"), ({"target": (1, 2, 3)}, "target"), ({"target": (40, 0)}, r"target = \(40, 0\) is outside the target sliders' range \[-22, 22\]"),
    ({"q0_deg": (90, 0, 4)}, "l2"), ({"inverse": "inv"}, "inverse"), ({"inverse": "lu"}, "inverse"),
    ({"target": (22.0000001, 0)}, r"target = \(22.0000001, 0\) is outside"),     # not "(22, 0)" in [−22, 22]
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
    assert "Newton: converged in 153" in status_text(w) and "gradient descent: converged in 42" in status_text(w)
    w.sliders["k"].value = 30
    assert_allclose(w.arm_artists[0].end_point, ARM.position(newton.qs[30]), atol=1e-9)
    assert_allclose(w.arm_artists[1].end_point, ARM.position(gradient.qs[30]), atol=1e-9)
    w.sliders["k"].value = 100
    assert_allclose(w.arm_artists[1].end_point, ARM.position(gradient.qs[42]), atol=1e-9)
    assert w.ik_figure.labels[1].get_text() == "k = 42 (end)"
    w.sliders["alpha_newton"].value = 1.0
    assert w.results[0].nit <= 12 and w.play.max == 42


def test_race_colours_each_run_by_its_own_outcome():
    w = widgets.race(target=(-10.5, 10))          # Newton converges, gradient descent meets the cap
    newton, gradient = w.results
    assert (newton.status, gradient.status) == ("converged", "max_iter")
    ok, warn = widgets.StatusLine.KINDS["ok"][0], widgets.StatusLine.KINDS["warn"][0]
    assert status_lines(w) == [(ok, f"✓ Newton: {newton.message}"), (warn, f"⚠ gradient descent: {gradient.message}")]
    w.sliders["x"].value = 5.0                      # the sheet's target: both converge, both lines are ok
    assert [color for color, _ in status_lines(w)] == [ok, ok]


def test_family_explorer_colours_each_run_and_warns_that_nothing_can_be_drawn():
    w = widgets.family_explorer(target=(-10.5, 10))
    ok, warn = widgets.StatusLine.KINDS["ok"][0], widgets.StatusLine.KINDS["warn"][0]
    (c1, newton), (c2, gradient) = status_lines(w)
    assert (c1, c2) == (ok, warn)
    assert newton.startswith("✓ Newton: converged in 156") and "lands on the branch α2 ≥ 0" in newton
    assert gradient.startswith("⚠ gradient descent: iteration cap reached")
    w.sliders["x"].value, w.sliders["y"].value = 22.0, 0.0
    assert status_lines(w)[-1] == (warn, "⚠ no solution to draw: t = (22, 0) is out of reach for every l2 in [5, 10]")
    w.sliders["x"].value = 0.0                      # the base: one l2 reaches it, at every α1
    assert status_lines(w)[-1] == (warn, "⚠ no curve to draw: t = (0, 0), the base, is reached only with "
                                   "l2 = 10 and the elbow folded back (α2 = ±180°), at any α1: the whole family "
                                   "sits at that one l2")
    assert_allclose(ARM.position(closed_form.position_family([0, 0], l2=10.0).q), 0, atol=1e-12)


def test_status_line_numbers_do_not_break_across_lines():
    w = widgets.race(target=(-10.5, 10))
    assert "is still above tol 1e-06; the error is not falling" in w.results[1].message
    assert 'tol <span style="white-space:nowrap">1e-06;</span> the error' in w.status.value
    for number in widgets.NUMBER.findall(status_text(w)):      # every number sits in a span of its own
        assert f'<span style="white-space:nowrap">{number}</span>' in w.status.value
    assert '<span style="white-space:nowrap">‖e‖ = 5.61</span>' in w.status.value   # with its "‖e‖ = "
    line = widgets.StatusLine(plotting.PLAIN)
    line.say("5 < 6 & ‖e‖ = 2.4e-07 <b>", "error")                  # escaped, then the numbers held
    assert line.value.count("<span") == 3 and '<span style="white-space:nowrap">‖e‖ = 2.4e-07</span>' in line.value
    assert html.unescape(re.sub(r"<[^>]+>", "", line.value)) == "✗ 5 < 6 & ‖e‖ = 2.4e-07 <b>"


def test_a_status_line_writes_a_negative_number_with_a_minus_sign():
    """As the tables and the tick labels do: '−12.7', not '-12.7'; a word's hyphen stays."""
    line = widgets.StatusLine(plotting.PLAIN)
    line.say("t = (-12.7, 22), α = -.5, Δ -3°; tol 1e-06, l2 in 5-10, a left-inverse, x-1, (x)-2")
    assert html.unescape(re.sub(r"<[^>]+>", "", line.value)) == (
        " t = (−12.7, 22), α = −.5, Δ −3°; tol 1e-06, l2 in 5-10, a left-inverse, x-1, (x)-2")
    w = widgets.ik_explorer(target=(-5, 12, 0), pose=True)          # out of reach: the message names t
    assert "the tip at (-5, 12)" in w.results[0].message             # the result keeps its own text
    assert "the tip at (−5, 12) with heading θ = 0°" in status_text(w)
    w = widgets.family_explorer(target=(-6, -9))                    # where each run lands, in degrees
    assert "lands on the branch α2 < 0 at (α1, α2, l2) = (−" in status_text(w)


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
    column = next(c for c in (*w.children, *w.children[0].children) if "planar-arm-figure" in c._dom_classes)
    assert column.children == (view,)                     # still the one shown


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
        f = plotting.IKFigure(ARM, ("Newton",)).set_results([r]).show(0)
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


@pytest.mark.parametrize("dpi", [None, 50, 150])
def test_a_savefig_of_a_live_explorer_draws_its_cached_parts(dpi, tmp_path):
    # matplotlib's savefig first lays the figure out with drawing switched off, on the renderer it
    # then draws with: the cache took that blank picture, and at another dpi (a fresh renderer) the
    # file held no axes, no ticks, no arm.
    fig = widgets.ik_explorer().figure
    on_screen = pixels(fig)                                    # drawn first: the cache is full
    fig.savefig(tmp_path / "saved.png", dpi=dpi)
    with plotting.StaticBackground.paused_in(fig):
        fig.savefig(tmp_path / "whole.png", dpi=dpi)
    saved, whole = (np.asarray(Image.open(tmp_path / f"{n}.png")).astype(int) for n in ("saved", "whole"))
    assert saved.shape == whole.shape
    assert np.any(saved != whole, axis=-1).mean() < 0.005
    assert np.array_equal(pixels(fig), on_screen)              # and on screen, the same picture again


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
    path = plotting.save_gif(r, ARM, tmp_path / "gd.gif", max_frames=3, hold=1, dpi=30, projector=False)
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames >= 3  # identical held frames may be merged
        assert gif.size == (210, 102)  # the 7.0 × 3.4 in figure at 30 dpi
    with Image.open(plotting.save_gif(r, ARM, tmp_path / "slide.gif", max_frames=3, dpi=30)) as gif:
        assert gif.size == (304, 147)  # for slides by default, as export: projector mode's 1.45 × the size


def test_static_mode_shows_an_offline_animation(monkeypatch):
    """For the static site (PLANAR_ARM_STATIC=1) the IK widgets display a jshtml player."""
    race = widgets.race()
    assert "application/vnd.jupyter.widget-view+json" in race._repr_mimebundle_()
    monkeypatch.setenv("PLANAR_ARM_STATIC", "1")
    bundle = race._repr_mimebundle_()
    assert set(bundle) == {"text/html", "text/plain"}
    frames = dict(re.findall(r'frames\[(\d+)\] = "data:image/png;base64,([^"]+)"', bundle["text/html"]))
    assert 10 < len(frames) <= 24
    assert len(bundle["text/html"]) < 2_500_000
    width = Image.open(io.BytesIO(base64.b64decode(frames["0"].replace("\\n", "")))).width
    assert width >= 0.99 * 96 * race.figure.get_figwidth()     # readable text: 96 dpi (72 before)
    # every frame is drawn whole: the y tick labels at the left edge are there
    for key in ("0", str(len(frames) - 1)):
        png = Image.open(io.BytesIO(base64.b64decode(frames[key].replace("\\n", "")))).convert("L")
        left = np.asarray(png)[:, : png.width // 12]
        assert (left < 160).sum() > 200, f"frame {key} lost its axes"   # ≈ 400 drawn, ≈ 30 without
    assert "converged" in bundle["text/plain"]


# ---- the convergence lab: the family and basin explorers ------------------------------


def drawn_paths(w):
    """(α2 path, α1 path) of each run as drawn: (l2, degrees) points."""
    return [[line.get_xydata() for line in pair] for pair in w.family_plot.paths]


def history_in_degrees(r):
    a = np.degrees(ik.wrap_angle(r.qs[:, :2]))
    return [np.column_stack([r.qs[:, 2], a[:, 1]]), np.column_stack([r.qs[:, 2], a[:, 0]])]


def assert_family_of(w, t):
    """The drawn curves are the closed form's solutions at their l2, for target t."""
    for i, col in enumerate((1, 0)):                      # axes 0: α2, axes 1: α1
        for b in range(2):
            x, y = w.family_plot.branches[i][b].get_data()
            keep = ~np.isnan(y)
            assert keep.sum() > 10
            fam = closed_form.position_family(t, l2=np.asarray(x)[keep])
            gap = ik.wrap_angle(np.radians(np.asarray(y)[keep]) - fam.q[b, :, col])   # ±180° is one angle
            assert_allclose(gap, 0, atol=1e-7)


@pytest.fixture
def family_w():
    return widgets.family_explorer()


def test_family_explorer_draws_both_runs_on_the_closed_form_family(family_w):
    w = family_w
    newton, gradient = w.results
    assert (newton.method, newton.alpha, newton.nit) == ("newton", 0.1, 153)
    assert (gradient.method, gradient.alpha, gradient.nit) == ("gradient", 0.01, 42)
    for drawn, r in zip(drawn_paths(w), w.results):
        for line, expected in zip(drawn, history_in_degrees(r)):
            assert_allclose(line, expected)                   # no seam crossing: the history itself
    assert_family_of(w, sheet.TARGET)
    assert "Newton: converged in 153" in status_text(w)
    assert "gradient descent: converged in 42" in status_text(w)
    assert "(102.9°, −100.9°, 7.244)" in status_text(w)      # where gradient descent lands
    assert w.play.max == w.sliders["k"].max == 153
    assert [t.get_text() for t in w.family_plot.legend.texts[2:4]] == ["Newton, α = 0.1",
                                                                     "gradient descent, α = 0.01"]


@pytest.mark.parametrize("k", [0, 20, 153])
def test_family_explorer_iteration_slider_moves_a_marker_along_both_paths(family_w, k):
    w = family_w
    w.sliders["k"].value = k
    for r, markers, expected in zip(w.results, w.family_plot.markers, map(history_in_degrees, w.results)):
        j = min(k, r.nit)
        for marker, path in zip(markers, expected):
            assert_allclose(marker.get_xydata()[0], path[j])
    label = w.family_plot.label.get_text()
    assert label.startswith(f"k = {k}")
    assert ("gradient descent ended at 42" in label) == (k > 42)
    assert f"q<sub>{min(k, 42)}</sub>" in w.table.value


def test_family_explorer_resolves_on_every_control_in_place(family_w):
    w = family_w
    fig, view = w.figure, w.view.widget
    artists = [list(ax.get_children()) for ax in fig.axes]
    t = np.array([-6.0, 9.0])
    w.sliders["x"].value, w.sliders["y"].value = t
    assert_allclose(w.results[0].target, t)
    assert_family_of(w, t)
    assert w.family_plot.title.get_text() == "Solutions of K(q) = (−6, 9) in joint space"
    w.sliders["alpha_newton"].value = 1.0
    w.sliders["alpha_gradient"].value = 0.005
    w.sliders["a1"].value, w.sliders["l2"].value = 60.0, 9.0
    for r in w.results:
        assert_allclose(r.qs[0], ARM.from_degrees([60, 0, 9]))
    assert (w.results[0].alpha, w.results[1].alpha) == (1.0, 0.005)
    for drawn, r in zip(drawn_paths(w), w.results):
        for line, expected in zip(drawn, history_in_degrees(r)):
            assert_allclose(line[~np.isnan(line[:, 1])][[0, -1]], expected[[0, -1]])
            if not np.isnan(line).any():
                assert_allclose(line, expected)
    assert w.family_plot.legend.texts[2].get_text() == "Newton, α = 1"
    assert w.play.max == max(r.nit for r in w.results)
    assert w.figure is fig and w.view.widget is view
    assert [list(ax.get_children()) for ax in fig.axes] == artists


def test_family_explorer_with_full_newton_steps_lands_at_the_lower_limit():
    w = widgets.family_explorer(alpha_newton=1.0)
    newton, gradient = w.results
    assert_allclose(ARM.to_degrees(newton.q), [90.021, -90.021, 5.004], atol=1e-3)
    assert_allclose(ARM.to_degrees(gradient.q), [102.944, -100.934, 7.244], atol=1e-3)
    assert list(convergence.branch_of(np.stack([newton.q, gradient.q]), sheet.TARGET)) == [1, 1]
    assert status_text(w).count("lands on the branch α2 < 0") == 2


@pytest.mark.parametrize("events, says", [
    ([("x", 22.0), ("y", 0.0)], "out of reach for every l2"),      # no solution at all
    ([("alpha_gradient", 1e-4)], "iteration cap reached"),           # tiny α: too slow for the cap
    ([("alpha_gradient", 2.0), ("alpha_newton", 2.0)], "⚠ gradient descent: "),   # huge α
    ([("max_iter", 1)], "iteration cap reached: 1 iteration,"),
])
def test_family_explorer_reports_bad_input_without_raising(family_w, events, says):
    w = family_w
    for key, value in events:
        w.sliders[key].value = value
    assert says in status_text(w) and "Traceback" not in status_text(w)
    for drawn, r in zip(drawn_paths(w), w.results):     # whatever happened, the paths are the runs'
        assert len(drawn[0][~np.isnan(drawn[0][:, 1])]) >= r.nit + 1
    w.sliders["k"].value = 0


def test_family_explorer_keeps_the_last_drawing_when_an_event_fails(family_w, monkeypatch):
    w = family_w
    before = w.results
    paths = [p.copy() for pair in drawn_paths(w) for p in pair]
    monkeypatch.setattr(ik, "solve", lambda *a, **k: (_ for _ in ()).throw(RuntimeError("solver exploded")))
    w.sliders["x"].value = 1.0
    assert "solver exploded" in status_text(w) and "last valid state" in status_text(w)
    assert w.results is before
    for old, new in zip(paths, [p for pair in drawn_paths(w) for p in pair]):
        assert_allclose(new, old)


def test_family_explorer_view_is_refreshed_on_events(family_w):
    first = family_w.view.widget.value
    assert first[:8] == b"\x89PNG\r\n\x1a\n"
    family_w.sliders["k"].value = 3
    assert family_w.view.widget.value != first


@pytest.fixture
def basin_w():
    return widgets.basin_explorer(n=24)


def test_basin_explorer_shows_the_batched_map_and_the_time(basin_w):
    w = basin_w
    m = w.map
    assert (m.method, m.alpha, m.l2, m.label.shape) == ("newton", 1.0, 8.0, (24, 24))
    assert_array_equal(w.basin_plot.images[0].get_array(), m.label)
    single = ik.solve(ARM, sheet.TARGET, ARM.from_degrees([m.a1[5], m.a2[7], 8.0]), "newton", 1.0, max_iter=100)
    assert m.result.status[7, 5] == single.status and m.nit[7, 5] == single.nit
    assert re.search(r"24 × 24 starts solved at once in \d+\.\d\d\xa0s \(cap 100 iterations\)", status_text(w))
    assert "% branch α2 ≥ 0" in status_text(w)
    assert w.sliders["alpha"].continuous_update is False and w.sliders["l2"].continuous_update is False
    assert isinstance(w.sliders["alpha"], widgets.widgets.FloatLogSlider)


@pytest.mark.parametrize("l2", [9.55, 10.0])
def test_basin_explorers_legend_stays_clear_of_its_y_label_at_any_l2(basin_w, l2):
    """The layout is fixed once, at l2 = 8: a legend entry that named l2 grew with "9.55" into the
    y label beside it."""
    w = basin_w
    w.sliders["l2"].value = l2
    assert f"start l2 = {l2:.3g}" in w.basin_plot.axes[0].get_title()
    w.figure.canvas.draw()
    renderer = w.figure.canvas.get_renderer()
    label = w.basin_plot.axes[0].yaxis.label.get_window_extent(renderer)
    assert not w.basin_plot.legend.get_window_extent(renderer).overlaps(label)


def test_basin_explorer_redraws_the_same_images(basin_w):
    w = basin_w
    fig, view, image = w.figure, w.view.widget, w.basin_plot.images[0]
    w.sliders["alpha"].value = 0.5
    w.sliders["l2"].value = 6.0
    assert (w.map.alpha, w.map.l2) == (0.5, 6.0)
    assert w.basin_plot.images[0] is image
    assert_array_equal(image.get_array(), w.map.label)
    stars = np.array(w.basin_plot.solutions[0].get_data()).T
    fam = convergence.family_degrees(sheet.TARGET, [6.0])
    assert_allclose(stars, np.column_stack([fam.a1[:, 0], fam.a2[:, 0]]))
    assert "α = 0.5\nstart l2 = 6" in w.basin_plot.axes[0].get_title()     # two lines: a narrow panel
    assert [t.get_text() for t in w.basin_plot.legend.get_texts()[-2:]] == [
        "exact solutions", "the sheet's start"]
    assert w.basin_plot.starts[0].get_xydata().tolist() == [[90, 0]]        # whatever l2 the starts have
    w.method.value = "gradient"                                # takes the sheet's step size
    assert (w.map.method, w.map.alpha) == ("gradient", 0.01)
    assert w.sliders["alpha"].value == pytest.approx(0.01)
    assert w.basin_plot.images[0] is image
    assert w.figure is fig and w.view.widget is view


def legends_over_axes(fig):
    """The figure legends that overlap an axes' ticks, labels or title, as the figure is laid out now
    (no new layout: the explorer's own, frozen once)."""
    with plotting.StaticBackground.paused_in(fig):
        fig.draw_without_rendering()
        renderer = fig.canvas.get_renderer()
        return [(legend.get_texts()[-1].get_text(), ax.get_ylabel() or ax.get_title())
                for legend in fig.legends for ax in fig.axes
                if legend.get_window_extent(renderer).overlaps(ax.get_tightbbox(renderer))]


@pytest.mark.parametrize("projector", [False, True])
def test_the_lab_explorers_keep_their_legends_off_the_axes_in_every_view(projector):
    # The basin map by iterations had its legend over "start α2 (degrees)": constrained layout's
    # first pass had not settled beside the square panel and its colour bar.
    basins = widgets.basin_explorer(n=24, projector=projector)
    for by in ("branch", "nit", "failure"):
        basins.colour_by.value = by
        assert legends_over_axes(basins.figure) == [], by
    assert legends_over_axes(widgets.family_explorer(projector=projector).figure) == []
    assert legends_over_axes(widgets.race(projector=projector).figure) == []


def test_the_basin_explorers_title_stays_over_its_panel_at_the_width_jupyterlab_gives_it():
    # In JupyterLab at 1366 px the map is 541 × 380 px beside its controls: on one line its title,
    # "gradient descent, α = 0.01, start l2 = 7", ran off the figure's right edge (laid out for
    # Newton's shorter one), and under the iteration view's colour bar.
    w = widgets.basin_explorer(n=24)
    w.view.resize(541, 380)
    w.method.value, w.sliders["l2"].value = "gradient", 7.0
    for by in convergence.BASIN_VIEWS:
        w.colour_by.value = by
        fig, ax = w.figure, w.basin_plot.axes[0]
        with plotting.StaticBackground.paused_in(fig):
            fig.draw_without_rendering()
            renderer = fig.canvas.get_renderer()
            title, panel = ax.title.get_window_extent(renderer), ax.get_window_extent(renderer)
            assert panel.x0 - 1 <= title.x0 < title.x1 <= panel.x1 + 1, (by, title, panel)


@pytest.mark.parametrize("by", ["nit", "failure", "branch"])
def test_basin_explorer_colours_by_each_view(basin_w, by):
    w = basin_w
    fig = w.figure
    w.colour_by.value = by
    assert w.basin_plot.by == by and w.figure is fig
    shown = np.ma.filled(w.basin_plot.images[0].get_array(), -99)
    ok = w.map.result.success
    if by == "nit":
        assert_array_equal(shown[ok], w.map.nit[ok])
        w.sliders["alpha"].value = 0.3                      # slower: the colour scale follows
        assert w.basin_plot.images[0].norm.vmax == w.map.nit.max()
    elif by == "failure":
        assert np.all(shown[ok] == -1)
    else:
        assert_array_equal(shown, w.map.label)
    w.sliders["l2"].value = 9.0                               # later events keep the colouring
    assert w.basin_plot.by == by


@pytest.mark.parametrize("method, alpha", [("gradient", 0.1), ("gradient", 1e-3), ("newton", 2.5), ("newton", 0.05)])
def test_basin_explorer_says_when_most_starts_fail(basin_w, method, alpha):
    w = basin_w
    w.method.value = method
    lo, hi = widgets.ALPHA_RANGES[method]                        # the slider spans the method's range
    assert w.sliders["alpha"].min == pytest.approx(np.log10(lo)) and w.sliders["alpha"].max == pytest.approx(np.log10(hi))
    w.sliders["alpha"].value = alpha
    assert w.map.alpha == pytest.approx(alpha)
    assert w.map.fraction("iteration cap") + w.map.fraction("diverged") > 0.5
    assert "most starts ran the whole cap of 100 iterations" in status_text(w) or "diverged" in status_text(w)
    assert "⚠" in status_text(w)


def test_basin_explorer_counts_a_cap_of_one_and_never_rounds_a_share_to_all(basin_w):
    w = basin_w
    w.sliders["max_iter"].value = 1
    assert "(cap 1 iteration)" in status_text(w) and "the whole cap of 1 iteration without" in status_text(w)
    w = widgets.basin_explorer(max_iter=2)              # 2 of 10,000 starts converge: the rest is not "100%"
    assert "0.01% branch α2 ≥ 0, 0.01% branch α2 < 0, > 99.9% iteration cap" in status_text(w)


@pytest.mark.parametrize("method, alpha", [("gradient", 0.013), ("newton", 1.9)])
def test_basin_explorer_cap_tells_slow_from_unstable(basin_w, method, alpha):
    w = basin_w
    w.method.value = method
    w.sliders["alpha"].value = alpha
    assert w.map.fraction("iteration cap") > 0.5 and "or a larger cap" in status_text(w)
    w.sliders["max_iter"].value = 600                  # slow, not unstable: under a larger cap they converge
    assert w.map.fraction("iteration cap") < 0.05 and w.map.nit.max() > 100
    assert "(cap 600 iterations)" in status_text(w) and "most starts ran" not in status_text(w)
    w.sliders["max_iter"].value = 2
    assert "or a larger cap" in status_text(w)
    w.sliders["max_iter"].value = w.sliders["max_iter"].max       # no larger cap to suggest
    w.sliders["alpha"].value = 2.0 if method == "newton" else 0.02    # unstable: the cap cannot help
    assert w.map.fraction("iteration cap") > 0.5
    assert "or a larger cap" not in status_text(w) and "(the cap is at its largest)" in status_text(w)
    w.sliders["alpha"].value = 0.1 if method == "gradient" else 2.5     # unstable: no cap helps
    assert w.map.fraction("iteration cap") + w.map.fraction("diverged") > 0.5


def test_basin_explorer_warns_when_no_start_can_converge():
    w = widgets.basin_explorer(target=(21, 0), n=10)          # beyond the reach 20 from everywhere
    assert w.map.counts == {"out of reach": 100}
    warn = widgets.StatusLine.KINDS["warn"][0]
    assert [color for color, _ in status_lines(w)] == [warn] * 3
    assert "⚠ 100% out of reach\n⚠ no start converges" in status_text(w) and "✓" not in status_text(w)


def test_basin_explorer_keeps_the_last_map_when_an_event_fails(basin_w, monkeypatch):
    w = basin_w
    before, shown = w.map, w.basin_plot.images[0].get_array().copy()
    monkeypatch.setattr(convergence, "basin_map", lambda *a, **k: (_ for _ in ()).throw(MemoryError("too big")))
    w.sliders["alpha"].value = 0.7
    assert "too big" in status_text(w) and w.map is before
    assert_array_equal(w.basin_plot.images[0].get_array(), shown)


@pytest.mark.parametrize("kwargs, name", [
    ({"method": "bfgs"}, "method"), ({"by": "colour"}, "by"), ({"l2": 12}, "l2"), ({"n": 1}, "n"),
    ({"alpha": 0}, "alpha"), ({"target": (1, 2, 3)}, "target"), ({"method": "gradient", "alpha": 1.0}, "alpha"),
    ({"l2": []}, "l2"), ({"n": 10**6}, "n must be at most 1000"), ({"arm": None}, "arm must be a planar_arm.Arm"),
    ({"max_iter": 10**6}, "max_iter must be an integer in 1 … 5000, got 1000000"),
    ({"l2": 5 - 1e-12}, r"l2 = 4.999999999999 is outside the slider's range \[5, 10\]"),   # not "l2 = 5"
])
def test_basin_explorer_rejects_bad_arguments_naming_them(kwargs, name):
    with pytest.raises(ValueError, match=name):
        widgets.basin_explorer(**kwargs)


@pytest.mark.parametrize("arm", [
    Arm(revolute("a1"), link(4), revolute("a2"), link(3), revolute("a3"), link(2)),     # 3R: no l2
    Arm(revolute("a1"), link(4), revolute("a2"), link(3)),                                # 2R
    Arm(revolute("a1"), link(12), revolute("a2"), prismatic("l2", (5, 10))),              # another l1
], ids=["3R", "2R", "l1=12"])
@pytest.mark.parametrize("make", [widgets.family_explorer, widgets.basin_explorer])
def test_lab_explorers_refuse_an_arm_their_closed_form_does_not_describe(make, arm):
    with pytest.raises(ValueError, match=r"arm must be the sheet's, R\(α1\) T\(10\) R\(α2\) T\(l2\) with l2 in "
                                         r"\[5, 10\]: the solution family is its closed form"):
        make(arm=arm, target=(3, 4))


def test_lab_explorers_in_projector_mode_are_larger_with_larger_fonts():
    plain, big = widgets.family_explorer(), widgets.family_explorer(projector=True)
    assert_allclose(big.figure.get_size_inches() / plain.figure.get_size_inches(), plotting.PROJECTOR.scale)
    assert png_size(big.view.widget.value)[0] > 1.4 * png_size(plain.view.widget.value)[0]
    assert big.figure.axes[0].title.get_fontsize() > 1.5 * plain.figure.axes[0].title.get_fontsize()
    assert "planar-arm-projector" in big._dom_classes
    basins = widgets.basin_explorer(n=8, projector=True)
    size = basins.figure.get_size_inches().copy()
    assert_allclose(size, np.array(plotting.LAB_SIZE) * plotting.PROJECTOR.scale)
    assert_allclose(widgets.basin_explorer(n=8).figure.get_size_inches(), plotting.BASIN_SIZE)   # square: narrower
    basins.colour_by.value = "nit"                       # a redrawn figure keeps its size and fonts
    assert_allclose(basins.figure.get_size_inches(), size)
    assert basins.figure.axes[0].title.get_fontsize() == pytest.approx(1.05 * plotting.PROJECTOR.font)


def test_family_explorer_caches_what_one_solve_draws_and_redraws_it_after_the_next():
    w = widgets.family_explorer()

    def differ():             # the cached picture against a plain draw of the same state
        w.figure.canvas.draw()
        cached = np.asarray(w.figure.canvas.buffer_rgba()).copy()
        with w.background.paused():
            w.figure.canvas.draw()
            plain = np.asarray(w.figure.canvas.buffer_rgba()).copy()
        return np.any(cached != plain, axis=-1).mean()

    w.sliders["k"].value = 20
    assert differ() < 0.005
    w.sliders["alpha_newton"].value = 1.0          # new paths, a new legend entry
    w.sliders["k"].value = 3
    assert differ() < 0.005


# ---- in the page: the keyboard and the iteration slider ---------------------------------------
EXPLORERS = [widgets.fk_explorer, widgets.jacobian_explorer, widgets.ik_explorer, widgets.race,
             widgets.family_explorer, lambda: widgets.basin_explorer(n=10)]


@pytest.mark.parametrize("make", EXPLORERS, ids=["fk", "jacobian", "ik", "race", "family", "basin"])
def test_every_explorer_keeps_jupyterlab_shortcuts_out_and_lets_tab_leave_the_figure(make):
    w = make()
    script = html.unescape(w.children[-1].value)
    assert w.children[-1].layout.display == "none" and "onload=" in script
    assert "data-lm-suppress-shortcuts" in script and "jupyter-matplotlib-canvas-div" in script
    assert "planar-arm" in w._dom_classes                              # what the script looks for


def sent_states(w, monkeypatch):
    """What the explorer's Play and iteration slider send to the page, in order: (widget, trait)."""
    sent = []
    for widget, name in ((w.play, "play"), (w.sliders["k"], "slider")):
        original = widget.send_state
        monkeypatch.setattr(widget, "send_state",
                            lambda key=None, original=original, name=name: (
                                sent.extend((name, k) for k in sorted([key] if isinstance(key, str) else key or [])
                                            if k in ("max", "value")),
                                original(key)))
    return sent


def test_a_longer_run_sends_both_maxima_before_either_value(monkeypatch):
    """The page's jslink copies Play's value into the slider as it arrives: were the slider's new
    max not there yet, it would clip k (a re-solve that lengthened the run stayed at the old end)."""
    w = widgets.ik_explorer(alpha=1.0)                # 5 iterations
    order = sent_states(w, monkeypatch)
    w.sliders["alpha"].value = 0.1                    # 153 iterations
    assert ("play", "max") in order and ("slider", "max") in order
    last_max = max(order.index(("play", "max")), order.index(("slider", "max")))
    first_value = min(order.index(("play", "value")), order.index(("slider", "value")))
    assert last_max < first_value, order
    assert (w.play.value, w.play.max, w.sliders["k"].value, w.sliders["k"].max) == (153,) * 4


def test_a_shorter_run_sends_both_values_before_either_maximum(monkeypatch):
    """A smaller maximum first would clip the old k on its way to the page (and the jslink sends
    the clipped value back): a run of 0 iterations was shown at k = 1."""
    w = widgets.ik_explorer(pose=True, inverse="inv", alpha=1.0)      # 12 iterations
    order = sent_states(w, monkeypatch)
    w.sliders["a2"].value = 90                        # singular at the start: 0 iterations
    assert w.result.nit == 0 and ("slider", "value") in order and ("slider", "max") in order
    first_max = min(order.index(("play", "max")), order.index(("slider", "max")))
    assert order[:first_max] and all(k == "value" for _, k in order[:first_max]), order
    assert {name for name, _ in order[:first_max]} == {"play", "slider"}, order
    assert (w.play.value, w.sliders["k"].value, w.play.max, w.sliders["k"].max) == (0, 0, 1, 1)


def test_each_method_keeps_its_own_step_size_across_switches():
    """Built with α = 1 for Newton, the pose explorer came back from gradient descent at 0.1."""
    w = widgets.ik_explorer(method="newton", pose=True, target=(5, 10, 5), alpha=1.0)
    assert w.result.nit == 5
    w.method.value = "gradient"
    assert w.sliders["alpha"].value == pytest.approx(sheet.ALPHA_GRADIENT)
    w.sliders["alpha"].value = 0.005
    w.method.value = "newton"
    assert w.sliders["alpha"].value == pytest.approx(1.0) and w.result.nit == 5
    w.method.value = "gradient"
    assert w.sliders["alpha"].value == pytest.approx(0.005, rel=1e-2) and w.result.alpha == w.sliders["alpha"].value


def test_a_damped_run_says_its_lambda():
    """λ is not on a control: the status line says which one the run used (it said nothing)."""
    w = widgets.ik_explorer(inverse="damped")
    assert w.result.damping == 0.1 and status_text(w).rstrip().endswith("(damped least squares, λ = 0.1)")
    w.inverse.value = "svd"
    assert "λ" not in status_text(w)


def test_the_basin_explorer_keeps_each_methods_step_size_too(basin_w):
    """As the IK explorer: Newton at α = 1.07, to gradient descent and back, came back at α = 1."""
    w = basin_w
    w.sliders["alpha"].value = 1.07
    w.method.value = "gradient"
    assert w.sliders["alpha"].value == pytest.approx(sheet.ALPHA_GRADIENT)
    w.sliders["alpha"].value = 0.02
    w.method.value = "newton"
    assert w.sliders["alpha"].value == pytest.approx(1.07, rel=1e-3) and w.map.alpha == w.sliders["alpha"].value
    w.method.value = "gradient"
    assert w.sliders["alpha"].value == pytest.approx(0.02, rel=1e-3) and w.map.method == "gradient"


@pytest.mark.parametrize("width, height, message", [
    (0, 300, "width must be a single number > 0, got 0"), (400, None, "height must be a number"),
    (np.nan, 300, "width must be finite"), (20000, 20000, r"width × height must be at most 3840 × 2160")])
def test_a_figure_view_refuses_a_size_it_cannot_take(width, height, message):
    """0 was matplotlib's 'dpi must be positive', None a TypeError, and 20000 × 20000 took 10 s
    and 1.6 GB (the room on screen is clamped to screen.LARGEST; a size given here was not)."""
    with pytest.raises(ValueError, match=message):
        widgets.fk_explorer().view.resize(width, height)


def test_a_status_line_refuses_an_unknown_kind():
    with pytest.raises(ValueError, match="kind must be one of 'ok', 'warn', 'error', 'info', got 'bogus'"):
        widgets.fk_explorer().status.say("text", "bogus")


def test_a_start_outside_the_limits_names_q0_deg():
    with pytest.raises(ValueError, match=r"^q0_deg: l2 = 12 is outside its limits \[5, 10\]$"):
        widgets.ik_explorer(q0_deg=(90, 0, 12))
