r"""Numerical inverse kinematics: Newton's method and gradient descent, one loop for both.

Both iterate :math:`q_{k+1} = q_k + \alpha\,\Delta q_k` with the error
:math:`e_k = t - K(q_k)` and

* Newton:            :math:`\Delta q = J(q_k)^{+} e_k` (:func:`newton_step`; :math:`J^{-1} e_k`
  when J is square),
* gradient descent:  :math:`\Delta q = J(q_k)^T e_k = -\nabla E(q_k)` (:func:`gradient_step`), with
  :math:`E(q) = \tfrac12 \lVert t - K(q) \rVert^2`.

A target of length 2 is a position (x, y); of length 3 a full pose (x, y, θ), whose
angle error is wrapped to (−π, π]. Not converging is a result (``success=False`` and a
status), never an exception.

Read in this order: the two steps; :func:`solve` (which :func:`newton` and
:func:`gradient_descent`, at the end of the module, call with their method), whose loop
:func:`_iterate` computes the error, tests when to stop, applies the joint-limit policy
:func:`respect_limits` to Newton's step and takes the step ``q = q + alpha * dq``; then the fast
path, :func:`solve_batch`, the same loop over arrays of many starts at once for basin-of-attraction
maps.
"""

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import closed_form, pinv
from ._validate import as_finite, as_float, as_matrices, as_vectors, choice, count, positive
from .arm import as_arm
from .transforms import FULL_TURN, wrap_angle

__all__ = ["IKResult", "newton", "gradient_descent", "solve", "solve_batch", "newton_step",
           "gradient_step", "respect_limits", "error", "error_function", "gradient", "history_rows",
           "HistoryRow", "wrap_angle", "METHODS", "METHOD_NAMES", "INVERSES", "LIMITS", "STATUSES",
           "MAX_ITER"]

METHODS = ("newton", "gradient")
#: How each method is named in tables, titles and status lines.
METHOD_NAMES = {"newton": "Newton", "gradient": "gradient descent"}
INVERSES = pinv.METHODS
LIMITS = ("clip", "ignore")
#: Every status a run can end with.
STATUSES = ("converged", "diverged", "max_iter", "out_of_reach", "limit", "stalled", "singular")

#: ‖e‖ above (1 + ‖e0‖) times this, or a joint value above it, counts as divergence.
DIVERGED = 1e6
#: The most steps a run takes: its history holds every iterate (10**8 steps would take
#: an hour and fill the memory).
MAX_ITER = 100_000
#: A step that moves no joint by more than this (relative to 1 + |q_j|) means the run stalled.
STALL = 1e-12


# ---- the error and the two steps ---------------------------------------------------------------
def error(target, x):
    r"""The error :math:`e = t - K(q)`; for a pose the angle part is wrapped to (−π, π].

    Parameters
    ----------
    target : array_like, shape (..., m)
    x : array_like, shape (..., m)
        K(q): a position (m = 2) or a pose (m = 3).
    """
    t, x = as_float(target, "target"), as_float(x, "x")
    if t.ndim == 0:
        raise ValueError(f"target must have shape (..., m), a position or a pose, got {target!r}")
    if x.shape[-1:] != t.shape[-1:]:                    # (broadcasting made error([5, 10], [1]) (4, 9))
        raise ValueError(f"x must have shape (..., m), as target, got {x.shape} and {t.shape}")
    e = np.subtract(t, x)
    if e.shape[-1:] == (3,):
        e[..., 2] = wrap_angle(e[..., 2])
    return e


def newton_step(J, e, inverse="right", damping=0.1):
    r"""Newton's step :math:`\Delta q = J^{+} e`, ``inverse`` picking :math:`J^{+}`.

    Parameters
    ----------
    J : ndarray, shape (..., m, n)
    e : ndarray, shape (..., m)
    inverse : {"right", "svd", "damped", "inv"}
        See :func:`planar_arm.pinv.pseudo_inverse`.
    damping : float
        λ for ``inverse="damped"``.

    Returns
    -------
    dq : ndarray, shape (..., n)
        NaN where the chosen inverse does not exist (a singular J for "right" or "inv").

    Examples
    --------
    >>> newton_step(np.array([[-18.0, -8.0, 0.0], [0.0, 0.0, 1.0]]), np.array([5.0, -8.0])).round(6)
    array([-0.231959, -0.103093, -8.      ])
    """
    J, inverse = as_matrices(J, "J"), choice(inverse, "inverse", INVERSES)    # named as the caller named them
    _check_inverse_applies(inverse, *J.shape[-2:])
    # J⁺ e, with J⁺ = Jᵀ(JJᵀ)⁻¹ for "right" (pinv.right: the sheet's formula), NaN where it has none
    return _matvec(pinv.pseudo_inverse(J, inverse, damping), as_float(e, "e"))


def gradient_step(J, e):
    r"""Gradient descent's step :math:`\Delta q = J^T e = -\nabla E(q)`, shape (..., n).

    Examples
    --------
    >>> gradient_step(np.array([[-18.0, -8.0, 0.0], [0.0, 0.0, 1.0]]), np.array([5.0, -8.0]))
    array([-90., -40.,  -8.])
    """
    return _matvec(np.swapaxes(as_matrices(J, "J"), -1, -2), as_float(e, "e"))


