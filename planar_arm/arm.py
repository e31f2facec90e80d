r"""A planar serial arm as an ordered chain of elementary transforms.

The sheet's arm is the chain :math:`R(\alpha_1)\,T(l_1)\,R(\alpha_2)\,T(l_2)` with
:math:`l_1 = 10` fixed and :math:`l_2 \in [5, 10]` a prismatic joint. Another planar
arm is one line::

    Arm(revolute("a1"), link(4), revolute("a2"), link(3), revolute("a3"), link(2))

Every method is batched over leading axes: ``q`` of shape ``(..., n)`` gives results
of shape ``(..., ...)``, so a grid of 40,000 configurations costs one call.
Angles are radians throughout; :meth:`Arm.from_degrees` and :meth:`Arm.to_degrees`
convert at the surface.
"""

from dataclasses import dataclass

import numpy as np

from . import transforms
from ._columns import ARRAYS, stack
from ._validate import as_finite, as_vectors

__all__ = ["Element", "revolute", "prismatic", "link", "Arm", "PS05_ARM"]


@dataclass(frozen=True)
class Element:
    """One factor of the chain: a revolute joint R(q), a prismatic joint T(q) or a fixed link T(length).

    Attributes
    ----------
    kind : {"revolute", "prismatic", "link"}
    name : str or None
        The joint's name (``"a1"``); None for a fixed link.
    length : float
        The fixed link's length (0 for joints).
    limits : tuple of float
        ``(lower, upper)`` for a joint (radians or length units); ``(-inf, inf)`` means none.
    label : str
        How prose and sliders write the joint (``"α1"``).
    """

    kind: str
    name: str | None = None
    length: float = 0.0
    limits: tuple = (-np.inf, np.inf)
    label: str | None = None

    @property
    def is_joint(self):
        return self.kind != "link"


def _limits(limits, name):
    lo, hi = as_finite(np.nan_to_num(np.asarray(limits, float), posinf=1e300, neginf=-1e300),
                       f"limits of {name}")
    if not lo < hi:
        raise ValueError(f"limits of {name} must satisfy lower < upper, got ({lo}, {hi})")
    return (-np.inf if lo <= -1e300 else float(lo), np.inf if hi >= 1e300 else float(hi))


def revolute(name, limits=(-np.inf, np.inf), label=None):
    """A revolute joint R(q) named `name`; `limits` in radians (default: none)."""
    return Element("revolute", name, 0.0, _limits(limits, name), label or name)


def prismatic(name, limits, label=None):
    """A prismatic joint T(q) along the current x axis, with length `limits` (lower, upper).

    The lower limit must be >= 0: the joint extends, it does not fold back.
    """
    lo, hi = _limits(limits, name)
    if lo < 0 or not np.isfinite(hi):
        raise ValueError(f"limits of {name} must be finite and >= 0, got ({lo}, {hi})")
    return Element("prismatic", name, 0.0, (lo, hi), label or name)


def link(length):
    """A fixed link T(length) along the current x axis."""
    length = float(as_finite(length, "length"))
    if length <= 0:
        raise ValueError(f"length must be > 0, got {length}")
    return Element("link", None, length)


