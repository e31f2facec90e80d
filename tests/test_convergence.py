import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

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


def test_a_step_above_the_solutions_bound_that_converges_is_explained_by_where_it_ends(gradient_sweep):
    """07's sweep: α = 0.014 lies above the bound 0.0139 at the smallest step's solution, and converges,
    at a neighbouring solution of the family whose bound, 0.01417, lies above it."""
    s = convergence.step_sweep(ARM, T, sheet.q0(), "gradient", alphas=[0.001, 0.013, 0.014, 0.016])
    assert s.kind.tolist() == ["converged", "converged", "converged", "unstable"]
    last = s.results[2].q
    bound = 2 / np.linalg.norm(ARM.jacobian(last), 2) ** 2
    assert s.bound_solution < 0.014 < bound < 0.0142 and not np.allclose(last, s.q_solution, atol=1e-3)
    assert s.explanation.endswith(f"And α = 0.014, above the bound {s.bound_solution:.3g}, converges because "
                                  f"it ends at another solution of the family, where the bound is {bound:.3g}: "
                                  "each α may settle on a different solution, with a bound of its own.")
    assert "And α" not in gradient_sweep.explanation       # its largest converging α is below the bound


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


@pytest.mark.parametrize("alpha, damping", [(1.0, 1.0), (0.5, 1.0), (1.0, 2.0)])
def test_newton_with_the_damped_inverse_has_the_rate_of_its_gains(alpha, damping):
    """J J⁺_λ = U diag(σ²/(σ² + λ²)) Uᵀ: the rate is max |1 − α σ²/(σ² + λ²)|, not |1 − α|."""
    r = ik.newton(ARM, T, Q0, alpha=alpha, inverse="damped", damping=damping, tol=1e-9, limits="ignore")
    assert r.success and r.damping == damping
    S = np.linalg.svd(ARM.jacobian(r.q, check_limits=False), compute_uv=False)
    expected = np.max(np.abs(1 - alpha * S**2 / (S**2 + damping**2)))
    assert convergence.predicted_rate(ARM, r) == pytest.approx(expected)
    assert expected > abs(1 - alpha) + 0.03                      # the undamped formula would be off
    assert_allclose(convergence.convergence_order(r).rate, expected, atol=0.02)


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


# ---- export ----------------------------------------------------------------------------------

# ---- additions for the convergence lab's explorers --------------------------------------------

def test_basin_map_at_reads_the_nearest_grid_start():
    m = convergence.basin_map(ARM, T, n=40)
    for a1, a2 in [(90, 0), (-180, 45), (171, -99), (180, 180), (-9.1, 360 + 27)]:
        j = int(np.argmin(np.abs(ik.wrap_angle(np.radians(m.a1 - a1)))))
        i = int(np.argmin(np.abs(ik.wrap_angle(np.radians(m.a2 - a2)))))
        assert m.at(a1, a2) == convergence.LABELS[m.label[i, j]]
    r = ik.newton(ARM, T, Q0)                                   # the sheet's start is a grid point
    assert m.at(90, 0) == convergence.LABELS[int(ik.wrap_angle(r.q[1]) < 0)]



# ---- from a mutation run: behaviours no test pinned (each test failed on its mutant) ----


# convergence.py:190 — the branch is the SIGN of the wrapped α2 (mutant `< 1`: α2 in [0, 57°) is branch 1;
# mutant `<= 0`: the stretched arm, α2 = 0 (or −0.0), is branch 1, against the documented branch 0)
def test_branch_is_the_sign_of_alpha2_even_for_small_and_zero_angles():
    fam = closed_form.position_family([17.0, 0.0], l2=[8.0])          # α2 = ±38.6°
    assert_allclose(np.degrees(np.abs(fam.q[:, 0, 1])), 38.6248, atol=1e-3)
    assert convergence.branch_of(fam.q[:, 0], [17.0, 0.0]).tolist() == [0, 1]
    fam = closed_form.position_family([20.0, 0.0], l2=[10.0])         # stretched: both rows α2 = 0
    assert convergence.branch_of(fam.q[:, 0], [20.0, 0.0]).tolist() == [0, 0]


# convergence.py:443 — a sweep's run that diverged is "unstable", one out of reach "stuck" (mutant: None)
def test_sweep_kinds_of_diverged_and_stuck_runs():
    s = convergence.step_sweep(ARM, T, sheet.q0(), alphas=[0.01, 3.0], limits="ignore")
    assert s.status.tolist() == ["converged", "diverged"] and s.kind.tolist() == ["converged", "unstable"]
    s = convergence.step_sweep(ARM, [0.0, 25.0], sheet.q0(), alphas=[0.01])
    assert s.status.tolist() == ["out_of_reach"] and s.kind.tolist() == ["stuck"]


# convergence.py:539 — a sweep's failed run is on no branch, −1 (mutant: branch 1)
def test_sweep_branch_is_minus_one_where_the_run_failed():
    s = convergence.step_sweep(ARM, T, sheet.q0(), alphas=[0.01, 3.0], limits="ignore")
    assert s.branch[1] == -1 and s.branch[0] == convergence.branch_of(s.results[0].q, T)


# convergence.py:490 — alphas must be a 1-D array, and the message says so (mutant `and`: a 2-D or
# scalar alphas reaches solve or np.sort and fails there with another message)
@pytest.mark.parametrize("alphas", [[[0.01, 0.02]], 0.01])
def test_sweep_refuses_alphas_that_are_not_one_dimensional(alphas):
    with pytest.raises(ValueError, match="alphas must be a non-empty 1-D array"):
        convergence.step_sweep(ARM, T, sheet.q0(), alphas=alphas)


def test_too_few_pairs_for_an_order_suggests_widening_the_window():
    r = ik.newton(PS05_ARM, [5, 10], sheet.q0(), tol=1e-10)
    with pytest.raises(ValueError, match=r"hi=1"):
        convergence.convergence_order(r)
    assert convergence.convergence_order(r, hi=1).order > 1.5