def _check_inverse_applies(inverse, m, n):
    """inverse="inv" needs a square m×n Jacobian, "right" a wide one: ValueError otherwise (for
    newton_step and solve)."""
    if inverse == "inv" and m != n:
        right = "'right' (Jᵀ(JJᵀ)⁻¹), " if m < n else ""      # a tall J has no right inverse
        raise ValueError(f"inverse='inv' needs a square Jacobian, but J is {m}×{n} (a {m}×{n} matrix has no "
                         f"inverse J⁻¹): use {right}'svd' or 'damped'")
    if inverse == "right" and m > n:
        raise ValueError(f"inverse='right' needs a wide Jacobian, but J is {m}×{n}: use 'svd' or 'damped'")


def _matvec(M, v):
    """The matrix-vector product M v for stacks: M (..., a, b), v = e (..., b) → (..., a)."""
    if v.shape[-1:] != M.shape[-1:]:
        raise ValueError(f"e must have shape (..., {M.shape[-1]}), one entry per row of J, got {v.shape}")
    return np.einsum("...ij,...j->...i", M, v)


def error_function(arm, target, q):
    r"""The IK objective :math:`E(q) = \tfrac12 \lVert t - K(q) \rVert^2`.

    Parameters
    ----------
    arm : Arm
    target : array_like, shape (2,) or (3,)
    q : array_like, shape (..., n)

    Returns
    -------
    E : ndarray, shape (...)

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> error_function(PS05_ARM, [5, 10], deg(90, 0, 8)).round(9)
    np.float64(44.5)
    """
    t = _target(target)
    e = error(t, as_arm(arm).kinematics(q, pose=t.size == 3, check_limits=False)[0])
    return 0.5 * np.sum(e * e, axis=-1)


def gradient(arm, target, q):
    r"""The gradient :math:`\nabla E(q) = -J(q)^T\,(t - K(q))` (chain rule), shape (..., n).

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> gradient(PS05_ARM, [5, 10], deg(90, 0, 8)).round(9) + 0.0
    array([90., 40.,  8.])
    """
    t = _target(target)
    x, J = as_arm(arm).kinematics(q, pose=t.size == 3, check_limits=False)
    return -gradient_step(J, error(t, x))


# ---- the result and its table ------------------------------------------------------------------
@dataclass(frozen=True)
class IKResult:
    r"""The outcome of an IK run, with its whole history. One type for every solver.

    For :func:`solve_batch` the scalar fields are arrays over the starts' shape
    ``(...)`` and the history fields are None (unless asked for).

    Attributes
    ----------
    q : ndarray, shape (n,)
        The last iterate (radians and lengths).
    success : bool
        True when ‖e‖ < tol.
    status : str
        One of :data:`STATUSES`: ``"converged"``, ``"diverged"``, ``"max_iter"``,
        ``"out_of_reach"``, ``"limit"`` (stuck on a joint limit), ``"stalled"``, ``"singular"``.
    message : str
        The status as a sentence, with the numbers.
    nit : int
        Steps taken; the history has ``nit + 1`` entries.
    error : float
        :math:`\lVert t - K(q) \rVert` at the last iterate.
    qs : ndarray, shape (nit + 1, n)
        Every iterate; ``qs[0]`` is the start.
    positions : ndarray, shape (nit + 1, m)
        :math:`K(q_k)`: positions (m = 2), or poses (m = 3) for a pose target.
    errors : ndarray, shape (nit + 1,)
        :math:`\lVert t - K(q_k) \rVert`.
    dqs : ndarray, shape (nit + 1, n)
        The step :math:`\Delta q_k` taken at :math:`q_k`, before α (radians and lengths, as
        on the sheet); NaN where none was computed: at the last iterate, unless the run ended by
        stalling (status "stalled", or "limit" or "out_of_reach" for a stall they explain: then the
        step too small to move q). With ``limits="clip"``
        it is Newton's step after :func:`respect_limits`, before q is clipped into the limits,
        so :math:`q_{k+1} - q_k` may differ from :math:`\alpha\,\Delta q_k` (the clip, and free
        angles wrapped to (−π, π]).
    method : str
    inverse : str or None
        None for gradient descent (which takes no inverse).
    alpha, tol : float
    target : ndarray, shape (m,)
    limits : str
    arm : Arm
    damping : float or None
        λ of ``inverse="damped"`` (None for any other inverse).
    """

    q: np.ndarray
    success: bool
    status: str
    message: str
    nit: int
    error: float
    qs: np.ndarray | None
    positions: np.ndarray | None
    errors: np.ndarray | None
    dqs: np.ndarray | None
    method: str
    inverse: str | None
    alpha: float
    tol: float
    target: np.ndarray
    limits: str = "clip"
    arm: object = field(default=None, repr=False, compare=False)
    damping: float | None = None

    @property
    def pose(self):
        """True for a full-pose (x, y, θ) target."""
        return self.target.shape[-1] == 3

    def table(self, rows=None, decimals=3):
        """The history as a text table: k, q_k (angles in degrees), K(q_k) and ‖e_k‖.

        Parameters
        ----------
        rows : iterable of int, optional
            Which iterates; default all (0 … nit).
        decimals : int, default 3

        Examples
        --------
        >>> from planar_arm import PS05_ARM, deg
        >>> print(newton(PS05_ARM, [5, 10], deg(90, 0, 8), alpha=0.1).table(rows=[0, 1]))
           k |    α1 (°)    α2 (°)        l2 |         x         y |       ‖e‖
           0 |    90.000     0.000     8.000 |     0.000    18.000 |  9.433981
           1 |    88.671    -0.591     7.200 |     0.473    17.193 |  8.499157
        """
        width = count(decimals, "decimals") + 6
        if decimals > 20:       # more would round every value to NaN (10**decimals overflows past 308)
            raise ValueError(f"decimals must be at most 20 (a float holds about 17 digits), got {decimals}")

        def cells(values):
            return " ".join(f"{v:{width}.{decimals}f}" for v in np.round(values, decimals) + 0.0)

        q_names = [j.label + (" (°)" if j.kind == "revolute" else "") for j in self.arm.joints]
        x_names = ["x", "y", "θ (°)"][: self.target.size]
        lines = [f"{'k':>4} | " + " ".join(f"{c:>{width}}" for c in q_names) + " | "
                 + " ".join(f"{c:>{width}}" for c in x_names) + f" | {'‖e‖':>{width}}"]
        for row in history_rows(self, rows):
            error = f"{row.error:{width}.{decimals + 3}f}"
            lines.append(f"{row.k:>4} | {cells(row.q)} | {cells(row.x)} | {error}")
        return "\n".join(lines)


