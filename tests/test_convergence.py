import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from PIL import Image

from planar_arm import PS05_ARM, closed_form, convergence, deg, ik, sheet

from conftest import random_q

ARM = PS05_ARM
T = np.array([5.0, 10.0])
Q0 = deg(90, 0, 8)


# ---- the solution family and branch labels ---------------------------------------------

def test_closed_form_solutions_are_labelled_by_their_branch():
    fam = closed_form.position_family(T, l2=np.linspace(5, 10, 11))
    assert_array_equal(convergence.branch_of(fam.q[0], T), np.zeros(11, int))
    assert_array_equal(convergence.branch_of(fam.q[1], T), np.ones(11, int))
    # the sheet's start is no solution: it lies on no branch
    assert convergence.branch_of(Q0, T) == -1


def test_family_degrees_is_the_closed_form_in_degrees():
    fam = convergence.family_degrees(T, l2=[5.0, 8.0])
    # l2 = 5: cos α2 = (125 − 100 − 25) / 100 = 0, so α2 = ±90°
    assert_allclose(fam.a2[:, 0], [90, -90], atol=1e-9)
    assert_allclose(fam.a1[:, 1], [19.490576, 107.379322], atol=1e-6)


@pytest.mark.parametrize("method, alpha", [("newton", 1.0), ("newton", 0.3), ("gradient", 0.01)])
def test_solved_q_lies_on_the_closed_form_branch_its_label_names(rng, method, alpha):
    starts = random_q(rng, 300)
    r = ik.solve_batch(ARM, T, starts, method=method, alpha=alpha)
    q = r.q[r.success]
    assert q.shape[0] > 250
    labels = convergence.branch_of(q, T)
    # Ground truth, straight from the closed form at each solution's own l2:
    fam = closed_form.position_family(T, l2=q[:, 2])
    gap = np.abs(ik.wrap_angle(fam.q[..., :2] - q[None, :, :2])).max(axis=-1)   # (2, k)
    nearest = np.argmin(gap, axis=0)
    assert_array_equal(labels, nearest)
    assert gap.min(axis=0).max() < 1e-5                     # the point lies on the family
    assert_array_equal(labels, (ik.wrap_angle(q[:, 1]) < 0).astype(int))
    nb = convergence.nearest_branch(q, T)
    assert_array_equal(nb.branch, labels)
    assert nb.distance.max() < 1e-3                          # degrees
    assert set(labels) == {0, 1}                             # both branches are reached


def test_nearest_branch_of_an_unreachable_length_is_minus_one():
    # with l2 = 5 every target nearer than 5 to the base is out of reach
    nb = convergence.nearest_branch(deg(10, 20, 5), [1.0, 1.0])
    assert int(nb.branch) == -1 and np.isnan(nb.distance)


def test_family_plot_draws_the_family_and_updates_paths_in_place():
    rn = ik.newton(ARM, T, Q0, alpha=0.1)
    rg = ik.gradient_descent(ARM, T, Q0)
    plot = convergence.plot_family(T, [rn, rg])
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
    plot = convergence.plot_family(T)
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
    x, y = convergence._seam_path([0, 1], [170, -170])       # a 20° step across ±180°
    assert np.isnan(y).sum() == 1
    assert_allclose(y[~np.isnan(y)], [170, 180, -180, -170])
    assert_allclose(x[~np.isnan(x)], [0, 0.5, 0.5, 1])


# ---- basins of attraction ------------------------------------------------------------------

@pytest.mark.parametrize("method, alpha", [("newton", 1.0), ("newton", 0.5), ("gradient", 0.01)])
def test_basin_map_equals_single_solves_on_a_sample(rng, method, alpha):
    n = 48
    m = convergence.basin_map(ARM, T, l2=8, n=n, method=method, alpha=alpha)
    assert m.label.shape == m.nit.shape == (n, n)
    for i, j in rng.integers(0, n, size=(20, 2)):
        q0 = ARM.from_degrees([m.a1[j], m.a2[i], 8.0])
        r = ik.solve(ARM, T, q0, method=method, alpha=alpha, max_iter=200)
        assert m.result.status[i, j] == r.status
        assert m.nit[i, j] == r.nit
        assert_allclose(m.result.q[i, j], r.q, atol=1e-9)
        expected = (int(ik.wrap_angle(r.q[1]) < 0) if r.success
                    else {"max_iter": 3, "diverged": 2, "limit": 4}.get(r.status, 6))
        assert m.label[i, j] == expected


