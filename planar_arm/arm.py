r"""A planar serial arm as an ordered chain of elementary transforms.

The sheet's arm is the chain :math:`R(\alpha_1)\,T(l_1)\,R(\alpha_2)\,T(l_2)` with
:math:`l_1 = 10` fixed and :math:`l_2 \in [5, 10]` a prismatic joint. Another planar
arm is one line::

    Arm(revolute("a1"), link(4), revolute("a2"), link(3), revolute("a3"), link(2))

Every method is batched over leading axes: ``q`` of shape ``(..., n)`` gives positions of
shape ``(..., 2)``, Jacobians ``(..., 2, n)``, frames ``(..., m + 1, 3, 3)``, so a grid of 40,000
configurations costs one call.
Angles are radians throughout; :meth:`Arm.from_degrees` and :meth:`Arm.to_degrees`
convert at the surface.
"""

from dataclasses import dataclass

import numpy as np

from . import transforms
from ._validate import as_float, as_vectors, choice, scalar

__all__ = ["Element", "revolute", "prismatic", "link", "Arm", "as_arm", "L1", "L2_LIMITS", "L2_LIMITS_TEXT",
           "PS05_ARM"]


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
    """A joint's `limits` checked, as (lower, upper) floats (and its `name`: a joint needs one)."""
    if not (isinstance(name, str) and name):
        raise ValueError(f"name must be a non-empty str, got {name!r}")
    what = f"limits of {name}"
    limits = as_float(limits, what)
    if limits.shape != (2,):
        raise ValueError(f"{what} must be (lower, upper), shape (2,), got shape {limits.shape}")
    lo, hi = float(limits[0]), float(limits[1])
    if np.isnan(limits).any():
        raise ValueError(f"{what} must be numbers (±inf for none), got ({lo}, {hi})")
    if not lo < hi:
        raise ValueError(f"{what} must satisfy lower < upper, got ({lo}, {hi})")
    return lo, hi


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
    length = scalar(length, "length")
    if length <= 0:
        raise ValueError(f"length must be > 0, got {length}")
    return Element("link", None, length)