class HistoryRow(NamedTuple):
    """One iterate of a run, as every table shows it (angles in degrees).

    Attributes
    ----------
    k : int
    q : ndarray, shape (n,)
        :math:`q_k`.
    x : ndarray, shape (m,)
        :math:`K(q_k)`; for a pose target θ is wrapped to (−180°, 180°].
    error : float
        :math:`\\lVert e_k \\rVert`.
    dq : ndarray, shape (n,), or None
        The step :math:`\\Delta q_k` (before α); None where none was computed (see ``IKResult.dqs``).
    """

    k: int
    q: np.ndarray
    x: np.ndarray
    error: float
    dq: np.ndarray | None


def history_rows(result, rows=None):
    """The rows of every IK table (:meth:`IKResult.table`, the command line's, the explorers'):
    one :class:`HistoryRow` per iterate, angles in degrees.

    Parameters
    ----------
    result : IKResult
        From a single-start solve, with its history.
    rows : iterable of int, optional
        Which iterates; default all (0 … nit).

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> row = history_rows(newton(PS05_ARM, [5, 10], deg(90, 0, 8)), [0])[0]
    >>> row.k, row.q, row.x.round(12) + 0.0, float(row.error)
    (0, array([90.,  0.,  8.]), array([ 0., 18.]), 9.433981132056603)
    """
    if not isinstance(result, IKResult) or result.qs is None or np.ndim(result.q) != 1:
        got = (f"a batched IKResult (q of shape {np.shape(result.q)})" if isinstance(result, IKResult)
               else type(result).__name__)
        raise ValueError("result must be a single-start run with its history (from solve, newton or "
                         f"gradient_descent) for a table, got {got}")
    x = result.positions.copy()
    if result.pose:
        x[:, 2] = np.degrees(wrap_angle(x[:, 2]))
    q, dq = (np.where(result.arm.revolute_mask, np.degrees(v), v) for v in (result.qs, result.dqs))
    rows = range(result.nit + 1) if rows is None else [count(k, "rows entry") for k in np.ravel(rows)]
    if rows and max(rows) > result.nit:
        raise ValueError(f"rows must lie in 0 … {result.nit} (the run's iterates), got {max(rows)}")
    return [HistoryRow(k, q[k], x[k], result.errors[k], None if np.isnan(dq[k]).any() else dq[k])
            for k in rows]


# ---- checking the options ----------------------------------------------------------------------
def _target(target):
    t = as_finite(target, "target")
    if t.shape not in ((2,), (3,)):
        raise ValueError(f"target must be (x, y) or (x, y, θ), shape (2,) or (3,), got {t.shape}")
    return t


def _options(arm, target, method, alpha, tol, max_iter, inverse, damping, limits):
    """The target and the options checked, with the defaults filled in (damping None unless damped)."""
    as_arm(arm)
    choice(method, "method", METHODS)
    choice(limits, "limits", LIMITS)
    choice(inverse, "inverse", (None, *INVERSES))        # (gradient descent takes none, but no typo either)
    t = _target(target)
    alpha = (1.0 if method == "newton" else 0.01) if alpha is None else alpha
    max_iter = 500 if max_iter is None else max_iter
    alpha, tol, max_iter = positive(alpha, "alpha"), positive(tol, "tol"), count(max_iter, "max_iter")
    if max_iter > MAX_ITER:
        raise ValueError(f"max_iter must be at most {MAX_ITER} (a run keeps every iterate), got {max_iter}")
    if method == "gradient":
        return t, alpha, tol, max_iter, None, None
    m = t.size
    if inverse is None:
        inverse = "inv" if m == arm.n else "right" if m < arm.n else "svd"
    _check_inverse_applies(inverse, m, arm.n)
    damping = positive(damping, "damping")
    return t, alpha, tol, max_iter, inverse, damping if inverse == "damped" else None