def test_basin_grid_covers_the_torus_from_minus_180():
    m = convergence.basin_map(ARM, T, n=8, method="gradient")
    assert_allclose(m.a1, [-180, -135, -90, -45, 0, 45, 90, 135])
    assert_allclose(m.a2, m.a1)
    assert sum(m.counts.values()) == 64


def test_basin_rows_are_alpha2_and_columns_alpha1():
    # Gradient descent with a tiny step stays next to its start: the final α's show the layout.
    m = convergence.basin_map(ARM, T, n=6, method="gradient", alpha=1e-6, max_iter=1)
    assert_allclose(np.degrees(m.result.q[2, 4, :2]), [m.a1[4], m.a2[2]], atol=0.01)


def test_basin_map_labels_failures():
    far = convergence.basin_map(ARM, [30.0, 0.0], n=6)
    assert far.counts == {"out of reach": 36}
    wild = convergence.basin_map(ARM, T, n=12, method="gradient", alpha=0.05, max_iter=60)
    assert wild.fraction("iteration cap") > 0.9


def test_sheet_start_in_the_basin_map_matches_the_sheets_run():
    # (90°, 0°) is a grid point of the 200 × 200 map; Newton from it lands on branch α2 < 0.
    n = 200
    m = convergence.basin_map(ARM, T, n=n)
    j, i = int(np.argmin(np.abs(m.a1 - 90))), int(np.argmin(np.abs(m.a2)))
    assert (m.a1[j], m.a2[i]) == (90.0, 0.0)
    r = ik.newton(ARM, T, Q0)
    assert m.label[i, j] == int(r.q[1] < 0) == 1
    # Most starts converge; both branches attract a large share.
    assert m.fraction("branch α2 ≥ 0") > 0.4 and m.fraction("branch α2 < 0") > 0.4
    assert m.fraction("iteration cap") < 0.01


@pytest.mark.parametrize("kwargs, message", [
    (dict(l2=12), "l2 = 12 is outside its limits"),
    (dict(n=1), "n must be an integer >= 2, got 1"),
    (dict(method="bfgs"), "method must be one of"),
    (dict(l2=[5, 6]), "l2 must be a single number"),
])
def test_basin_map_validates(kwargs, message):
    with pytest.raises(ValueError, match=message):
        convergence.basin_map(ARM, T, **kwargs)


def test_basin_map_needs_a_position_target():
    with pytest.raises(ValueError, match=r"target must be a position \(x, y\), shape \(2,\), got \(3,\)"):
        convergence.basin_map(ARM, [5, 10, 0], n=4)


@pytest.mark.parametrize("by", convergence.BASIN_VIEWS)
def test_basin_plot_shows_each_view_and_updates_in_place(by):
    a = convergence.basin_map(ARM, T, n=16)
    b = convergence.basin_map(ARM, T, n=16, method="gradient")
    plot = convergence.plot_basins([a, b], by=by)
    assert len(plot.images) == 2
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
        convergence.plot_basins(a, by="colour")


# ---- step-size sweep -----------------------------------------------------------------------

@pytest.fixture(scope="module")
def gradient_sweep():
    return convergence.step_sweep(ARM, T, sheet.q0(), "gradient", alphas=np.geomspace(2e-3, 0.05, 12))


def test_gradient_sweep_marks_the_divergent_step_sizes(gradient_sweep):
    s = gradient_sweep
    # J(q0) = [[-18, -8, 0], [0, 0, 1]]: σ_max² = 388, so the start's bound is 2/388.
    assert_allclose(s.sigma_start**2, 388.0)
    assert_allclose(s.bound_start, 2 / 388)
    assert np.any(s.kind == "unstable")
    assert np.all(s.kind[s.alphas > 1.2 * s.bound_solution] != "converged")
    assert np.all(s.kind[s.alphas < 0.9 * s.bound_solution] == "converged")
    # The gap: the sheet's α = 0.01 breaks the start's bound, yet converges.
    assert s.bound_start < 0.01 < s.largest_converging < s.bound_solution < s.first_unstable
    assert "local" in s.explanation and f"{s.bound_start:.3g}" in s.explanation
    # Unstable runs end at the cap, with the error still large.
    for r, kind in zip(s.results, s.kind):
        if kind == "unstable":
            assert r.status == "max_iter" and r.error > 1e-3


def test_gradient_sweep_iterations_fall_like_one_over_alpha(gradient_sweep):
    s = gradient_sweep
    small = s.converged & (s.alphas < s.bound_start)
    slope = np.polyfit(np.log(s.alphas[small]), np.log(s.nit[small]), 1)[0]
    assert -1.15 < slope < -0.85


