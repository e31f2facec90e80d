import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose

from planar_arm import PS05_ARM, deg, pinv

from conftest import random_q

ARM, Q0 = PS05_ARM, deg(90, 0, 8)
J0 = np.array([[-18.0, -8.0, 0.0], [0.0, 0.0, 1.0]])


def assert_penrose(A, P, atol=1e-9):
    """The four Penrose identities that define the Moore–Penrose pseudo-inverse."""
    assert_allclose(A @ P @ A, A, atol=atol)
    assert_allclose(P @ A @ P, P, atol=atol)
    assert_allclose(np.swapaxes(A @ P, -1, -2), A @ P, atol=atol)
    assert_allclose(np.swapaxes(P @ A, -1, -2), P @ A, atol=atol)


def test_right_pseudo_inverse_at_the_sheet_start():
    P = pinv.right(J0)
    assert_allclose(P, [[-18 / 388, 0], [-8 / 388, 0], [0, 1]], atol=1e-15)
    assert_allclose(P, [[-0.046392, 0], [-0.020619, 0], [0, 1]], atol=5e-7)
    assert_allclose(J0 @ P, np.eye(2), atol=1e-15)


def test_svd_at_the_sheet_start():
    r = pinv.svd(J0)
    assert_allclose(r.S, [np.sqrt(388), 1.0])
    assert_allclose(r.S, [19.698, 1.0], atol=5e-4)
    assert_allclose(np.abs(r.U), np.eye(2), atol=1e-12)
    assert_allclose(np.abs(r.Vt[0]), [0.914, 0.406, 0], atol=5e-4)
    assert_allclose(np.abs(r.Vt[1]), [0, 0, 1], atol=1e-12)
    # the third row spans the null space of J: unit length, not the sheet's zeros
    assert_allclose(np.abs(r.Vt[2]), [0.406, 0.914, 0], atol=5e-4)
    assert_allclose(J0 @ r.Vt[2], 0, atol=1e-12)
    assert_allclose(r.U @ r.W @ r.Vt, J0, atol=1e-12)
    assert_allclose(r.pinv, pinv.right(J0), atol=1e-15)
    assert r.W.shape == (2, 3) and int(r.rank) == 2


def test_every_route_agrees_on_the_arm(rng):
    J = PS05_ARM.jacobian(random_q(rng, 100))
    P = pinv.right(J)
    assert_penrose(J, P)
    assert_allclose(pinv.svd(J).pinv, P, atol=1e-12)
    assert_allclose(P, np.linalg.pinv(J), atol=1e-12)
    assert_allclose(J @ P, np.broadcast_to(np.eye(2), (100, 2, 2)), atol=1e-12)


def test_left_pseudo_inverse_for_tall_matrices(rng):
    A = rng.normal(size=(20, 4, 2))
    P = pinv.left(A)
    assert_penrose(A, P)
    assert_allclose(P @ A, np.broadcast_to(np.eye(2), (20, 2, 2)), atol=1e-12)
    assert_allclose(P, pinv.svd(A).pinv, atol=1e-10)


def test_left_refuses_the_wide_jacobian_and_says_which_applies():
    with pytest.raises(ValueError, match="use the right pseudo-inverse"):
        pinv.left(J0)


def test_right_refuses_tall_or_rank_deficient_matrices():
    with pytest.raises(ValueError, match="use the left pseudo-inverse"):
        pinv.right(J0.T)
    with pytest.raises(ValueError, match="rows.*use svd or damped"):
        pinv.right([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]])
    with pytest.raises(ValueError, match="columns.*use svd or damped"):
        pinv.left([[1.0, 2.0], [2.0, 4.0], [3.0, 6.0]])


def test_svd_handles_singular_matrices_with_its_cutoff():
    A = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]])
    r = pinv.svd(A)
    assert int(r.rank) == 1
    assert_penrose(A, r.pinv)
    assert_allclose(r.pinv, np.linalg.pinv(A), atol=1e-12)
    # a generous cutoff drops the small singular value of J0
    assert int(pinv.svd(J0, cutoff=0.1).rank) == 1


@settings(max_examples=100, deadline=None)
@given(arrays(float, (3, 4), elements=st.one_of(st.just(0.0), st.floats(1e-3, 10), st.floats(-10, -1e-3))))
def test_svd_pseudo_inverse_satisfies_penrose(A):
    assert_penrose(A, pinv.svd(A).pinv, atol=1e-6 * (1 + np.abs(A).max()) ** 3)


def test_damped_least_squares_bounds_the_step():
    A = np.array([[1.0, 0.0], [0.0, 1e-6]])
    for lam in (0.1, 0.01):
        D = pinv.damped(A, lam)
        s = np.linalg.svd(A, compute_uv=False)
        assert_allclose(np.linalg.svd(D, compute_uv=False), np.sort(s / (s**2 + lam**2))[::-1])
        assert np.abs(D).max() <= 1 / (2 * lam) + 1e-12
    assert_allclose(pinv.damped(J0, 1e-9), pinv.right(J0), atol=1e-9)