def _starts(arm, q0, name, limits):
    return arm.check(q0, check_limits=limits == "clip", name=name, turns=True)  # turns: (90, 0, 8) is degrees


# ---- one start: the sheet's loop ---------------------------------------------------------------
def solve(arm, target, q0, method="newton", alpha=None, tol=1e-6, max_iter=None,
          inverse=None, damping=0.1, limits="clip"):
    r"""Solve IK from one start, keeping the whole history.

    Parameters
    ----------
    arm : Arm
    target : array_like, shape (2,) or (3,)
        (x, y), or (x, y, θ) with θ in radians.
    q0 : array_like, shape (n,)
        The start (radians, none past 2π, and lengths), in the limits unless ``limits="ignore"``.
    method : {"newton", "gradient"}
    alpha : float, optional
        Step size α > 0. Default 1 for Newton (the full step), 0.01 for gradient descent (the sheet's).
    tol : float, default 1e-6
        Converged when ‖t − K(q)‖ < tol.
    max_iter : int, optional
        At most this many steps, at most :data:`MAX_ITER` (default 500; a history of max_iter + 1 entries).
    inverse : {"right", "svd", "damped", "inv"}, optional
        See :func:`planar_arm.pinv.pseudo_inverse`; default "inv", "right", "svd" for J square, wide, tall.
    damping : float, default 0.1
        λ for ``inverse="damped"``.
    limits : {"clip", "ignore"}
        "clip" keeps every joint in its limits after each step (l2 in [5, 10]), with
        :func:`respect_limits` for Newton; "ignore" lets plain Newton go where it wants.

    Returns
    -------
    IKResult

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> r = solve(PS05_ARM, [5, 10], deg(90, 0, 8), limits="ignore")
    >>> r.success, round(float(r.q[2]), 2)              # l2 far below 5: limits ignored
    (True, 1.18)
    """
    t, alpha, tol, max_iter, inverse, damping = _options(arm, target, method, alpha, tol, max_iter,
                                                         inverse, damping, limits)
    q0 = _starts(arm, q0, "q0", limits)
    if q0.ndim != 1:
        raise ValueError(f"q0 must have shape ({arm.n},) — use solve_batch for many starts, got {q0.shape}")
    status, history = _iterate(arm, t, q0, method, alpha, tol, max_iter, inverse, damping, limits)
    qs, positions, errors, dqs = (np.array(h, float) for h in history)
    q, nit = qs[-1], len(qs) - 1
    status = str(_why_stopped(arm, t, status, q, limits))
    return IKResult(q=q, success=status == "converged", status=status, nit=nit, error=float(errors[-1]),
                    message=_message(arm, status, errors, tol, qs, max_iter, t, method),
                    qs=qs, positions=positions, errors=errors, dqs=dqs, method=method, inverse=inverse,
                    alpha=alpha, tol=tol, target=t, limits=limits, arm=arm, damping=damping)


@np.errstate(over="ignore", invalid="ignore")     # a run that diverges overflows: labelled, not warned about
def _iterate(arm, t, q, method, alpha, tol, max_iter, inverse, damping, limits):
    """The loop of :func:`solve` from a checked start q: its status, and the history as lists
    (iterates q_k, K(q_k), ‖e_k‖, steps Δq_k)."""
    pose, clip = t.size == 3, limits == "clip"
    aim = _aim(arm, t) if method == "newton" else t
    free_angles = _free_angles(arm)
    history = qs, positions, errors, dqs = [], [], [], []
    no_step = np.full(arm.n, np.nan)
    for k in range(max_iter + 1):
        x, J = arm.kinematics(q, pose, validate=False)
        e = error(t, x)
        err = np.sqrt((e * e).sum())
        if k == 0:
            bound = DIVERGED * (1 + err)
        for h, value in zip(history, (q, x, err, no_step)):
            h.append(value)
        if not (err <= bound and np.abs(q).max() <= DIVERGED):
            return "diverged", history
        if err < tol:
            return "converged", history
        if k == max_iter:
            return "max_iter", history
        if method == "newton":
            e_aim = e if aim is t else error(aim, x)
            dq = newton_step(J, e_aim, inverse, damping)
            if np.isnan(dq).any():
                return "singular", history
            if clip and arm.limit_side(q).any():    # only a joint on a limit can be blocked
                dq = respect_limits(arm, aim, q, J, e_aim, dq, alpha)
        else:
            dq = gradient_step(J, e)
        dqs[-1] = dq
        q_k = q
        q = q + alpha * dq
        if clip:
            q = arm.clip(q)
        if not np.isfinite(q).all():    # the step overflowed (a huge α or target): kept out of the history
            return "diverged", history
        if (np.abs(q - q_k) / (1 + np.abs(q_k))).max() < STALL:
            return "stalled", history
        q[free_angles] = wrap_angle(q[free_angles])


def _free_angles(arm):
    """The revolute joints without limits, by index: the loops keep them in (−π, π] with
    :func:`wrap_angle`, so that printed degrees stay readable."""
    return np.flatnonzero(arm.revolute_mask & np.all(np.isinf(arm.limits), axis=-1))