def test_newton_sweep_bound_is_two():
    s = convergence.step_sweep(ARM, T, Q0, "newton", alphas=[0.1, 0.5, 1.0, 2.5, 3.0], max_iter=300)
    assert s.bound_start == s.bound_solution == 2.0
    assert s.kind.tolist()[:3] == ["converged"] * 3
    assert set(s.kind[3:]) <= {"unstable", "stuck"}
    slow = convergence.step_sweep(ARM, T, Q0, "newton", alphas=[0.005], max_iter=100)
    assert slow.kind.tolist() == ["slow"]


def test_sweep_validates():
    with pytest.raises(ValueError, match="alphas must be a non-empty 1-D array of step sizes > 0"):
        convergence.step_sweep(ARM, T, Q0, alphas=[0.01, -1])
    with pytest.raises(ValueError, match="method must be one of"):
        convergence.step_sweep(ARM, T, Q0, method="lm")


def test_sweep_plot_has_log_axes_and_the_bounds(gradient_sweep):
    fig, axes = convergence.plot_sweep(gradient_sweep)
    assert axes[0].get_xscale() == "log"
    verticals = [line.get_xdata()[0] for line in axes[0].get_lines() if len(set(line.get_xdata())) == 1
                 and len(line.get_xdata()) == 2]
    assert any(np.isclose(v, gradient_sweep.bound_start) for v in verticals)
    assert any(np.isclose(v, gradient_sweep.bound_solution) for v in verticals)


# ---- convergence order ---------------------------------------------------------------------

def test_newton_with_full_steps_converges_quadratically():
    r = ik.newton(ARM, T, Q0, alpha=1.0, tol=1e-10)
    # From the sheet's start the quadratic phase is two steps (0.17 → 1.2e-3 → 1.6e-7).
    o = convergence.convergence_order(r, hi=1.0)
    assert 1.8 < o.order < 2.4, o


@pytest.mark.parametrize("q0", [deg(90, 0, 8), deg(0, 90, 5), deg(-120, 45, 10), deg(30, -60, 7)])
def test_newton_is_quadratic_from_other_starts(q0):
    r = ik.newton(ARM, T, q0, alpha=1.0, tol=1e-10)
    assert r.success
    # The quadratic phase is short: from 0.3 to round-off in three steps; widen the window.
    o = convergence.convergence_order(r, hi=1.0)
    assert 1.8 < o.order < 2.3, o


@pytest.mark.parametrize("alpha", [0.2, 0.5, 0.8])
def test_damped_newton_is_linear_with_rate_one_minus_alpha(alpha):
    r = ik.newton(ARM, T, Q0, alpha=alpha, tol=1e-10)
    o = convergence.convergence_order(r)
    assert abs(o.order - 1) < 0.02
    assert_allclose(o.rate, 1 - alpha, atol=0.01)
    assert convergence.predicted_rate(ARM, r) == pytest.approx(1 - alpha)


@pytest.mark.parametrize("alpha", [0.003, 0.01])
def test_gradient_descent_is_linear_with_the_rate_of_its_linearisation(alpha):
    r = ik.gradient_descent(ARM, T, Q0, alpha=alpha, tol=1e-10, max_iter=2000)
    o = convergence.convergence_order(r)
    assert abs(o.order - 1) < 0.02
    assert_allclose(o.rate, convergence.predicted_rate(ARM, r), atol=0.005)
    assert 0 < o.rate < 1


def test_convergence_order_of_exact_sequences():
    assert_allclose(convergence.convergence_order(3.0 ** -(2.0 ** np.arange(6))).order, 2, atol=1e-9)
    o = convergence.convergence_order(0.7 ** np.arange(80))
    assert_allclose([o.order, o.rate], [1, 0.7], atol=1e-9)
    assert np.all((o.pairs[:, 0] >= 1e-10) & (o.pairs[:, 0] <= 1e-1))
    assert np.all((o.pairs[:, 1] >= 1e-13) & (o.pairs[:, 1] <= 1e-1))
    # round-off below the floor is left out: the last pair of this quadratic sequence
    assert len(convergence.convergence_order([1e-2, 1e-4, 1e-8, 1e-16]).pairs) == 2


def test_convergence_order_needs_two_pairs_in_the_window():
    r = ik.newton(ARM, T, Q0)                      # tol 1e-6 stops before the window fills
    with pytest.raises(ValueError, match=r"need at least 2: solve with a smaller tol"):
        convergence.convergence_order(r, lo=1e-6, hi=1e-2)
    with pytest.raises(ValueError, match="lo must be below hi"):
        convergence.convergence_order([1, 0.1], lo=1, hi=0.1)
    with pytest.raises(ValueError, match="single-start solve"):
        convergence.convergence_order(ik.solve_batch(ARM, T, Q0[None]))