class Arm:
    """A planar serial chain of revolute joints, prismatic joints and fixed links.

    Parameters
    ----------
    *elements : Element
        The chain from the base outwards, as made by :func:`revolute`,
        :func:`prismatic` and :func:`link`.
    name : str, optional
        A title for plots.

    Attributes
    ----------
    elements : tuple of Element
    joints : tuple of Element
        The joints, in the order of the entries of ``q``.
    n : int
        Number of degrees of freedom (length of ``q``).
    limits : ndarray, shape (n, 2)
    revolute_mask : ndarray of bool, shape (n,)
    reach : float
        The largest distance from the base the end-effector can have.
    """

    def __init__(self, *elements, name="planar arm"):
        if not elements or not all(isinstance(e, Element) for e in elements):
            raise ValueError("an Arm needs at least one Element (revolute, prismatic or link)")
        self.elements = tuple(elements)
        self.joints = tuple(e for e in elements if e.is_joint)
        if not self.joints:
            raise ValueError("an Arm needs at least one joint")
        names = [j.name for j in self.joints]
        if len(set(names)) != len(names):
            raise ValueError(f"joint names must be distinct, got {names}")
        self.name = name
        self.n = len(self.joints)
        self.limits = np.array([j.limits for j in self.joints], dtype=float)
        self.revolute_mask = np.array([j.kind == "revolute" for j in self.joints])
        self.reach = sum(e.length for e in elements) + sum(
            j.limits[1] for j in self.joints if j.kind == "prismatic")
        # Which entry of q drives each element (-1 for fixed links).
        index = iter(range(self.n))
        self._q_index = np.array([next(index) if e.is_joint else -1 for e in elements])
        # The walk's plan: per element (turns?, its q entry or -1, fixed length); then which
        # elements are the revolute joints (pivots) and the prismatic ones (sliders), with their q entry.
        self._plan = tuple((e.kind == "revolute", int(i), e.length) for e, i in zip(elements, self._q_index))
        self._pivots = tuple((k, i) for k, (turns, i, _) in enumerate(self._plan) if turns)
        self._sliders = tuple((k, i) for k, (turns, i, _) in enumerate(self._plan) if not turns and i >= 0)
        self._rotates = np.array([e.kind == "revolute" for e in elements])
        self._fixed_length = np.array([e.length for e in elements])

    def __repr__(self):
        return "Arm(" + " ".join(self.factor_labels()) + ")"

    def factor_labels(self, q=None, number="{:g}".format):
        """The chain's factors as text: ``T(10)``, and ``R(α1)`` or, given q, ``R(α1 = 90°)``.

        Parameters
        ----------
        q : array_like, shape (n,), optional
            Joint values (radians) to show; angles are shown in degrees.
        number : callable
            Formats a value.

        Examples
        --------
        >>> PS05_ARM.factor_labels(deg(90, 0, 8))
        ['R(α1 = 90°)', 'T(10)', 'R(α2 = 0°)', 'T(l2 = 8)']
        """
        shown = iter(self.to_degrees(q)) if q is not None else None
        labels = []
        for e in self.elements:
            if e.kind == "link":
                labels.append(f"T({number(e.length)})")
            elif shown is None:
                limits = "" if e.kind == "revolute" else f" in [{number(e.limits[0])}, {number(e.limits[1])}]"
                labels.append(("R" if e.kind == "revolute" else "T") + f"({e.label}{limits})")
            else:
                unit = "°" if e.kind == "revolute" else ""
                labels.append(("R" if e.kind == "revolute" else "T") + f"({e.label} = {number(next(shown))}{unit})")
        return labels

    # ---- units at the surface -------------------------------------------------
    def from_degrees(self, q_deg):
        """Joint vector(s) in radians from angles in degrees (lengths unchanged).

        Parameters
        ----------
        q_deg : array_like, shape (..., n)

        Examples
        --------
        >>> PS05_ARM.from_degrees([90, 0, 8]).round(6)
        array([1.570796, 0.      , 8.      ])
        """
        q = as_vectors(q_deg, "q", self.n).copy()
        q[..., self.revolute_mask] = np.radians(q[..., self.revolute_mask])
        return q

    def to_degrees(self, q):
        """Joint vector(s) with the angles in degrees (lengths unchanged); the inverse of from_degrees."""
        q = as_vectors(q, "q", self.n).copy()
        q[..., self.revolute_mask] = np.degrees(q[..., self.revolute_mask])
        return q

    # ---- checks ------------------------------------------------------------------
    def check(self, q, check_limits=True):
        """`q` as a float array of shape (..., n); ValueError if it is malformed or outside the limits."""
        q = as_vectors(q, "q", self.n)
        if check_limits:
            slack = 1e-9 * (1 + np.abs(self.limits))
            low = q < self.limits[:, 0] - slack[:, 0]
            high = q > self.limits[:, 1] + slack[:, 1]
            if np.any(low | high):
                i = int(np.nonzero(np.any((low | high).reshape(-1, self.n), axis=0))[0][0])
                bad = q[..., i][(low | high)[..., i]].flat[0]
                lo, hi = self.limits[i]
                raise ValueError(f"{self.joints[i].name} = {bad:g} is outside its limits [{lo:g}, {hi:g}]")
        return q

    def clip(self, q):
        """`q` with every joint clipped into its limits."""
        return np.clip(q, self.limits[:, 0], self.limits[:, 1])

    def at_limit(self, q, tol=1e-9):
        """Boolean array (..., n): which joints sit on a limit."""
        lo, hi = self.limits[:, 0], self.limits[:, 1]
        with np.errstate(invalid="ignore"):
            return (np.isfinite(lo) & (np.abs(q - lo) <= tol * (1 + np.abs(lo)))) | (
                np.isfinite(hi) & (np.abs(q - hi) <= tol * (1 + np.abs(hi))))

    # ---- the chain -------------------------------------------------------------
    def _values(self, q):
        """Each element's value: its joint's q entry, or its fixed length. Shape (..., m)."""
        return np.where(self._q_index >= 0, q[..., np.maximum(self._q_index, 0)], self._fixed_length)

    def _chain(self, q):
        """Heading after every element, (..., m), and every frame's origin, (..., m + 1, 2)."""
        phi, x, y = self._headings_and_points(q)
        points = np.zeros(q.shape[:-1] + (len(self.elements) + 1, 2))
        points[..., 1:, 0], points[..., 1:, 1] = x, y
        return phi, points

    def _walk(self, qc, xp=ARRAYS):
        """Walk the chain on joint columns ``qc`` (n columns: floats, or arrays of one shape).

        Returns, for each element, the tuple (φ, cos φ, sin φ, x, y) after it: the heading,
        and the origin of the frame that follows it. Cosine and sine are filled in at the
        elements that translate (links and prismatic joints; None at revolute joints), and
        computed once per heading. ``xp`` is :data:`~planar_arm._columns.FLOATS` or ``ARRAYS``.
        """
        heading, c, s, px, py = 0.0, 1.0, 0.0, 0.0, 0.0
        after = []
        for turns, i, length in self._plan:
            value = qc[i] if i >= 0 else length
            if turns:
                heading, c = heading + value, None
                after.append((heading, None, None, px, py))
                continue
            if c is None:
                c, s = xp.cos(heading), xp.sin(heading)
            px, py = px + value * c, py + value * s
            after.append((heading, c, s, px, py))
        return after

    def _headings_and_points(self, q):
        """φ_i (heading after element i) and the origin (x_i, y_i) after element i, each (..., m)."""
        phi, x, y = (np.empty(q.shape[:-1] + (len(self.elements),)) for _ in range(3))
        for k, (heading, _, _, px, py) in enumerate(self._walk(np.moveaxis(q, -1, 0))):
            phi[..., k], x[..., k], y[..., k] = heading, px, py
        return phi, x, y

    def _kinematics(self, qc, pose=False, jacobian=True, xp=ARRAYS):
        """K(q) (or the pose) and J on joint columns ``qc``, as in :meth:`_walk`.

        Returns ``x``, a tuple of m columns, and ``J``, a list of m rows of n columns
        (``J[i][j]`` = ∂x_i/∂q_j; the constant entries of the pose row are numbers), or None
        with ``jacobian=False``.
        """
        after = self._walk(qc, xp)
        heading, _, _, ex, ey = after[-1]
        x = (ex, ey, heading) if pose else (ex, ey)
        if not jacobian:
            return x, None
        J = [[None] * self.n for _ in x]
        for k, i in self._pivots:
            # A revolute element does not translate: the origin after it is its pivot.
            _, _, _, px, py = after[k]
            J[0][i], J[1][i] = py - ey, ex - px
        for k, i in self._sliders:
            # A prismatic joint pushes along its own heading.
            _, c, s, _, _ = after[k]
            J[0][i], J[1][i] = c, s
        if pose:
            J[2] = [1.0 if turns else 0.0 for turns in self.revolute_mask]
        return x, J

    def elementary(self, q, check_limits=True):
        r"""The chain's factors at `q`, e.g. :math:`R(\alpha_1), T(l_1), R(\alpha_2), T(l_2)`.

        Parameters
        ----------
        q : array_like, shape (..., n)

        Returns
        -------
        A : ndarray, shape (..., m, 3, 3)
            ``A[..., i, :, :]`` is element i's homogeneous matrix.
        """
        q = self.check(q, check_limits)
        v = self._values(q)
        return np.where(self._rotates[:, None, None], transforms.rot(v), transforms.trans(v))

    def frames(self, q, check_limits=True):
        r"""Every frame in world coordinates: :math:`F_0 = I, F_k = A_1 \cdots A_k`.

        This is the sheet's route, literally: the product of the homogeneous factors.

        Parameters
        ----------
        q : array_like, shape (..., n)

        Returns
        -------
        F : ndarray, shape (..., m + 1, 3, 3)
            ``F[..., -1, :2, 2]`` is the end-effector position K(q).

        Examples
        --------
        >>> PS05_ARM.frames(deg(90, 0, 8))[-1].round(12) + 0.0
        array([[ 0., -1.,  0.],
               [ 1.,  0., 18.],
               [ 0.,  0.,  1.]])
        """
        A = self.elementary(q, check_limits)
        F = np.empty(A.shape[:-3] + (A.shape[-3] + 1, 3, 3))
        F[..., 0, :, :] = np.eye(3)
        for i in range(A.shape[-3]):
            F[..., i + 1, :, :] = F[..., i, :, :] @ A[..., i, :, :]
        return F

    def points(self, q, check_limits=True):
        """The origins of all frames F0…Fm (for drawing), shape (..., m + 1, 2)."""
        return self._chain(self.check(q, check_limits))[1]

    def position(self, q, check_limits=True):
        r"""Forward kinematics :math:`K(q) = (x_e, y_e)`.

        Parameters
        ----------
        q : array_like, shape (..., n)

        Returns
        -------
        p : ndarray, shape (..., 2)

        Examples
        --------
        >>> PS05_ARM.position(deg(90, 0, 8)).round(12) + 0.0
        array([ 0., 18.])
        """
        return self._chain(self.check(q, check_limits))[1][..., -1, :]

    def pose(self, q, check_limits=True):
        r"""Pose forward kinematics :math:`(x_e, y_e, \theta_e)`, θ the sum of the joint angles.

        Prismatic joints and links do not turn the end-effector. θ is not wrapped.

        Returns
        -------
        p : ndarray, shape (..., 3)

        Examples
        --------
        >>> PS05_ARM.pose(deg(90, 0, 8)).round(6) + 0.0
        array([ 0.      , 18.      ,  1.570796])
        """
        phi, points = self._chain(self.check(q, check_limits))
        return np.concatenate([points[..., -1, :], phi[..., -1:]], axis=-1)

    def jacobian(self, q, pose=False, check_limits=True):
        r"""Jacobian :math:`J = \partial K / \partial q` (2×n), or of the pose (3×n) with ``pose=True``.

        A revolute joint at :math:`p_i` moves the end-effector with velocity
        :math:`\hat z \times (p_e - p_i) = (-(y_e - y_i),\; x_e - x_i)` and turns it at rate 1;
        a prismatic joint moves it along its own axis :math:`(\cos\varphi_i, \sin\varphi_i)`
        and does not turn it.

        Parameters
        ----------
        q : array_like, shape (..., n)
        pose : bool
            Add the row :math:`\partial\theta/\partial q`.

        Returns
        -------
        J : ndarray, shape (..., 2, n) or (..., 3, n)

        Examples
        --------
        >>> PS05_ARM.jacobian(deg(90, 0, 8)).round(12) + 0.0
        array([[-18.,  -8.,   0.],
               [  0.,   0.,   1.]])
        """
        return self._position_and_jacobian(self.check(q, check_limits), pose)[1]

    def _position_and_jacobian(self, q, pose):
        """K(q) (or the pose), shape (..., m), and J, shape (..., m, n), in one pass; `q` already checked."""
        x, J = self._kinematics(np.moveaxis(q, -1, 0), pose)
        shape = q.shape[:-1]
        x = np.broadcast_to(stack(x), (len(x),) + shape)
        J = np.broadcast_to(stack([c for row in J for c in row]), (len(J) * self.n,) + shape)
        return np.moveaxis(x, 0, -1), np.moveaxis(J, 0, -1).reshape(shape + (-1, self.n))


def _ps05_arm():
    return Arm(revolute("a1", label="α1"), link(10.0), revolute("a2", label="α2"),
               prismatic("l2", (5.0, 10.0), label="l2"), name="PS05 arm")


#: The sheet's arm: R(α1) T(10) R(α2) T(l2), l2 ∈ [5, 10].
PS05_ARM = _ps05_arm()

deg = transforms.deg