def _wrap_free_angles(q, free_angles):
    r"""The fast path's :func:`wrap_angle` of those joints of q (B, n), in place: one joint's
    values (contiguous) at a time, and the remainder (the costly part) taken only where
    :math:`\pi - a` lies outside [0, 2π), the only places where it changes anything."""
    for j in free_angles:
        r = np.pi - q[:, j]
        outside = (r < 0) | (r >= 2 * np.pi)
        r[outside] %= 2 * np.pi
        q[:, j] = np.pi - r


def _aim(arm, t):
    """Where Newton aims: t itself, or for a position beyond the reach the closest point of the reach disc."""
    r = np.hypot(t[0], t[1])
    if r <= arm.reach:
        return t
    aim = t.copy()
    aim[:2] *= arm.reach * (1 - 1e-9) / r
    return aim


def respect_limits(arm, target, q, J, e, dq, alpha, step=newton_step):
    r"""The joint-limit policy: Newton's step Δq at q where it pushes a joint on its limit further out.

    There are two ways to respect such a limit: clip (take the step, then clip q into the
    limits), or freeze the joint (zero its column of J) and solve the step again without it.
    Where a joint is blocked, the step whose clipped result lands nearer the target is kept;
    elsewhere Δq comes back unchanged. The frozen step is solved with the right pseudo-inverse (the
    SVD for a pose, or where what is left of J loses rank), whatever inverse the run chose.

    Parameters
    ----------
    arm : Arm
    target : ndarray, shape (m,)
        What Newton aims at.
    q, J, e, dq : ndarray, shapes (..., n), (..., m, n), (..., m), (..., n)
        The iterate (within the limits), J(q), target − K(q), and Newton's step there.
    alpha : float
    step : callable, default :func:`newton_step`
        How the step is solved again, ``step(J, e, inverse)`` (the fast path passes its own).

    Returns
    -------
    dq : ndarray, shape (..., n)

    Examples
    --------
    At l2 = 5, its lower limit, Newton's full step toward t = (−5, 12) would shorten l2
    further; freezing l2 and solving for the two angles lands nearer than clipping:

    >>> from planar_arm import PS05_ARM, deg
    >>> q, t = deg(0, -90, 5), np.array([-5.0, 12.0])
    >>> x, J = PS05_ARM.kinematics(q)
    >>> dq = newton_step(J, t - x)
    >>> dq.round(4), respect_limits(PS05_ARM, t, q, J, t - x, dq, alpha=1.0).round(4) + 0.0
    (array([ 1.6373, -4.6373, -0.6275]), array([ 1.7, -4.7,  0. ]))
    """
    arm, target, alpha = as_arm(arm), as_float(target, "target"), positive(alpha, "alpha")
    dq = as_vectors(dq, "dq", arm.n, check=as_float)
    blocked = arm.limit_side(q) * dq > 0                 # on a limit, and the step points outward
    if not blocked.any():
        return dq
    q, J, e = as_float(q, "q"), as_matrices(J, "J"), as_float(e, "e")      # (lists, from a reader)
    frozen = J * ~blocked[..., None, :]                  # J without the blocked joints' columns
    resolved = step(frozen, e, "right" if J.shape[-2] == 2 else "svd")
    lost_rank = np.isnan(resolved).any(axis=-1)          # what is left of J lost rank: the SVD route
    if lost_rank.any():
        resolved[lost_rank] = newton_step(frozen[lost_rank], e[lost_rank], "svd")
    clipped, freed = _distance(arm, target, arm.clip(q + alpha * np.array([dq, resolved])))
    return np.where((blocked.any(axis=-1) & (freed < clipped))[..., None], resolved, dq)


def _distance(arm, target, q):
    """‖target − K(q)‖ for checked q (..., n)."""
    e = error(target, arm.kinematics(q, target.size == 3, validate=False, jacobian=False))
    return np.sqrt(np.einsum("...i,...i->...", e, e))


def _why_stopped(arm, t, status, q, limits):
    """The status, renamed where a better reason is known for a run that ended without
    converging: the target out of reach, or a joint stuck on its limit. Statuses (...), q (..., n)."""
    if np.hypot(t[0], t[1]) > arm.reach * (1 + 1e-12):
        return np.where((status == "stalled") | (status == "max_iter"), "out_of_reach", status)
    if limits == "clip":
        status = np.where((status == "stalled") & np.any(arm.at_limit(q), axis=-1), "limit", status)
        if _pose_out_of_reach(arm, t):
            return np.where((status == "stalled") | (status == "max_iter"), "out_of_reach", status)
    return np.asarray(status)


def _pose_out_of_reach(arm, t):
    """For a pose t and an arm of the sheet's shape, R(α1) T(l1) R(α2) T(l2): True when no l2 within
    its limits takes the pose (:func:`planar_arm.closed_form.pose_solutions` finds none)."""
    if t.size != 3 or [e.kind for e in arm.elements] != ["revolute", "link", "revolute", "prismatic"]:
        return False
    return closed_form.pose_solutions(t, arm.elements[1].length, arm.elements[3].limits).size == 0