def _remade(e):
    """Element `e` as revolute(), prismatic() or link() make it: one made by hand is checked as theirs."""
    kind = choice(e.kind, "kind", ("revolute", "prismatic", "link"))
    if kind == "revolute":
        return revolute(e.name, e.limits, e.label)
    if kind == "prismatic":
        return prismatic(e.name, e.limits, e.label)
    return link(e.length)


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
        The sum of the link lengths and the prismatic joints' upper limits: the largest distance
        from the base the end-effector can have when every revolute joint can straighten (as in
        :data:`PS05_ARM`), an upper bound otherwise.
    """

    def __init__(self, *elements, name="planar arm"):
        if not elements or not all(isinstance(e, Element) for e in elements):
            raise ValueError("an Arm needs at least one Element (revolute, prismatic or link)")
        self.elements = elements = tuple(map(_remade, elements))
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
        # How near a limit a joint counts as on it, 1e-9·(1 + |limit|) (0 where there is none):
        # check lets q past a limit by that much, at_limit and limit_side count q that near as on it.
        self._slack = np.where(np.isfinite(self.limits), 1e-9 * (1 + np.abs(self.limits)), 0.0)
        # Which entry of q drives each element (-1 for a fixed link), for the walk along the chain.
        index = iter(range(self.n))
        self._q_index = [next(index) if e.is_joint else -1 for e in elements]
        self._joint_elements = [k for k, e in enumerate(elements) if e.is_joint]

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
        if not callable(number):
            raise ValueError(f"number must be a function of a value, got {number!r}")
        if q is not None and np.shape(q) != (self.n,):
            raise ValueError(f"q must be one joint vector, shape ({self.n},), got shape {np.shape(q)}")
        shown = None if q is None else iter(self.to_degrees(q))
        labels = []
        for e in self.elements:
            factor = "R" if e.kind == "revolute" else "T"
            if e.kind == "link":
                labels.append(f"T({number(e.length)})")
            elif shown is None:
                limits = "" if e.kind == "revolute" else f" in [{number(e.limits[0])}, {number(e.limits[1])}]"
                labels.append(f"{factor}({e.label}{limits})")
            else:
                unit = "°" if e.kind == "revolute" else ""
                labels.append(f"{factor}({e.label} = {number(next(shown))}{unit})")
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
        q = as_vectors(q_deg, "q_deg", self.n)
        return np.where(self.revolute_mask, np.radians(q), q)

    def to_degrees(self, q):
        """Joint vector(s) with the angles in degrees (lengths unchanged); the inverse of from_degrees."""
        q = as_vectors(q, "q", self.n).copy()
        # (the angles alone: np.where, as from_degrees, would warn of overflow for a length above 3e306)
        q[..., self.revolute_mask] = np.degrees(q[..., self.revolute_mask])
        return q

    # ---- checks ------------------------------------------------------------------
    def check(self, q, check_limits=True, name=None, turns=False):
        """`q` as a float array of shape (..., n); ValueError if it is malformed or outside the limits
        (naming the argument `name` where it is given, e.g. "q0: l2 = 12 is outside ..."), or, with
        `turns`, if an angle is more than a full turn: degrees where radians are expected."""
        q = as_vectors(q, name or "q", self.n)
        where = f"{name}: " if name else ""
        if check_limits:
            lower, upper = (self.limits + self._slack * [-1, 1]).T          # widened by the slack
            i, bad = self._first(q, (q < lower) | (q > upper))
            if i is not None:
                lo, hi = self.limits[i]
                raise ValueError(f"{where}{self.joints[i].name} = {bad:.10g} is outside its limits "
                                 f"[{lo:g}, {hi:g}]")
        if turns:
            i, bad = self._first(q, self.revolute_mask & (np.abs(q) > transforms.FULL_TURN))
            if i is not None:
                labels = ", ".join(j.label for j in self.joints)
                fits_deg = self.revolute_mask[:-1].all() and not self.revolute_mask[-1]  # angles, one length
                whole = f"deg({labels})" if fits_deg else "arm.from_degrees"
                raise ValueError(f"{where}{self.joints[i].label} = {bad:g} is more than a full turn (2π): "
                                 f"angles are in radians here; for {bad:g}° write np.radians({bad:g}), for "
                                 f"a whole start in degrees {whole}")
        return q

    def _first(self, q, mask):
        """Where `mask` (..., n) holds first: the joint's index and its first value there (or None, None)."""
        if not np.any(mask):
            return None, None
        i = int(np.nonzero(np.any(mask.reshape(-1, self.n), axis=0))[0][0])
        return i, q[..., i][mask[..., i]].flat[0]

    def clip(self, q):
        """`q` with every joint clipped into its limits."""
        return np.clip(as_vectors(q, "q", self.n, as_float), *self.limits.T)

    def at_limit(self, q):
        """Boolean array (..., n): which joints sit on a limit (within 1e-9·(1 + |limit|))."""
        q = as_vectors(q, "q", self.n, as_float)
        with np.errstate(invalid="ignore"):                  # (inf − inf, for q = ±inf)
            return np.any(np.abs(q[..., None] - self.limits) <= self._slack, axis=-1)

    def limit_side(self, q):
        """Which limit each joint is on or beyond (within 1e-9·(1 + |limit|)): −1 the lower,
        +1 the upper, 0 neither; int8 array (..., n)."""
        q = as_vectors(q, "q", self.n, as_float)
        lower, upper = (self.limits + self._slack * [1, -1]).T          # narrowed by the slack
        return np.subtract(q >= upper, q <= lower, dtype=np.int8)

    # ---- the chain ---------------------------------------------------------------------
    def _walk(self, q):
        r"""Walk along the chain at a checked q (..., n), one element after the other.

        A revolute element turns the heading :math:`\varphi` by its angle; a link or a
        prismatic joint moves the origin by its length along :math:`(\cos\varphi, \sin\varphi)`.
        Returns, for each element, ``(φ, cos φ, sin φ, x, y)`` after it: the heading and the
        origin of the frame that follows (cos and sin are None at revolute elements, and
        computed once per heading). Each entry is a number or an array of shape (...).
        """
        heading, c, s, x, y = 0.0, 1.0, 0.0, 0.0, 0.0
        after = []
        for element, i in zip(self.elements, self._q_index):
            value = q[..., i] if i >= 0 else element.length
            if element.kind == "revolute":
                heading, c, s = heading + value, None, None
            else:
                if c is None:
                    c, s = np.cos(heading), np.sin(heading)
                x, y = x + value * c, y + value * s
            after.append((heading, c, s, x, y))
        return after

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
        index = np.array(self._q_index)         # each element's value: its joint's q, or its length
        v = np.where(index >= 0, q[..., np.maximum(index, 0)], [e.length for e in self.elements])
        turns = np.array([e.kind == "revolute" for e in self.elements])
        return np.where(turns[:, None, None], transforms.rot(v), transforms.trans(v))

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
        q = self.check(q, check_limits)
        points = np.zeros(q.shape[:-1] + (len(self.elements) + 1, 2))
        for k, (_, _, _, x, y) in enumerate(self._walk(q), start=1):
            points[..., k, 0], points[..., k, 1] = x, y
        return points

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
        return self.kinematics(q, check_limits=check_limits, jacobian=False)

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
        return self.kinematics(q, pose=True, check_limits=check_limits, jacobian=False)

    def jacobian(self, q, pose=False, check_limits=True):
        r"""Jacobian :math:`J = \partial K / \partial q` (2×n), or of the pose (3×n) with ``pose=True``.

        See :meth:`kinematics` for how each column arises.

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
        return self.kinematics(q, pose, check_limits)[1]

    def kinematics(self, q, pose=False, check_limits=True, validate=True, jacobian=True):
        r"""K(q) and J(q) together, in one walk along the chain: what a solver needs each step.

        A revolute joint at :math:`p_i` moves the end-effector with velocity
        :math:`\hat z \times (p_e - p_i) = (-(y_e - y_i),\; x_e - x_i)` and turns it at rate 1;
        a prismatic joint moves it along its own axis :math:`(\cos\varphi_i, \sin\varphi_i)`
        and does not turn it.

        Parameters
        ----------
        q : array_like, shape (..., n)
        pose : bool
            The pose (x, y, θ) and its 3×n Jacobian instead of the position and its 2×n one.
        check_limits : bool
            Refuse a q outside the joint limits.
        validate : bool, default True
            Check q (:meth:`check`). ``False`` skips every check, for a q the caller has
            already checked: a float ndarray of shape (..., n), as the IK loop's iterates are.
        jacobian : bool, default True
            ``False`` returns x alone (what :meth:`position` and :meth:`pose` do).

        Returns
        -------
        x : ndarray, shape (..., 2) or (..., 3)
            K(q), or the pose with ``pose=True`` (θ not wrapped).
        J : ndarray, shape (..., 2, n) or (..., 3, n)

        Examples
        --------
        >>> x, J = PS05_ARM.kinematics(deg(90, 0, 8))
        >>> x.round(12) + 0.0, J.round(12) + 0.0
        (array([ 0., 18.]), array([[-18.,  -8.,   0.],
               [  0.,   0.,   1.]]))
        """
        if validate:
            q = self.check(q, check_limits)
        after = self._walk(q)
        heading, _, _, ex, ey = after[-1]
        # Filled entry by entry with the stack's axes last (each entry's values contiguous),
        # then viewed with them first.
        x = np.empty((3 if pose else 2,) + q.shape[:-1])
        x[0], x[1] = ex, ey
        if pose:
            x[2] = heading
        J = self._jacobian_entries(after, len(x), q.shape[:-1]) if jacobian else None
        if q.ndim > 1:                                       # the stack's axes first
            x = np.moveaxis(x, 0, -1)
            J = None if J is None else np.moveaxis(J, (0, 1), (-2, -1))
        return (x, J) if jacobian else x

    def _jacobian_entries(self, after, m, shape):
        """J from the walk (see :meth:`kinematics`), with the stack's axes last: shape (m, n, ...)."""
        _, _, _, ex, ey = after[-1]
        J = np.empty((m, self.n) + shape)
        for i, k in enumerate(self._joint_elements):
            _, c, s, px, py = after[k]                       # the walk just after joint i
            if self.revolute_mask[i]:                        # ẑ × (p_e − p_i), p_i the pivot
                J[0, i], J[1, i] = py - ey, ex - px
            else:                                            # along the joint's own axis (c, s)
                J[0, i], J[1, i] = c, s
        if m == 3:                                           # dθ/dq: 1 for a revolute joint
            J[2] = self.revolute_mask.reshape((self.n,) + (1,) * len(shape))
        return J


def as_arm(arm, name="arm"):
    """`arm` itself if it is an :class:`Arm`; ValueError naming `name` otherwise."""
    if not isinstance(arm, Arm):
        raise ValueError(f"{name} must be a planar_arm.Arm (such as PS05_ARM), got {arm!r}")
    return arm


#: The sheet's fixed link l1 and the limits of its prismatic joint l2. To teach another arm of
#: the same shape, change them here: the closed form, the symbolic derivations, the self-checks
#: and the convergence lab read them too.
L1 = 10.0
L2_LIMITS = (5.0, 10.0)
#: l2's limits as messages and hints write them, "[5, 10]".
L2_LIMITS_TEXT = f"[{L2_LIMITS[0]:g}, {L2_LIMITS[1]:g}]"

#: The sheet's arm: R(α1) T(l1) R(α2) T(l2), l1 = 10, l2 ∈ [5, 10].
PS05_ARM = Arm(revolute("a1", label="α1"), link(L1), revolute("a2", label="α2"),
               prismatic("l2", L2_LIMITS, label="l2"), name="PS05 arm")

deg = transforms.deg
