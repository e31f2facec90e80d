"""The two number types of the solvers' kernels: Python floats and 1-D arrays."""
import math

import numpy as np
import pytest

from planar_arm._columns import ARRAYS, FLOATS, dot, stack


@pytest.mark.parametrize("a, b", [(1.0, 0.0), (-1.0, 0.0), (0.0, 0.0), (math.nan, 0.0), (1.0, -0.0),
                                  (-2.0, -0.0), (3.0, 2.0), (math.inf, 0.0)])
def test_float_division_follows_ieee_like_numpy(a, b):
    with np.errstate(all="ignore"):
        expected = np.divide(a, b)
    got = FLOATS.divide(a, b)
    assert (math.isnan(got) and np.isnan(expected)) or got == expected


def test_float_trigonometry_of_non_finite_angles_is_nan_like_numpy():
    for a in (math.inf, -math.inf, math.nan):
        assert math.isnan(FLOATS.cos(a)) and math.isnan(FLOATS.sin(a))
    assert FLOATS.cos(0.5) == math.cos(0.5)


def test_the_two_namespaces_agree_elementwise():
    values = np.array([-2.5, -0.0, 0.0, 0.3, 7.0])
    other = np.array([1.0, -3.0, 0.2, 0.3, -1.0])
    for name in ("maximum", "minimum"):
        assert np.array_equal(getattr(ARRAYS, name)(values, other),
                              [getattr(FLOATS, name)(a, b) for a, b in zip(values, other)])
    mask = values > 0
    assert np.array_equal(ARRAYS.where(mask, values, other),
                          [FLOATS.where(m, a, b) for m, a, b in zip(mask, values, other)])
    assert ARRAYS.any(mask) and not ARRAYS.all(mask) and FLOATS.any(True) and not FLOATS.all(False)
    assert ARRAYS.any(True) and not ARRAYS.any(False)          # plain bools are masks too
    assert list(ARRAYS.not_(mask)) == [FLOATS.not_(m) for m in mask]


def test_dot_and_stack():
    u, v = [1.0, np.array([2.0, 3.0])], [4.0, 5.0]
    assert np.array_equal(dot(u, v), [14.0, 19.0])
    assert stack([1.0, np.array([2.0, 3.0])]).tolist() == [[1.0, 1.0], [2.0, 3.0]]
