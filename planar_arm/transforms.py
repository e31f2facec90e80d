r"""Planar homogeneous transforms: the sheet's :math:`R(\cdot)` and :math:`T(\cdot)`.

A planar rigid motion is a 3×3 matrix acting on homogeneous points
:math:`(x, y, 1)^T`. :func:`rot` and :func:`trans` are batched: a scalar gives one matrix,
an input of shape ``(...)`` matrices of shape ``(..., 3, 3)``; :func:`wrap_angle` works entry by
entry; :func:`deg` makes one joint vector.
"""

import numpy as np

from ._validate import as_finite, as_float

__all__ = ["rot", "trans", "deg", "wrap_angle", "FULL_TURN"]

#: More than this (2π, and a hair for rounding) is more than a full turn: an angle written in
#: degrees where radians are expected. :meth:`planar_arm.arm.Arm.check` refuses it in a start,
#: and :mod:`planar_arm.ik`'s messages point it out in a pose's heading.
FULL_TURN = 2 * np.pi * (1 + 1e-9)


def rot(a):
    r"""Rotation about the origin by the angle `a` (radians).

    .. math::
        R(a) = \begin{pmatrix} \cos a & -\sin a & 0 \\
                               \sin a & \cos a & 0 \\ 0 & 0 & 1 \end{pmatrix}

    Parameters
    ----------
    a : array_like, shape (...)
        Angle in radians.

    Returns
    -------
    R : ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> rot(np.pi / 2).round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    a = as_finite(a, "a")
    c, s = np.cos(a), np.sin(a)
    R = np.zeros(a.shape + (3, 3))
    R[..., 0, 0], R[..., 0, 1] = c, -s
    R[..., 1, 0], R[..., 1, 1] = s, c
    R[..., 2, 2] = 1.0
    return R


def trans(l):
    r"""Translation by `l` along the current x axis.

    .. math::
        T(l) = \begin{pmatrix} 1 & 0 & l \\ 0 & 1 & 0 \\ 0 & 0 & 1 \end{pmatrix}

    Parameters
    ----------
    l : array_like, shape (...)
        Length of the translation.

    Returns
    -------
    T : ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> trans(10)
    array([[ 1.,  0., 10.],
           [ 0.,  1.,  0.],
           [ 0.,  0.,  1.]])
    """
    l = as_finite(l, "l")
    T = np.zeros(l.shape + (3, 3))
    T[..., 0, 0] = T[..., 1, 1] = T[..., 2, 2] = 1.0
    T[..., 0, 2] = l
    return T


def deg(*angles_and_lengths):
    """Joint vector in radians from the sheet's units (angles in degrees, then one length).

    All arguments but the last are angles in degrees; the last is a length and is
    kept as it is. ``deg(90, 0, 8)`` is the sheet's start ``q0``. For another
    joint order use :meth:`planar_arm.arm.Arm.from_degrees`.

    Parameters
    ----------
    *angles_and_lengths : float
        ``a1, a2, ..., l`` — revolute angles in degrees followed by one length.

    Returns
    -------
    q : ndarray, shape (n,)

    Examples
    --------
    >>> deg(90, 0, 8).round(6)
    array([1.570796, 0.      , 8.      ])
    """
    q = as_finite(angles_and_lengths, "angles_and_lengths")
    if q.ndim != 1:         # deg([90, 0, 8]) would leave every angle in degrees
        raise ValueError(f"deg takes the joint values as separate numbers, deg(90, 0, 8), got "
                         f"{', '.join(map(repr, angles_and_lengths))}: for an array use arm.from_degrees")
    q[:-1] = np.radians(q[:-1])
    return q


def wrap_angle(a):
    r"""Angle(s) in radians wrapped to (−π, π]: :math:`\pi - ((\pi - a) \bmod 2\pi)`.

    Examples
    --------
    >>> wrap_angle(np.array([np.pi, -np.pi, 3 * np.pi / 2])).round(6)
    array([ 3.141593,  3.141593, -1.570796])
    """
    with np.errstate(invalid="ignore"):               # ±inf has no direction: NaN, as NaN itself
        return np.pi - (np.pi - as_float(a, "a")) % (2 * np.pi)