@pytest.mark.parametrize("lam", [1e-12, 1e-200, 1e160, 1e300])
def test_damped_exists_where_the_formula_as_written_rounds_away(lam):
    """Where AAᵀ + λ²I rounds to singular (a singular A, a tiny λ) or λ² overflows, the damped
    inverse is still σ/(σ² + λ²) per singular value: finite, at most 1/(2λ), and without a warning;
    1/σ on the rank and 0 off it for a tiny λ, σ/λ² (rounding to 0) for a huge one."""
    zero_row = np.array([[1.0, 2.0, 0.0], [0.0, 0.0, 0.0]])               # σ = √5 and exactly 0
    dependent = np.array([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0]])              # σ = 5 and rounding's 2e-16
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        D, D_dependent = pinv.damped(zero_row, lam), pinv.damped(dependent, lam)
    assert np.isfinite(D_dependent).all() and np.linalg.norm(D_dependent, 2) <= 1 / (2 * lam)
    if lam < 1:
        assert_allclose(D, [[0.2, 0.0], [0.4, 0.0], [0.0, 0.0]], rtol=1e-12, atol=0)
    else:
        assert np.abs(D).max() <= np.sqrt(5) / lam / lam + 1e-320


def test_inverse_of_the_pose_jacobian():
    J = PS05_ARM.jacobian(deg(30, 20, 7), pose=True)
    assert_allclose(pinv.inverse(J) @ J, np.eye(3), atol=1e-12)
    with pytest.raises(ValueError, match="singular"):
        pinv.inverse(PS05_ARM.jacobian(deg(30, 90, 7), pose=True))
    with pytest.raises(ValueError, match="square"):
        pinv.inverse(J0)


@pytest.mark.parametrize("f", [pinv.left, pinv.right, pinv.damped, pinv.inverse,
                               lambda A: pinv.svd(A).pinv])
@pytest.mark.parametrize("bad, message", [([1.0, 2.0], "A must have shape"),
                                          ([[np.nan, 1.0]], "A must be finite")])
def test_bad_matrices(f, bad, message):
    with pytest.raises(ValueError, match=message):
        f(bad)


@pytest.mark.parametrize("damping", [0.0, -1.0, np.nan])
def test_damping_must_be_positive(damping):
    with pytest.raises(ValueError, match="damping"):
        pinv.damped(J0, damping)


def test_pseudo_inverse_is_each_route_and_nan_where_it_does_not_exist(rng):
    """The solvers' entry: no checks, no errors; NaN where the chosen inverse does not exist."""
    A = rng.normal(size=(20, 2, 3))
    A[5] = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]]                            # dependent rows
    A[6, 0] = 0.0                                                         # a zero row
    A[7] = 0.0
    A[8, :, 2] = 0.0                                                      # a frozen joint: still rank 2
    ok = np.ones(20, bool)
    ok[5:8] = False
    P = pinv.pseudo_inverse(A)
    assert np.isnan(P[~ok]).all() and np.isfinite(P[ok]).all()
    assert_allclose(P[ok], np.linalg.pinv(A[ok]), atol=1e-12)
    assert_allclose(A[ok] @ P[ok], np.broadcast_to(np.eye(2), (17, 2, 2)), atol=1e-12)
    assert_allclose(pinv.pseudo_inverse(A, "svd"), np.linalg.pinv(A), atol=1e-10)
    D = pinv.pseudo_inverse(A, "damped", damping=0.3)
    assert_allclose(D, np.swapaxes(A, 1, 2) @ np.linalg.inv(A @ np.swapaxes(A, 1, 2) + 0.09 * np.eye(2)),
                    atol=1e-12)
    S = rng.normal(size=(10, 3, 3))
    S[0] = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]]            # singular
    S[1] = PS05_ARM.jacobian(deg(30, 90, 7), pose=True)                   # det = 10 cos 90° ≈ 6e-16
    Si = pinv.pseudo_inverse(S, "inv")
    assert np.isnan(Si[:2]).all()
    assert_allclose(Si[2:] @ S[2:], np.broadcast_to(np.eye(3), (8, 3, 3)), atol=1e-9)
    with pytest.raises(ValueError, match="needs a square matrix, A is 2×3: use 'right', 'svd' or 'damped'$"):
        pinv.pseudo_inverse(A, "inv")                                     # numpy's LinAlgError before
    with pytest.raises(ValueError, match="A is 3×2: use 'svd' or 'damped'$"):            # no right inverse
        pinv.pseudo_inverse(np.ones((3, 2)), "inv")


