import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose

from planar_arm import PS05_ARM, deg, pinv

from conftest import random_q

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


def _matrices_of_every_rank(rng, n):
    """Stacked 2×n matrices: random (rank 2), nearly and exactly rank 1, a zero row, zero."""
    A = rng.normal(size=(60, 2, n))
    A[10:20, 1] = A[10:20, 0] * rng.normal(size=(10, 1))                 # rank 1
    A[20:30, 1] = 2 * A[20:30, 0] + 1e-13 * rng.normal(size=(10, n))    # rank 1 below the cutoff
    A[30:35, 0] = 0.0                                                     # a zero row
    A[35:40] = 0.0                                                        # zero
    A[40:50, :, -1] = 0.0                                                 # a frozen (zeroed) joint
    return A


@pytest.mark.parametrize("n", [2, 3, 5])
def test_svd_on_columns_equals_the_svd_pseudo_inverse(rng, n):
    """The closed form the solvers use, against LAPACK's SVD, on arrays and on floats."""
    from planar_arm._columns import ARRAYS, FLOATS
    A, b = _matrices_of_every_rank(rng, n), rng.normal(size=(60, 2))
    expected = (pinv.svd(A).pinv @ b[..., None])[..., 0]
    with np.errstate(all="ignore"):
        columns = pinv._svd_columns(np.moveaxis(A, 0, -1), b.T, xp=ARRAYS)
    assert_allclose(np.array(columns).T, expected, atol=1e-9)
    for Ai, bi, xi in zip(A, b, expected):
        assert_allclose(pinv._svd_columns(Ai.tolist(), bi.tolist(), xp=FLOATS), xi, atol=1e-9)


def test_right_and_damped_on_columns_equal_the_matrix_formulas(rng):
    from planar_arm._columns import FLOATS
    A, b = rng.normal(size=(20, 2, 3)), rng.normal(size=(20, 2))
    for lam2, reference in ((0.0, pinv.right(A)), (0.09, pinv.damped(A, 0.3))):
        for Ai, bi, Pi in zip(A, b, reference):
            x, det, trace = pinv._right_columns(Ai.tolist(), bi.tolist(), lam2, FLOATS)
            assert_allclose(x, Pi @ bi, atol=1e-12)
            G = Ai @ Ai.T + lam2 * np.eye(2)
            assert_allclose((det, trace), (np.linalg.det(G), np.trace(G)), rtol=1e-12)
    # a singular Gram matrix divides by zero: IEEE results on floats too, never ZeroDivisionError
    x, det, _ = pinv._right_columns([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0]], [1.0, 0.0], 0.0, FLOATS)
    assert det == 0.0 and all(np.isinf(v) or np.isnan(v) for v in x)


def test_inverse_on_columns_is_cramers_rule(rng):
    from planar_arm._columns import ARRAYS, FLOATS
    A, b = rng.normal(size=(30, 3, 3)), rng.normal(size=(30, 3))
    A[0] = [[1, 2, 3], [2, 4, 6], [0, 1, 1]]                           # singular
    with np.errstate(divide="ignore", invalid="ignore"):                 # the singular one
        x, det, frob = pinv._inverse_columns(np.moveaxis(A, 0, -1), b.T, ARRAYS)
    assert_allclose(det, np.linalg.det(A), atol=1e-12)
    assert_allclose(frob, np.linalg.norm(A, axis=(-2, -1)))
    assert_allclose(np.array(x).T[1:], np.linalg.solve(A[1:], b[1:, :, None])[..., 0], atol=1e-9)
    xf, detf, _ = pinv._inverse_columns(A[1].tolist(), b[1].tolist(), FLOATS)
    assert_allclose(xf, np.linalg.solve(A[1], b[1]), atol=1e-12)
    assert abs(detf - np.linalg.det(A[1])) < 1e-12
