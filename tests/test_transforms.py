import numpy as np
import pytest
from numpy.testing import assert_allclose

from planar_arm.transforms import deg, rot, trans, wrap_angle


def test_rot_and_trans_act_on_homogeneous_points():
    p = rot(np.pi / 2) @ trans(10) @ [0, 0, 1]
    assert_allclose(p, [0, 10, 1], atol=1e-12)


def test_rotations_compose_and_are_orthogonal(rng):
    a, b = rng.uniform(-7, 7, (2, 50))
    assert_allclose(rot(a) @ rot(b), rot(a + b), atol=1e-12)
    R = rot(a)[:, :2, :2]
    assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(2), R.shape), atol=1e-12)
    assert_allclose(np.linalg.det(R), 1.0)


def test_translations_add_and_batch():
    assert_allclose(trans([2.0, 3.0]) @ trans([5.0, 1.0]), trans([7.0, 4.0]))
    assert rot(np.zeros((4, 5))).shape == (4, 5, 3, 3)


def test_deg_converts_all_but_the_last():
    assert_allclose(deg(90, 0, 8), [np.pi / 2, 0, 8])


@pytest.mark.parametrize("a", [np.pi, -np.pi, 3 * np.pi, 0.3, -0.3 + 4 * np.pi])
def test_wrap_angle_lands_in_half_open_interval(a):
    w = wrap_angle(a)
    assert -np.pi < w <= np.pi
    assert_allclose(np.cos(w), np.cos(a), atol=1e-12)
    assert_allclose(np.sin(w), np.sin(a), atol=1e-12)


@pytest.mark.parametrize("f", [rot, trans])
@pytest.mark.parametrize("bad", [np.nan, np.inf, "ten", [1.0, np.nan]])
def test_bad_input_names_the_argument(f, bad):
    with pytest.raises(ValueError, match=r"^(a|l) must"):
        f(bad)


def test_wrap_angle_is_the_textbook_formula_to_the_last_bit(rng):
    a = np.concatenate([rng.uniform(-50, 50, 10000), [0.0, -0.0, np.pi, -np.pi, 3 * np.pi, -2 * np.pi, 1e-300]])
    expected = np.pi - (np.pi - a) % (2 * np.pi)
    assert np.array_equal(wrap_angle(a), expected)
    assert np.array_equal(np.signbit(wrap_angle(a)), np.signbit(expected))


def test_wrap_angle_of_an_infinite_angle_is_nan_without_a_warning():
    """An angle of ±inf has no direction: NaN, as for NaN, and no numpy RuntimeWarning (an error here)."""
    assert np.isnan(wrap_angle(np.array([np.inf, -np.inf, np.nan]))).all()