def test_order_plot_reports_each_measured_order():
    runs = [ik.newton(ARM, T, Q0, tol=1e-10), ik.gradient_descent(ARM, T, Q0, tol=1e-10)]
    fig, ax, lines = convergence.plot_order(runs, hi=1.0)
    assert len(lines) == 2
    assert "order 1.84" in lines[0].get_label() and "order 1.00" in lines[1].get_label()
    slopes = [line.get_label() for line in ax.get_lines()[:2]]
    assert slopes == ["slope 1 (linear)", "slope 2 (quadratic)"]


# ---- export ----------------------------------------------------------------------------------

def test_export_writes_a_projector_sized_png_and_leaves_the_figure_alone(tmp_path):
    plot = convergence.plot_basins(convergence.basin_map(ARM, T, n=12))
    before = tuple(plot.fig.get_size_inches())
    path = convergence.export(plot.fig, tmp_path / "slides" / "basins.png")
    assert path.stat().st_size > 10_000
    with Image.open(path) as im:
        assert im.size == (1920, 1080)
        assert len(im.getcolors(1 << 20)) > 10                   # not a blank canvas
    assert tuple(plot.fig.get_size_inches()) == before
    small = convergence.export(plot.fig, tmp_path / "small.png", size=(1280, 720))
    with Image.open(small) as im:
        assert im.size == (1280, 720)


def test_export_enlarges_small_fonts(tmp_path):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(4, 3))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1], lw=0.5)
    ax.set_title("tiny", fontsize=6)
    path = convergence.export(fig, tmp_path / "tiny.svg")
    text = path.read_text()
    assert text.startswith("<?xml") and "<svg" in text
    assert ax.title.get_fontsize() == 6                          # the original is unchanged


def test_export_validates(tmp_path):
    fig = convergence.plot_sweep(convergence.step_sweep(ARM, T, Q0, alphas=[0.01]))[0]
    with pytest.raises(ValueError, match=r"path must end in \.png or \.svg, got '.*\.jpg'"):
        convergence.export(fig, tmp_path / "a.jpg")
    with pytest.raises(ValueError, match=r"size\[0\] must be an integer >= 16"):
        convergence.export(fig, tmp_path / "a.png", size=(0, 10))
    with pytest.raises(ValueError, match="fig must be a matplotlib.figure.Figure"):
        convergence.export("figure", tmp_path / "a.png")


def test_export_gif_has_one_frame_per_shown_iterate(tmp_path):
    rn = ik.newton(ARM, T, Q0)
    rg = ik.gradient_descent(ARM, T, Q0)
    path = convergence.export_gif([rn, rg], ARM, tmp_path / "iterates.gif", max_frames=6, hold=2, dpi=60)
    with Image.open(path) as im:
        assert im.n_frames >= 5                # 6 iterates shown (held frames merge with the last)
        w, h = im.size
        assert w > 2 * h > 0                   # three panels side by side
        im.seek(0)
        first = np.asarray(im.convert("RGB"))
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("RGB"))
    assert np.any(first != last)


def test_export_gif_validates(tmp_path):
    with pytest.raises(ValueError, match=r"path must end in \.gif"):
        convergence.export_gif(ik.newton(ARM, T, Q0), ARM, tmp_path / "a.png")
    with pytest.raises(ValueError, match="single-start solve"):
        convergence.export_gif(ik.solve_batch(ARM, T, Q0[None]), ARM, tmp_path / "a.gif")


# ---- additions for the convergence lab's explorers --------------------------------------------

def test_basin_map_at_reads_the_nearest_grid_start():
    m = convergence.basin_map(ARM, T, n=40)
    for a1, a2 in [(90, 0), (-180, 45), (171, -99), (180, 180), (-9.1, 360 + 27)]:
        j = int(np.argmin(np.abs(ik.wrap_angle(np.radians(m.a1 - a1)))))
        i = int(np.argmin(np.abs(ik.wrap_angle(np.radians(m.a2 - a2)))))
        assert m.at(a1, a2) == convergence.LABELS[m.label[i, j]]
    r = ik.newton(ARM, T, Q0)                                   # the sheet's start is a grid point
    assert m.at(90, 0) == convergence.LABELS[int(ik.wrap_angle(r.q[1]) < 0)]