def newton(arm, target, q0, alpha=1.0, tol=1e-6, max_iter=500, inverse=None, damping=0.1,
           limits="clip"):
    r"""Newton's method: :math:`q_{k+1} = q_k + \alpha\,J(q_k)^{+}\,[t - K(q_k)]`.

    With ``limits="clip"`` (the default) a step that pushes a joint on its limit further out is
    solved again (:func:`respect_limits`) and q is clipped into the limits, so that :math:`q_{k+1}` can
    differ from this (see ``IKResult.dqs``). For a position target beyond the reach, Newton aims at
    the closest point of the reach disc instead of t (its Δq is J⁺ times the error to that point).
    See :func:`solve` for the parameters.

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> r = newton(PS05_ARM, [5, 10], deg(90, 0, 8))
    >>> r.status, np.round(PS05_ARM.position(r.q), 6) + 0.0
    ('converged', array([ 5., 10.]))
    """
    return solve(arm, target, q0, "newton", alpha, tol, max_iter, inverse, damping, limits)


def gradient_descent(arm, target, q0, alpha=0.01, tol=1e-6, max_iter=500, limits="clip"):
    r"""Gradient descent on E: :math:`q_{k+1} = q_k + \alpha\,J(q_k)^T\,[t - K(q_k)]`.

    With ``limits="clip"`` (the default) :math:`q_{k+1}` is then clipped into the joint limits. See
    :func:`solve` for the parameters.

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> r = gradient_descent(PS05_ARM, [5, 10], deg(90, 0, 8))
    >>> r.success
    True
    """
    return solve(arm, target, q0, "gradient", alpha, tol, max_iter, None, 0.1, limits)


# ---- many starts: the fast path ----------------------------------------------------------------
def solve_batch(arm, target, q0s, method="newton", alpha=None, tol=1e-6, max_iter=None,
                inverse=None, damping=0.1, limits="clip", history=False):
    r"""Solve IK from many starts at once: the fast path, for basin-of-attraction maps.

    The loop of :func:`solve`, run on arrays with the starts along the leading axis; each
    iteration computes only the runs still going. Every start ends as :func:`solve` would end
    it, with the same status, iteration count and q (the tests check it start by start), except
    where rounding decides: on the chaotic seams of Newton's full step (α = 1), and for a target
    out of reach, whose runs stall at the stretched arm after a number of steps set by rounding.

    Parameters
    ----------
    q0s : array_like, shape (..., n)
        The starts.
    history : bool, default False
        Keep the per-iterate arrays (shape (..., K + 1, ·), runs that stopped early
        repeat their last value). Off by default: 40,000 starts × 100 iterations is large.
    Others
        As for :func:`solve`.

    Returns
    -------
    IKResult
        ``q`` (..., n), ``success``, ``status`` (str), ``nit`` and ``error`` (the final ‖e‖),
        each of shape (...); ``message`` counts the statuses.

    Examples
    --------
    >>> from planar_arm import PS05_ARM
    >>> starts = PS05_ARM.from_degrees([[90, 0, 8], [0, 90, 5], [-120, 45, 10]])
    >>> solve_batch(PS05_ARM, [5, 10], starts).success
    array([ True,  True,  True])
    """
    t, alpha, tol, max_iter, inverse, damping = _options(arm, target, method, alpha, tol, max_iter,
                                                         inverse, damping, limits)
    q0s = _starts(arm, q0s, "q0s", limits)
    shape = q0s.shape[:-1]
    if not q0s.size:
        raise ValueError(f"q0s must hold at least one start, got shape {q0s.shape}")
    with np.errstate(all="ignore"):         # runs that diverge overflow; they are labelled, not warned about
        end, records = _iterate_many(arm, t, q0s.reshape(-1, arm.n), method, alpha, tol, max_iter,
                                     inverse, damping, limits, history)
    status = _why_stopped(arm, t, np.array(STATUSES)[end["status"]], end["q"], limits).reshape(shape)
    counts = {s: int(np.sum(status == s)) for s in STATUSES if np.any(status == s)}
    h = _history_arrays(records, shape) if history else dict.fromkeys(_HISTORY)
    return IKResult(q=end["q"].reshape(shape + (arm.n,)), success=status == "converged", status=status,
                    message=", ".join(f"{v} {k}" for k, v in counts.items()), nit=end["nit"].reshape(shape),
                    error=end["error"].reshape(shape), method=method, inverse=inverse, alpha=alpha, tol=tol,
                    target=t, limits=limits, arm=arm, damping=damping, **h)


