import numpy as np
import pytest
from numpy.testing import assert_allclose

from planar_arm import rotations3d as r3
from planar_arm.numdiff import central_differences


def random_rpy(rng, n):
    return np.column_stack([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1.5, 1.5, n),
                            rng.uniform(-np.pi, np.pi, n)])


def test_roll_pitch_yaw_round_trip(rng):
    for rpy in random_rpy(rng, 50):
        R = r3.from_roll_pitch_yaw(*rpy)
        assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert_allclose(r3.to_roll_pitch_yaw(R), rpy, atol=1e-9)


def test_quaternion_round_trip_and_sign(rng):
    for rpy in random_rpy(rng, 50):
        R = r3.from_roll_pitch_yaw(*rpy)
        quat = r3.to_quaternion(R)
        assert_allclose(np.linalg.norm(quat), 1.0)
        assert_allclose(r3.from_quaternion(quat), R, atol=1e-12)
        assert_allclose(r3.from_quaternion(-quat), R, atol=1e-12)


@pytest.mark.parametrize("R", [r3.rot_x(np.pi), r3.rot_y(np.pi), r3.rot_z(np.pi),
                               r3.from_roll_pitch_yaw(np.pi, 0.3, 0.0)])
def test_half_turns_have_quaternions(R):
    assert_allclose(r3.from_quaternion(r3.to_quaternion(R)), R, atol=1e-12)


def test_gimbal_lock_at_pitch_90():
    """At pitch = 90° only roll − yaw matters: the Jacobian of the 9 entries loses rank."""
    f = lambda rpy: r3.from_roll_pitch_yaw(*rpy).ravel()
    assert np.linalg.matrix_rank(central_differences(f, np.radians([20, 30, 40])), tol=1e-6) == 3
    assert np.linalg.matrix_rank(central_differences(f, np.radians([20, 90, 40])), tol=1e-6) == 2


@pytest.mark.parametrize("sign", [1, -1])
def test_an_exact_gimbal_lock_matrix_comes_back(sign):
    """R = Ry(±90°)·Rx(0.7) written with exact zeros: atan2(0, 0) once gave (0, ±π/2, 0), another R."""
    c, s = np.cos(0.7), np.sin(0.7)
    Ry = np.array([[0.0, 0.0, sign], [0.0, 1.0, 0.0], [-sign, 0.0, 0.0]])
    R = Ry @ np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    rpy = r3.to_roll_pitch_yaw(R)
    assert_allclose(rpy, [0.7, sign * np.pi / 2, 0.0], atol=1e-12)
    assert_allclose(r3.from_roll_pitch_yaw(*rpy), R, atol=1e-12)


def test_planar_rotation_is_the_z_block():
    from planar_arm.transforms import rot
    assert_allclose(r3.rot_z(0.7)[:2, :2], rot(0.7)[:2, :2])


@pytest.mark.parametrize("f, bad", [(r3.to_quaternion, np.ones((3, 3))), (r3.to_roll_pitch_yaw, np.eye(2)),
                                    (r3.from_quaternion, [0, 0, 0, 0]), (r3.rot_x, np.nan)])
def test_bad_input(f, bad):
    with pytest.raises(ValueError):
        f(bad)


def test_central_differences_of_known_functions():
    assert_allclose(central_differences(np.sin, np.array([0.3])), [[np.cos(0.3)]], atol=1e-9)
    x = np.array([[1.0, 2.0], [3.0, -1.0]])
    g = central_differences(lambda x: x[..., 0] ** 2 + 3 * x[..., 1], x)
    assert_allclose(g, [[2, 3], [6, 3]], atol=1e-8)
    with pytest.raises(ValueError, match="h must"):
        central_differences(np.sin, [0.0], h=0)


def test_a_square_matrix_that_is_no_rotation_is_quoted_not_its_shape():
    """It said 'R must be a 3×3 rotation matrix (…), got shape (3, 3)': the shape it asked for."""
    with pytest.raises(ValueError, match=r"rotation matrix \(orthogonal, det \+1\), got \[\[2\.0, 0\.0, 0\.0\]"):
        r3.to_quaternion(2 * np.eye(3))
    with pytest.raises(ValueError, match=r"got shape \(4, 4\)"):
        r3.to_quaternion(np.eye(4))


@pytest.mark.parametrize("scale", [1e-300, 1e300])
def test_a_quaternion_of_any_length_is_normalised(scale):
    """Its length does not matter: at 1e-300 the norm underflowed to 0 ('quat must be one non-zero
    4-vector, got [1e-300 ...]'), at 1e300 it overflowed (a RuntimeWarning, and the identity)."""
    assert_allclose(r3.from_quaternion([scale, 0, 0, scale]), r3.rot_z(np.pi / 2), atol=1e-15)
