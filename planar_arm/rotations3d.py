r"""Three ways to put a 3-D orientation into K(q): Euler angles, rotation-matrix entries, quaternions.

In the plane the end-effector's orientation is one angle, α1 + α2. In space it is a
rotation R ∈ SO(3), and the IK error needs numbers for it. These small helpers let the
full-pose notebook compare the three usual choices:

* roll, pitch, yaw (3 numbers; singular at pitch = ±90°, "gimbal lock"),
* the 9 entries of R (no singularity, but 6 constraints tie them together),
* a unit quaternion (4 numbers, one constraint ‖q‖ = 1, and q and −q are the same rotation).

Angles are radians; quaternions are (w, x, y, z).
"""

import numpy as np

from ._validate import as_finite, as_vectors, scalar

__all__ = ["rot_x", "rot_y", "rot_z", "from_roll_pitch_yaw", "to_roll_pitch_yaw",
           "to_quaternion", "from_quaternion"]


def _axis_rotation(a, i, j):
    a = scalar(a, "a")
    R = np.eye(3)
    c, s = np.cos(a), np.sin(a)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def rot_x(a):
    """Rotation by `a` about the x axis, 3×3."""
    return _axis_rotation(a, 1, 2)


def rot_y(a):
    """Rotation by `a` about the y axis, 3×3."""
    return _axis_rotation(a, 2, 0)


def rot_z(a):
    """Rotation by `a` about the z axis, 3×3 (the planar R(a) in its upper-left block)."""
    return _axis_rotation(a, 0, 1)


def from_roll_pitch_yaw(roll, pitch, yaw):
    r"""R = Rz(yaw) · Ry(pitch) · Rx(roll): roll about x, then pitch about y, then yaw about z.

    Examples
    --------
    >>> np.allclose(from_roll_pitch_yaw(0, 0, 0.3)[:2, :2], [[np.cos(0.3), -np.sin(0.3)],
    ...                                                      [np.sin(0.3), np.cos(0.3)]])
    True
    """
    roll, pitch, yaw = (scalar(v, k) for v, k in ((roll, "roll"), (pitch, "pitch"), (yaw, "yaw")))
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def _rotation(R):
    R = as_finite(R, "R")
    if R.shape != (3, 3) or not np.allclose(R @ R.T, np.eye(3), atol=1e-9) or np.linalg.det(R) < 0:
        got = R.tolist() if R.shape == (3, 3) else f"shape {R.shape}"
        raise ValueError(f"R must be a 3×3 rotation matrix (orthogonal, det +1), got {got}")
    return R


def to_roll_pitch_yaw(R):
    """(roll, pitch, yaw) of a rotation matrix; at pitch = ±90° only roll − yaw (or + yaw) is defined.

    There (gimbal lock) roll and yaw turn about the same axis, and yaw is taken as 0.

    Examples
    --------
    >>> np.round(to_roll_pitch_yaw(from_roll_pitch_yaw(0.1, 0.2, 0.3)), 12)
    array([0.1, 0.2, 0.3])
    """
    R = _rotation(R)
    pitch = np.arcsin(np.clip(-R[2, 0], -1, 1))
    if np.hypot(R[2, 1], R[2, 2]) < 1e-12:      # cos(pitch) = 0: R = Ry(±90°) Rx(roll ∓ yaw)
        return np.array([np.arctan2(-R[2, 0] * R[0, 1], R[1, 1]), pitch, 0.0])
    return np.array([np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])])


def to_quaternion(R):
    r"""The unit quaternion (w, x, y, z) of a rotation matrix, with w ≥ 0.

    Uses the largest of w, x, y, z as the pivot, so it also works for half-turns
    (trace R = −1), where the short formula :math:`w = \sqrt{1 + \operatorname{tr} R}/2` gives
    w = 0 and x, y, z, found by dividing by w, are lost.

    Examples
    --------
    >>> to_quaternion(rot_z(np.pi / 2)).round(6) + 0.0
    array([0.707107, 0.      , 0.      , 0.707107])
    """
    R = _rotation(R)
    t = np.trace(R)
    squares = np.array([1 + t, 1 + 2 * R[0, 0] - t, 1 + 2 * R[1, 1] - t, 1 + 2 * R[2, 2] - t]) / 4
    k = int(np.argmax(squares))
    big = np.sqrt(squares[k])
    pairs = {  # 4·(product of the pivot with each component), from R's off-diagonal sums and differences
        0: [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]],
        1: [R[2, 1] - R[1, 2], R[0, 1] + R[1, 0], R[0, 2] + R[2, 0]],
        2: [R[0, 2] - R[2, 0], R[0, 1] + R[1, 0], R[1, 2] + R[2, 1]],
        3: [R[1, 0] - R[0, 1], R[0, 2] + R[2, 0], R[1, 2] + R[2, 1]],
    }[k]
    quat = np.insert(np.array(pairs) / (4 * big), k, big)      # the pivot at its place k
    return quat if quat[0] >= 0 else -quat


def from_quaternion(quat):
    """The rotation matrix of a quaternion (w, x, y, z), normalised first (its length does not matter);
    q and −q give the same matrix, whose entries are quadratic in q.

    Examples
    --------
    >>> np.allclose(from_quaternion([0, 0, 0, 1]), rot_z(np.pi))
    True
    """
    quat = as_vectors(quat, "quat", 4)
    if quat.ndim != 1 or not quat.any():
        raise ValueError(f"quat must be one non-zero 4-vector (w, x, y, z), got {quat}")
    quat = quat / np.abs(quat).max()        # first, so that the norm neither underflows nor overflows
    w, x, y, z = quat / np.linalg.norm(quat)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
