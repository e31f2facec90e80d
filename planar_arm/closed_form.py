r"""Exact formulas for the sheet's arm :math:`R(\alpha_1)T(l_1)R(\alpha_2)T(l_2)`: ground truth.

These are written out by hand (the sheet's multiplied-out matrices) and never call
:class:`planar_arm.arm.Arm`, so the tests can compare two independent routes; they take only
the numbers l1 and l2's limits from :mod:`planar_arm.arm` (:data:`~planar_arm.arm.L1`,
:data:`~planar_arm.arm.L2_LIMITS`).

* :func:`position`, :func:`jacobian` — the sheet's K(q) and J = DK, term by term;
* :func:`position_family` — every solution of K(q) = t: for each l2, two elbows;
* :func:`pose_solutions` — every solution of the full-pose problem (a quadratic in l2).
"""

from typing import NamedTuple

import numpy as np

from ._validate import as_finite, as_vector, as_vectors, positive
from .arm import L1, L2_LIMITS
from .transforms import wrap_angle as wrap

__all__ = ["position", "jacobian", "pose_jacobian_det", "PositionFamily", "position_family",
           "pose_solutions", "L1", "L2_LIMITS"]


def position(q, l1=L1):
    r"""The sheet's K(q), multiplied out.

    .. math::
        x_e = c\alpha_1 c\alpha_2\, l_2 - s\alpha_1 s\alpha_2\, l_2 + l_1 c\alpha_1,\qquad
        y_e = s\alpha_1 c\alpha_2\, l_2 + c\alpha_1 s\alpha_2\, l_2 + l_1 s\alpha_1

    Parameters
    ----------
    q : array_like, shape (..., 3)
        (α1, α2, l2) in radians and length units.
    """
    a1, a2, l2 = np.moveaxis(as_vectors(q, "q", 3), -1, 0)
    l1 = positive(l1, "l1")
    c1, s1, c2, s2 = np.cos(a1), np.sin(a1), np.cos(a2), np.sin(a2)
    return np.stack([c1 * c2 * l2 - s1 * s2 * l2 + l1 * c1,
                     s1 * c2 * l2 + c1 * s2 * l2 + l1 * s1], axis=-1)


def jacobian(q, l1=L1):
    r"""The sheet's J = DK (2×3), each entry differentiated by hand.

    Returns
    -------
    J : ndarray, shape (..., 2, 3)
    """
    a1, a2, l2 = np.moveaxis(as_vectors(q, "q", 3), -1, 0)
    l1 = positive(l1, "l1")
    c1, s1, c2, s2 = np.cos(a1), np.sin(a1), np.cos(a2), np.sin(a2)
    row_x = [-s1 * c2 * l2 - c1 * s2 * l2 - l1 * s1, -c1 * s2 * l2 - s1 * c2 * l2, c1 * c2 - s1 * s2]
    row_y = [c1 * c2 * l2 - s1 * s2 * l2 + l1 * c1, -s1 * s2 * l2 + c1 * c2 * l2, s1 * c2 + c1 * s2]
    return np.stack([np.stack(row_x, -1), np.stack(row_y, -1)], axis=-2)


def pose_jacobian_det(q, l1=L1):
    r"""det of the 3×3 pose Jacobian: :math:`l_1 \cos\alpha_2` (zero at α2 = ±90°)."""
    return positive(l1, "l1") * np.cos(as_vectors(q, "q", 3)[..., 1])


def _interval(limits):
    """l2's `limits` as (lower, upper), 0 <= lower < upper."""
    a = as_finite(limits, "limits")
    if a.shape != (2,) or not 0 <= a[0] < a[1]:
        raise ValueError(f"limits must be (lower, upper) with 0 <= lower < upper, got {limits!r}")
    return float(a[0]), float(a[1])


class PositionFamily(NamedTuple):
    r"""All solutions of K(q) = t, sampled along l2.

    Attributes
    ----------
    l2 : ndarray, shape (k,)
        The sampled prismatic lengths.
    q : ndarray, shape (2, k, 3)
        ``q[b, i]`` is the solution on branch b at ``l2[i]``: branch 0 has α2 ≥ 0
        (the second link turns counter-clockwise, so the elbow sits to the right of the line from
        the base to t), branch 1 has α2 ≤ 0 (at α2 = 0, the arm stretched, both rows hold the same
        solution, which ``convergence.branch_of`` counts as branch 0; folded back, at r = |l1 − l2| > 0,
        they hold one configuration too, as α2 = 180° and −180°). NaN where that l2 cannot reach t.
    """

    l2: np.ndarray
    q: np.ndarray