def test_family_plot_marks_iterate_k_and_follows_a_new_target_and_step_size():
    rn, rg = ik.newton(ARM, T, Q0, alpha=0.1), ik.gradient_descent(ARM, T, Q0)
    plot = convergence.plot_family(T, [rn, rg])
    assert all(m.get_xydata().size == 0 for pair in plot.markers for m in pair)   # nothing until show
    plot.show(30)
    for r, (m2, m1) in zip((rn, rg), plot.markers):
        j = min(30, r.nit)
        assert_allclose(m2.get_xydata()[0], [r.qs[j, 2], np.degrees(ik.wrap_angle(r.qs[j, 1]))])
        assert_allclose(m1.get_xydata()[0], [r.qs[j, 2], np.degrees(ik.wrap_angle(r.qs[j, 0]))])
    assert plot.label.get_text() == "k = 30"
    plot.show(100)
    assert plot.label.get_text() == "k = 100 (gradient descent done at 42)"
    t = [-6.0, 9.0]
    rn1, rg1 = ik.newton(ARM, t, Q0, alpha=1.0), ik.gradient_descent(ARM, t, Q0)
    plot.update([rn1, rg1], target=t)
    assert plot.fig._suptitle.get_text() == "Solutions of K(q) = (-6, 9) in joint space"
    assert plot.legend.texts[2].get_text() == "Newton, α = 1"
    assert_allclose(plot.markers[0][0].get_xydata()[0][0], rn1.q[2])   # still at k = 100: the end
    # A mismatched target changes nothing.
    with pytest.raises(ValueError, match="results must solve the plotted target"):
        plot.update([rn, rg], target=[1.0, 2.0])
    assert_allclose(plot.target, t)


def test_basin_plot_nit_scale_follows_the_maps_and_the_legend_can_name_every_label():
    fast = convergence.basin_map(ARM, T, n=12)
    slow = convergence.basin_map(ARM, T, n=12, alpha=0.2)
    plot = convergence.plot_basins(fast, by="nit")
    plot.update(slow)
    assert plot.images[0].norm.vmax == slow.nit.max() > fast.nit.max()
    names = [t.get_text() for t in convergence.plot_basins(fast, legend="all").fig.legends[0].texts]
    assert names[:-1] == list(convergence.LABELS)
    present = [t.get_text() for t in convergence.plot_basins(fast).fig.legends[0].texts]
    assert len(present) < len(names)
    with pytest.raises(ValueError, match="legend must be one of"):
        convergence.plot_basins(fast, legend="some")


@pytest.mark.filterwarnings("ignore:Passing unrecognized arguments:DeprecationWarning")  # ipympl's toolbar
def test_gif_and_animation_frames_never_make_a_widget_canvas(tmp_path, monkeypatch):
    # Under %matplotlib widget plotting.new_figure gives an ipympl canvas (a widget the browser
    # would hear about, frame by frame): export_gif and animation must draw on Agg and make none.
    import matplotlib
    # importing ipympl's backend makes it matplotlib's backend: put the old one back afterwards
    monkeypatch.setitem(matplotlib.rcParams, "backend", matplotlib.rcParams["backend"])
    from ipympl.backend_nbagg import Canvas
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from planar_arm import plotting
    made = []
    init = Canvas.__init__

    def counted(self, *args, **kwargs):
        made.append(self)
        init(self, *args, **kwargs)

    monkeypatch.setattr(Canvas, "__init__", counted)
    monkeypatch.setattr(plotting, "_is_ipympl", lambda: True)
    assert isinstance(plotting.new_figure().canvas, Canvas) and len(made) == 1   # the setting bites
    made.clear()
    run = ik.newton(ARM, T, Q0)
    path = convergence.export_gif(run, ARM, tmp_path / "a.gif", max_frames=3, dpi=40)
    anim = plotting.animation(run, ARM, max_frames=3)
    assert "<img" in anim.to_jshtml()
    assert made == []
    assert type(anim.ik_figure.figure.canvas) is FigureCanvasAgg
    with Image.open(path) as im:
        assert im.n_frames >= 3


def test_export_of_a_live_widget_figure_keeps_its_axes(tmp_path):
    """Widget figures cache their static parts; the exported copy must draw them itself."""
    from planar_arm import widgets
    path = convergence.export(widgets.ik_explorer().ik_figure.figure, tmp_path / "w.png", size=(1280, 720))
    pixels = np.asarray(Image.open(path).convert("L"))
    assert pixels.shape == (720, 1280)
    assert (pixels[:, :80] < 160).sum() > 500          # the y tick labels of the arm panel