# ---- from a mutation run: behaviours no test pinned (each test failed on its mutant) ----


# pinv.py:44 — the rank test is relative to σ_max (mutant: RANK_TOL / σ_max), so it does not depend on units
@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_rank_test_is_scale_invariant(scale):
    A = scale * np.array([[1.0, 0.0, 0.0], [0.0, 1e-11, 0.0]])      # σ_min/σ_max = 1e-11 < RANK_TOL
    for f in (pinv.right, pinv.inverse):
        with pytest.raises(ValueError):
            f(A if f is pinv.right else A[:, :2])
    with pytest.raises(ValueError):
        pinv.left(A.T)
    ok = scale * np.array([[1.0, 0.0, 0.0], [0.0, 1e-9, 0.0]])      # 1e-9 > RANK_TOL: accepted
    assert_allclose(ok @ pinv.right(ok), np.eye(2), atol=1e-6)


# pinv.py:75, 113, 246 — left/right/inverse refuse a STACK with any rank-deficient matrix (mutant np.all:
# only if all are; then numpy's LinAlgError or inf entries come back instead of the ValueError naming the fix)
def test_a_stack_with_one_dependent_matrix_is_refused():
    good, bad = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]), np.array([[1.0, 2.0], [2.0, 4.0], [3.0, 6.0]])
    with pytest.raises(ValueError, match="linearly independent columns"):
        pinv.left(np.stack([good, bad]))
    with pytest.raises(ValueError, match="linearly independent rows"):
        pinv.right(np.stack([good.T, bad.T]))
    with pytest.raises(ValueError, match="singular"):
        pinv.inverse(np.stack([np.eye(2), [[1.0, 2.0], [2.0, 4.0]]]))


# pinv.py:191 — damped's default λ is 0.1: singular values σ inverted as σ/(σ² + 0.01)
def test_damped_default_lambda_is_a_tenth():
    assert_allclose(pinv.damped([[2.0, 0.0]]), [[2.0 / 4.01], [0.0]])


# pinv.py:293, 294, 303 — pseudo_inverse on stacks of any shape: the determinant tests' exponent is the
# matrix size m (n), not a stack axis (mutants shape[-0] / shape[1]: an all-NaN J⁺ for 10 stacked sheet
# Jacobians; for a (2, 12) grid of pose Jacobians NaN everywhere, or a broadcast error where one is singular)
def test_pseudo_inverse_of_stacks_equals_each_matrix_alone():
    J = ARM.jacobian(Q0)
    assert_allclose(pinv.pseudo_inverse(np.stack([J] * 10), "right"), np.stack([pinv.right(J)] * 10))
    rng = np.random.default_rng(3)
    q = np.stack([rng.uniform(-3, 3, (2, 12)), rng.uniform(-1.2, 1.2, (2, 12)), rng.uniform(5, 10, (2, 12))], -1)
    q[0, 0] = deg(0, 90, 8)                            # singular: det = 10 cos 90° = 0
    Jp = ARM.jacobian(q, pose=True)
    inv = pinv.pseudo_inverse(Jp, "inv")
    assert np.isnan(inv[0, 0]).all()
    assert_allclose(inv[0, 1:], np.linalg.inv(Jp[0, 1:]))
    assert_allclose(inv[1], np.linalg.inv(Jp[1]))


# pinv.py:110 — the right pseudo-inverse applies to a square non-singular A (m <= n), and is A⁻¹ there
# (mutant `>=`: the 3×3 pose Jacobian is refused as "not wide")
def test_right_pseudo_inverse_of_a_square_matrix_is_its_inverse():
    J = ARM.jacobian(deg(30, 60, 8), pose=True)
    assert_allclose(pinv.right(J), np.linalg.inv(J), atol=1e-12)


# det(AAᵀ) formed from AAᵀ in floating point is off by about 1e-16 (tr AAᵀ)^m, far above the test's
# ε² (tr AAᵀ)^m = 1e-20 (...): for a rank-deficient A whose rows are dependent only up to rounding,
# "right" gave a finite (wrong) matrix instead of NaN for about 6 in 10, and solve_batch's Newton step
# missed the rank loss where solve's caught it (a frozen l2 on the stretched arm: a wrong basin label).
def test_right_pseudo_inverse_is_nan_for_rank_deficient_matrices_up_to_rounding():
    rng = np.random.default_rng(5)
    for m, n in [(2, 2), (2, 3), (2, 5), (3, 3), (3, 4)]:
        A = rng.normal(size=(50, m, m - 1)) @ rng.normal(size=(50, m - 1, n))
        assert np.isnan(pinv.pseudo_inverse(A, "right")).all()
    assert np.isnan(pinv.pseudo_inverse(ARM.jacobian(deg(30, 90, 7), pose=True), "right")).all()