def _iterate_many(arm, t, q, method, alpha, tol, max_iter, inverse, damping, limits, history):
    """:func:`_iterate` for the starts q (B, n) at once. Returns the end of every run (its q,
    status, nit and error, arrays over B) and, with `history`, one record per iteration:
    (which runs were going, their q_k, K(q_k), ‖e_k‖ and Δq_k). Statuses are kept as their
    index in :data:`STATUSES`, -1 while a run is going (integers are faster than strings)."""
    pose, clip = t.size == 3, limits == "clip"
    aim = _aim(arm, t) if method == "newton" else t
    free_angles = _free_angles(arm)
    q = np.asfortranarray(q)         # each joint's values over the starts contiguous: ~5× faster per joint
    end = {"q": q.copy(), "status": np.zeros(len(q), int), "nit": np.zeros(len(q), int),
           "error": np.zeros(len(q))}
    going, records = np.arange(len(q)), []
    for k in range(max_iter + 1):
        x, J = arm.kinematics(q, pose, validate=False)
        e = error(t, x)
        err = np.sqrt(np.einsum("ij,ij->i", e, e))
        if k == 0:
            bound = DIVERGED * (1 + err)
        code = np.where(err < tol, _CODE["converged"], _CODE["max_iter"] if k == max_iter else -1)
        size = np.abs(q)                        # |q|, for the divergence and the stall tests
        code[~((err <= bound) & (size <= DIVERGED).all(axis=-1))] = _CODE["diverged"]
        if method == "newton":
            e_aim = e if aim is t else error(aim, x)
            dq = _newton_steps(J, e_aim, inverse, damping)
            code[(code < 0) & np.isnan(dq).any(axis=-1)] = _CODE["singular"]
            blocked = (code < 0) & (arm.limit_side(q) * dq > 0).any(axis=-1) if clip else np.array(False)
            if blocked.any():                   # respect_limits only where a joint is blocked
                dq[blocked] = respect_limits(arm, aim, *(_rows(a, blocked) for a in (q, J, e_aim, dq)), alpha,
                                             step=_newton_steps)
        else:
            dq = gradient_step(J, e)
        dq[code >= 0] = np.nan
        q_next = q + alpha * dq
        if clip:
            q_next = arm.clip(q_next)
        code[(code < 0) & ~np.isfinite(q_next).all(axis=-1)] = _CODE["diverged"]      # the step overflowed
        code[(code < 0) & (np.abs(q_next - q) / (1 + size) < STALL).all(axis=-1)] = _CODE["stalled"]
        _wrap_free_angles(q_next, free_angles)
        if history:
            records.append((going, q, x, err, dq))
        ended = code >= 0
        if not ended.any():
            q = q_next
            continue
        i = going[ended]
        end["q"][i], end["status"][i], end["nit"][i], end["error"][i] = q[ended], code[ended], k, err[ended]
        q, going, bound = _rows(q_next, ~ended), going[~ended], bound[~ended]
        if not going.size:
            return end, records


_CODE = {status: i for i, status in enumerate(STATUSES)}


def _rows(a, which):
    """``a[which]`` for the fast path's arrays (starts first, each entry's values over the starts
    contiguous), in that layout: numpy's own ``a[which]`` would interleave the entries, and every
    operation mixing the two layouts costs several times more."""
    starts_last = a.transpose(*range(1, a.ndim), 0)
    return np.compress(which, starts_last, axis=-1).transpose(a.ndim - 1, *range(a.ndim - 1))


def _newton_steps(J, e, inverse, damping=0.1):
    r""":func:`newton_step` for many starts, J (B, m, n). The fast path: for two-row J and the
    right inverse, :math:`J^T (JJ^T)^{-1} e` with the 2×2 inverse
    written out, :math:`\operatorname{adj}(G)/\det G`, entry by entry over the starts (numpy's
    small-matrix routines cost ~10× more); NaN where G = JJᵀ fails the rank test of
    :func:`planar_arm.pinv.pseudo_inverse` (its determinant also from the 2×2 minors of J, as
    pseudo_inverse also takes it from the singular values)."""
    if J.shape[-2] != 2 or inverse != "right":
        return newton_step(J, e, inverse, damping)       # (damped by the SVD, as pinv.damped explains)
    (a, b), e0, e1 = J.transpose(1, 2, 0), e[:, 0], e[:, 1]       # the rows of J, as n arrays over the starts
    g00, g01, g11 = (a * a).sum(axis=0), (a * b).sum(axis=0), (b * b).sum(axis=0)
    det = g00 * g11 - g01 * g01
    u0, u1 = g11 * e0 - g01 * e1, g00 * e1 - g01 * e0                          # adj(G) e
    dq = (a * u0 + b * u1).T / det[:, None]
    # det G also as Σ (a_i b_j − a_j b_i)² (Cauchy–Binet), which keeps a rank loss that G rounded hides
    minors = sum((a[i] * b[j] - a[j] * b[i]) ** 2 for i in range(len(a)) for j in range(i + 1, len(a)))
    smallest = pinv.RANK_TOL**2 * (g00 + g11) ** 2
    dq[~((np.abs(det) > smallest) & (minors > smallest))] = np.nan
    return dq


_HISTORY = ("qs", "positions", "errors", "dqs")


def _history_arrays(records, shape):
    """The fast path's records as whole arrays (..., K + 1, ...), the starts' `shape` first: runs
    that stopped repeat their last q, K(q) and ‖e‖, and have NaN steps."""
    arrays = {}
    for j, key in enumerate(_HISTORY, start=1):
        a = np.empty((len(records),) + records[0][j].shape)          # (K + 1, B, ...)
        for k, record in enumerate(records):
            if k:
                a[k] = np.nan if key == "dqs" else a[k - 1]
            a[k][record[0]] = record[j]
        arrays[key] = np.moveaxis(a, 0, 1).reshape(shape + a.shape[:1] + a.shape[2:])
    return arrays


# ---- the messages ------------------------------------------------------------------------------
def iterations_text(n):
    """'1 iteration', '5 iterations'."""
    return f"{n} iteration" + ("" if n == 1 else "s")


def _at_limits(arm, q):
    """'l2 = 5' for every joint sitting on a limit, joined by commas."""
    shown = arm.to_degrees(q)
    return ", ".join(f"{j.name} = {v:g}" + ("°" if j.kind == "revolute" else "")
                     for j, v, hit in zip(arm.joints, shown, arm.at_limit(q)) if hit)