def position_family(target, l2=None, l1=L1, limits=L2_LIMITS):
    r"""The position problem's solution family: for every l2, the two elbows.

    With :math:`r = \lVert t \rVert`, the law of cosines gives
    :math:`\cos\alpha_2 = (r^2 - l_1^2 - l_2^2) / (2 l_1 l_2)`, so :math:`\alpha_2 = \pm\arccos(\cdot)`,
    and :math:`\alpha_1 = \operatorname{atan2}(y, x)
    - \operatorname{atan2}(l_2 \sin\alpha_2, l_1 + l_2\cos\alpha_2)`.
    A length l2 reaches t exactly when :math:`|l_1 - l_2| \le r \le l_1 + l_2`.

    Parameters
    ----------
    target : array_like, shape (2,)
    l2 : array_like, shape (k,), optional
        Where to sample (lengths > 0); default 201 points over ``limits``.

    Returns
    -------
    PositionFamily

    Examples
    --------
    >>> fam = position_family([5, 10], l2=[8.0])
    >>> np.degrees(fam.q[:, 0, :2]).round(3)
    array([[  19.491,  104.108],
           [ 107.379, -104.108]])
    """
    t = as_vector(target, "target", 2)
    l1, limits = positive(l1, "l1"), _interval(limits)
    l2 = np.linspace(*limits, 201) if l2 is None else np.atleast_1d(as_finite(l2, "l2"))
    if l2.ndim != 1 or not (l2 > 0).all():        # a length, as l1 (at l2 = 0, c2 divides by zero)
        raise ValueError(f"l2 must be a length > 0 or a 1-D array of them, got {l2}")
    r2 = t @ t
    with np.errstate(invalid="ignore"):
        c2 = (r2 - l1 * l1 - l2**2) / (2 * l1 * l2)
        reachable = np.abs(c2) <= 1 + 1e-12
        a2 = np.where(reachable, np.arccos(np.clip(c2, -1, 1)), np.nan)
    q = np.empty((2, l2.size, 3))
    for b, sign in enumerate((1.0, -1.0)):
        a2b = sign * a2
        a1 = np.arctan2(t[1], t[0]) - np.arctan2(l2 * np.sin(a2b), l1 + l2 * np.cos(a2b))
        q[b] = np.stack([wrap(a1), a2b, np.where(reachable, l2, np.nan)], axis=-1)
    return PositionFamily(l2, q)


def pose_solutions(target, l1=L1, limits=L2_LIMITS):
    r"""Every solution of the full-pose problem K(q) = (x, y, θ).

    The orientation fixes :math:`\alpha_1 + \alpha_2 = \theta`, so the second link points
    along :math:`u = (\cos\theta, \sin\theta)` and the elbow is :math:`p - l_2 u`, which must
    lie on the circle of radius l1:
    :math:`l_2^2 - 2 (p\cdot u)\, l_2 + \lVert p \rVert^2 - l_1^2 = 0`, a quadratic in l2.
    Its real roots within the limits give :math:`\alpha_1 = \operatorname{atan2}(p - l_2 u)`
    and :math:`\alpha_2 = \theta - \alpha_1`.

    Parameters
    ----------
    target : array_like, shape (3,)
        (x, y, θ), θ in radians.

    Returns
    -------
    q : ndarray, shape (k, 3)
        k = 0, 1 or 2 solutions, sorted by l2, with α1, α2 wrapped to (−π, π].

    Examples
    --------
    The pose of q = (30°, 60°, 8) has one solution within l2 ∈ [5, 10] (the other root
    of the quadratic, l2 ≈ 18, is too long), and (5, 10) at θ = 45° has none:

    >>> from planar_arm import PS05_ARM, deg
    >>> q = pose_solutions(PS05_ARM.pose(deg(30, 60, 8)))
    >>> np.degrees(q[:, :2]).round(6) + 0.0, q[:, 2].round(6)
    (array([[30., 60.]]), array([8.]))
    >>> pose_solutions([5, 10, np.radians(45)]).shape
    (0, 3)
    """
    t = as_vector(target, "target", 3)
    l1, (lo, hi) = positive(l1, "l1"), _interval(limits)
    p, theta = t[:2], t[2]
    u = np.array([np.cos(theta), np.sin(theta)])
    b = p @ u
    disc = b * b - (p @ p - l1 * l1)
    # A double root (α2 = ±90°, where the pose Jacobian is singular) has disc = 0, which rounds to
    # either side of 0: a few ulp of the terms below 0 still count as that root.
    if disc < -1e-12 * (b * b + p @ p + l1 * l1):
        return np.empty((0, 3))
    disc = max(disc, 0.0)
    roots = np.unique(np.array([b - np.sqrt(disc), b + np.sqrt(disc)]))
    roots = roots[(roots >= lo - 1e-12) & (roots <= hi + 1e-12)]
    elbow = p - roots[:, None] * u          # one row per root
    a1 = np.arctan2(elbow[:, 1], elbow[:, 0])
    return np.stack([wrap(a1), wrap(theta - a1), roots], axis=-1)