def _pose_text(t):
    """For a message: the pose t that no configuration takes, its heading θ in degrees. A θ beyond a
    full turn was perhaps written in degrees; the text then says how to write it in radians."""
    found = "closed_form.pose_solutions finds none"
    tip = f"the tip at ({t[0]:.4g}, {t[1]:.4g}) with heading θ"
    if abs(t[2]) <= FULL_TURN:
        return f"{tip} = {np.degrees(t[2]):.4g}° ({found})"
    return (f"{tip} = {t[2]:g} rad = {np.degrees(t[2]):.4g}° ({found}; θ is in radians here: for {t[2]:g}° "
            f"write np.radians({t[2]:g}))")


def _still_falling(errors, tol, max_iter, method):
    """The advice for a run that reached its cap with ‖e‖ still falling: how many more iterations
    reach tol at the rate of its last steps (the factor per step over up to 20), and whether a larger
    cap is the way there (at most another cap's worth) or too slow to be."""
    w = min(len(errors) - 1, 20)
    rate = (errors[-1] / errors[-1 - w]) ** (1 / w)
    if not rate < 1:               # only the very last step fell
        return "; the error is still falling: a larger cap takes it further"
    more = np.log(tol / errors[-1]) / np.log(rate)
    about = f"{float(f'{more:.2g}'):,.0f}"                # two digits: it is an estimate
    if more <= max_iter:
        return (f"; the error is still falling: at this rate about {about} more iterations reach tol, so a "
                "larger cap gets there (a larger step size α may get there sooner)")
    return (f"; the error is still falling, but slowly: at this rate tol is about {about} more iterations "
            "away, so a larger cap is the slow way there; a larger step size α (while the steps stay stable)"
            + (" or Newton's method" if method == "gradient" else "") + " gets there sooner")


def _message(arm, status, errors, tol, qs, max_iter, t, method):
    """The status as a sentence, from the run's ‖e_k‖ (`errors`) and its iterates q_k (`qs`)."""
    nit, err, q, best = len(errors) - 1, errors[-1], qs[-1], int(np.argmin(errors))
    overshoots = err > 1.5 * errors[best]        # the error well above its lowest: the steps overshoot
    if status == "converged":
        return f"converged in {iterations_text(nit)} (‖e‖ = {err:.2g} < tol {tol:g})"
    if status == "diverged":
        return (f"diverged after {iterations_text(nit)}: the error grew without bound — "
                "try a smaller step size α")
    if status == "max_iter":
        stuck, steps = _at_limits(arm, q), np.diff(qs[-11:], axis=0)
        if overshoots:
            advice = (f"; the error is not falling (it was down to {errors[best]:.3g} at k = {best}): the "
                      "steps overshoot, so a smaller step size α helps more than a larger cap")
        elif np.any(np.sum(steps[1:] * steps[:-1], axis=-1) < 0):      # a step turned back on the last
            advice = "; the steps swing back and forth: a smaller step size α may get there sooner"
        elif nit and err < errors[-2]:
            advice = _still_falling(errors, tol, max_iter, method)
        else:
            advice = ""
        return (f"iteration cap reached: {iterations_text(max_iter)}, ‖e‖ = {err:.3g} is still above "
                f"tol {tol:g}" + (f" ({stuck} sits on its limit)" if stuck else "") + advice)
    if status == "out_of_reach":
        r, stuck = np.hypot(t[0], t[1]), _at_limits(arm, q)
        how = (f"the whole cap of {iterations_text(nit)}" if nit == max_iter
               else f"{iterations_text(nit)}, when its steps stopped moving the arm")
        ended = (f"the run ended at ‖e‖ = {err:.4g} after {how}"
                 + (f", with {stuck} on its limit" if stuck else ""))
        if r <= arm.reach:            # (x, y) within the reach, but not with this heading
            l2 = arm.elements[3]
            return (f"target pose out of reach: no configuration with {l2.label} in [{l2.limits[0]:g}, "
                    f"{l2.limits[1]:g}] puts {_pose_text(t)}, so no step size α helps; {ended}")
        if nit == max_iter and overshoots:
            ended += (f"; its steps overshoot (‖e‖ was down to {errors[best]:.4g} at k = {best}), so a "
                      "smaller step size α gets nearer")
        return (f"target out of reach: ‖(x, y)‖ = {r:.4g} > {arm.reach:g}, the arm's reach; the closest "
                f"reachable point is {r - arm.reach:.4g} away, and {ended}")
    if status == "limit":
        there = (f"no configuration within the limits puts {_pose_text(t)}"
                 if _pose_out_of_reach(arm, t) else "another start may still reach the target")
        return (f"stuck at a joint limit ({_at_limits(arm, q)}): the error would fall only past it, so "
                f"the step within the limits no longer moves the arm; ‖e‖ = {err:.3g} after "
                f"{iterations_text(nit)}; {there}")
    if status == "singular":
        return (f"singular Jacobian after {iterations_text(nit)}: its inverse does not exist here — "
                'use the SVD or the damped pseudo-inverse (inverse "svd" or "damped")')
    return (f"stalled after {iterations_text(nit)}: ‖e‖ = {err:.3g}, and the step no longer moves the joints "
            "(a critical point of E such as a local minimum, or a tol below what the step can resolve)")
