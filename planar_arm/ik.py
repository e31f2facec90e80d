r"""Numerical inverse kinematics: Newton's method and gradient descent, one loop for both.

Both iterate :math:`q_{k+1} = q_k + \alpha\,\Delta q_k` with the error
:math:`e_k = t - K(q_k)` and

* Newton:            :math:`\Delta q = J(q_k)^{+} e_k` (or :math:`J^{-1} e_k` when J is square),
* gradient descent:  :math:`\Delta q = J(q_k)^T e_k = -\nabla E(q_k)`, with
  :math:`E(q) = \tfrac12 \lVert t - K(q) \rVert^2`.

A target of length 2 is a position (x, y); of length 3 a full pose (x, y, θ), whose
angle error is wrapped to (−π, π]. The loop owns stopping, joint limits, divergence
and the history; each method is a one-line step function. Not converging is a result
(``success=False`` and a status), never an exception.

The loop is written once over *columns* (:mod:`planar_arm._columns`): for a single start
(:func:`solve`, :func:`newton`, :func:`gradient_descent`, with the whole history) it runs
on Python floats, a few µs an iteration; for many (:func:`solve_batch`, basin-of-attraction
maps) on arrays over the starts still running.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from . import pinv
from ._columns import ARRAYS, FLOATS, dot, stack
from ._validate import as_finite, as_vectors, choice, count, positive
from .transforms import _wrap, wrap_angle

__all__ = ["IKResult", "newton", "gradient_descent", "solve", "solve_batch",
           "newton_step", "gradient_step", "error", "error_function", "gradient",
           "wrap_angle", "METHODS", "METHOD_NAMES", "INVERSES", "LIMITS", "STATUSES"]

METHODS = ("newton", "gradient")
#: How each method is named in tables, titles and status lines.
METHOD_NAMES = {"newton": "Newton", "gradient": "gradient descent"}
INVERSES = ("right", "svd", "damped", "inv")
LIMITS = ("clip", "ignore")
#: Every status a run can end with.
STATUSES = ("converged", "diverged", "max_iter", "out_of_reach", "limit", "stalled", "singular")

_DIVERGED = 1e6       # ‖e‖ above (1 + ‖e0‖) times this, or |q| above it, counts as divergence
_STALL = 1e-12        # an applied step below this (relative to 1 + |q|) means the run stalled


def error(target, x):
    r"""The error :math:`e = t - K(q)`; for a pose the angle part is wrapped to (−π, π].

    Parameters
    ----------
    target : array_like, shape (..., m)
    x : array_like, shape (..., m)
        K(q): a position (m = 2) or a pose (m = 3).
    """
    t, x = np.broadcast_arrays(np.asarray(target, float), np.asarray(x, float))
    return np.moveaxis(stack(_error_columns(np.moveaxis(t, -1, 0), np.moveaxis(x, -1, 0))), 0, -1)


def _error_columns(t, x):
    """:func:`error` on columns (:mod:`planar_arm._columns`): t and x sequences of m columns."""
    e = [a - b for a, b in zip(t, x)]
    if len(e) == 3:
        e[2] = _wrap(e[2])
    return e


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
    t = _target(arm, target)
    q = arm.check(q, check_limits=False)
    x, _ = arm._position_and_jacobian(q, pose=t.size == 3)
    e = error(t, x)
    return 0.5 * np.sum(e * e, axis=-1)


def gradient(arm, target, q):
    r"""The gradient :math:`\nabla E(q) = -J(q)^T\,(t - K(q))` (chain rule), shape (..., n).

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> gradient(PS05_ARM, [5, 10], deg(90, 0, 8)).round(9) + 0.0
    array([90., 40.,  8.])
    """
    t = _target(arm, target)
    q = arm.check(q, check_limits=False)
    x, J = arm._position_and_jacobian(q, pose=t.size == 3)
    return -gradient_step(J, error(t, x))


def newton_step(J, e, inverse="right", damping=0.1):
    r"""Newton's step :math:`\Delta q = J^{+} e` (``inverse`` picks the pseudo-inverse).

    Parameters
    ----------
    J : ndarray, shape (..., m, n)
    e : ndarray, shape (..., m)
    inverse : {"right", "svd", "damped", "inv"}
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
    J, e, shape = _as_columns(J, e)
    with np.errstate(all="ignore"):
        dq, singular = _newton_columns(J, e, inverse, damping, ARRAYS)
    return _as_rows(np.where(singular, np.nan, stack(dq)), shape)


def gradient_step(J, e):
    r"""Gradient descent's step :math:`\Delta q = J^T e = -\nabla E(q)`, shape (..., n)."""
    J, e, shape = _as_columns(J, e)
    return _as_rows(stack(_gradient_columns(J, e)), shape)


def _as_columns(J, e):
    """Stacked J (..., m, n) and e (..., m) as columns over the flattened stack, and the stack's shape."""
    J, e = np.asarray(J, float), np.asarray(e, float)
    m, n = J.shape[-2:]
    shape = np.broadcast_shapes(J.shape[:-2], e.shape[:-1])
    J = np.moveaxis(np.broadcast_to(J, shape + (m, n)).reshape(-1, m, n), 0, -1)   # (m, n, B)
    return J, np.broadcast_to(e, shape + (m,)).reshape(-1, m).T, shape


def _as_rows(dq, shape):
    """dq from columns (n, B) back to the stack's shape (..., n)."""
    return dq.T.reshape(shape + dq.shape[:1])


def _gradient_columns(J, e):
    """:math:`J^T e` on columns: J rows of n columns, e m columns → n columns."""
    return [dot(column, e) for column in zip(*J)]


def _newton_columns(J, e, inverse, damping, xp):
    """Newton's step on columns, and which Jacobians the inverse cannot invert.

    J is m rows of n columns and e m columns (:mod:`planar_arm._columns`); returns the
    step (n columns) and the mask. Two-row and square 3×3 Jacobians take the closed forms
    of :mod:`planar_arm.pinv`; others are stacked into matrices for numpy's linear algebra
    (only where J is finite and invertible).
    """
    m = len(J)
    if inverse == "inv" and m == 3 == len(J[0]):
        dq, det, frob = pinv._inverse_columns(J, e, xp)
        return dq, abs(det) <= pinv.RANK_TOL * frob**3
    if m == 2 and inverse != "inv":
        if inverse == "svd":
            return pinv._svd_columns(J, e, xp=xp), False
        dq, det, trace = pinv._right_columns(J, e, damping**2 if inverse == "damped" else 0.0, xp)
        if inverse == "damped":
            return dq, False
        return dq, abs(det) <= pinv.RANK_TOL**2 * trace * trace
    n = len(J[0])
    Jr = np.moveaxis(stack([c for row in J for c in row]).reshape(m, n, -1), -1, 0)   # (B, m, n)
    er = stack(e).reshape(m, -1).T
    singular = _singular(Jr, inverse)
    ok = ~singular & np.all(np.isfinite(Jr), axis=(-2, -1)) & np.all(np.isfinite(er), axis=-1)
    dq = np.full((len(Jr), n), np.nan)
    Jo = Jr[ok]
    if inverse == "right":
        J_pinv = pinv._right_unchecked(Jo)
    elif inverse == "inv":
        J_pinv = np.linalg.inv(Jo)
    elif inverse == "svd":
        J_pinv = pinv.svd(Jo).pinv
    else:
        J_pinv = pinv._right_unchecked(Jo, damping**2)
    dq[ok] = (J_pinv @ er[ok][..., None])[..., 0]
    if xp is FLOATS:
        return dq[0].tolist(), bool(singular[0])
    return list(dq.T), singular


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
        The step :math:`\Delta q_k` computed at :math:`q_k`, before α (radians and
        lengths, as on the sheet); NaN where none was computed (the last iterate). With
        ``limits="clip"``, a joint sitting on its limit that the step would push further
        out is frozen and the step solved again without it.
    method, inverse : str
    alpha, tol : float
    target : ndarray, shape (m,)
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
        if self.qs is None:
            raise ValueError("table needs a run with history (solve, newton, gradient_descent)")
        q_names = [j.label + (" (°)" if j.kind == "revolute" else "") for j in self.arm.joints]
        x_names = ["x", "y", "θ (°)"][: self.target.size]
        width = decimals + 6
        head = f"{'k':>4} | " + " ".join(f"{c:>{width}}" for c in q_names) + " | " + \
            " ".join(f"{c:>{width}}" for c in x_names) + f" | {'‖e‖':>{width}}"
        lines = [head]
        x = self.positions.copy()
        if self.pose:
            x[:, 2] = np.degrees(wrap_angle(x[:, 2]))
        q = self.arm.to_degrees(self.qs)
        for k in range(self.nit + 1) if rows is None else rows:
            cells = [f"{v:{width}.{decimals}f}" for v in np.round(q[k], decimals) + 0.0]
            xs = [f"{v:{width}.{decimals}f}" for v in np.round(x[k], decimals) + 0.0]
            lines.append(f"{k:>4} | " + " ".join(cells) + " | " + " ".join(xs)
                         + f" | {self.errors[k]:{width}.{decimals + 3}f}")
        return "\n".join(lines)

    @property
    def pose(self):
        """True for a full-pose (x, y, θ) target."""
        return self.target.shape[-1] == 3


def _target(arm, target):
    t = as_finite(target, "target")
    if t.shape not in ((2,), (3,)):
        raise ValueError(f"target must be (x, y) or (x, y, θ), shape (2,) or (3,), got {t.shape}")
    return t


def _options(arm, t, method, alpha, tol, max_iter, inverse, damping, limits):
    choice(method, "method", METHODS)
    choice(limits, "limits", LIMITS)
    alpha = positive(alpha, "alpha")
    tol = positive(tol, "tol")
    max_iter = count(max_iter, "max_iter")
    if method == "newton":
        m = t.size
        if inverse is None:
            inverse = "inv" if m == arm.n else "right"
        choice(inverse, "inverse", INVERSES)
        if inverse == "inv" and m != arm.n:
            raise ValueError(f"inverse='inv' needs a square Jacobian, but J is {m}×{arm.n}: "
                             f"use 'right', 'svd' or 'damped'")
        if inverse == "right" and m > arm.n:
            raise ValueError(f"inverse='right' needs a wide Jacobian, but J is {m}×{arm.n}: use 'svd'")
        damping = positive(damping, "damping")
    else:
        inverse = None
    return alpha, tol, max_iter, inverse, damping


def _singular(J, inverse):
    """Stacked Jacobians (..., m, n) that the chosen inverse cannot invert, shape (...)."""
    if inverse == "inv":
        n = J.shape[-1]
        return np.abs(np.linalg.det(J)) <= pinv.RANK_TOL * np.linalg.norm(J, axis=(-2, -1)) ** n
    if inverse == "right":
        G = J @ np.swapaxes(J, -1, -2)
        return np.abs(np.linalg.det(G)) <= pinv.RANK_TOL**2 * np.trace(G, axis1=-2, axis2=-1) ** G.shape[-1]
    return np.zeros(J.shape[:-2], bool)


def _aim(arm, t):
    """Where Newton aims: t itself, or for a position beyond the reach the closest point of the reach disc."""
    r = np.hypot(t[0], t[1])
    if r <= arm.reach:
        return t
    aim = t.copy()
    aim[:2] *= arm.reach * (1 - 1e-9) / r
    return aim


def _distance(arm, target, q, pose, xp):
    """‖t − K(q)‖ on columns: target m numbers, q n columns."""
    e = _error_columns(target, arm._kinematics(q, pose, jacobian=False, xp=xp)[0])
    return xp.sqrt(dot(e, e))


_CODE = {s: i for i, s in enumerate(STATUSES)}


def _loop(arm, t, q0, method, alpha, tol, max_iter, inverse, damping, limits, history):
    """The one loop, over B starts at once; only the runs still going are computed.

    Parameters are checked by the callers; q0 has shape (B, n). Returns the final
    ``q`` (B, n), status ``code``, ``nit`` and ``error`` (arrays over B), and the history
    (arrays (B, K + 1, ...)) when asked.

    The state is a list of n joint columns (:mod:`planar_arm._columns`): Python floats
    for a single start, arrays over the runs still going for many. Runs that end leave
    the columns at the end of their iteration.
    """
    B, n = q0.shape
    xp = FLOATS if B == 1 else ARRAYS
    pose, newton, clip = t.size == 3, method == "newton", limits == "clip"
    tc = t.tolist()
    aim = _aim(arm, t).tolist() if newton else tc
    far = aim != tc
    # Each joint's limits, and the same moved in by a hair (to tell which joints sit on
    # theirs); limits are enforced on the joints that have any. Angles without limits are
    # kept in (−π, π] so the printed degrees stay readable.
    lo, hi = arm.limits.T.tolist()
    inner = [(a + 1e-9 * (1 + abs(a)) if math.isfinite(a) else a, b - 1e-9 * (1 + abs(b)) if math.isfinite(b) else b)
             for a, b in zip(lo, hi)]
    limited = [j for j in range(n) if clip and np.isfinite(arm.limits[j]).any()]
    wrap = [j for j in range(n) if arm.revolute_mask[j] and np.isinf(arm.limits[j]).all()]

    q = q0[0].tolist() if xp is FLOATS else list(q0.T.copy())
    q_end, code, nit, err_end = q0.copy(), np.full(B, -1), np.zeros(B, int), np.zeros(B)
    idx = np.arange(B)
    records = []      # with history: (idx, q, x, ‖e‖, Δq) of the runs going, per iteration
    with np.errstate(all="ignore"):
        for k in range(max_iter + 1):
            x, J = arm._kinematics(q, pose, xp=xp)
            e = _error_columns(tc, x)
            err = xp.sqrt(dot(e, e))
            if k == 0:
                bound = _DIVERGED * (1 + err)
            size = _largest(q, xp)
            # Go on while above tol, within bounds (NaN fails both), under the cap and invertible.
            go = (err >= tol) & (err <= bound) & (size <= _DIVERGED) & (k < max_iter)
            singular = False
            if newton:
                ea = _error_columns(aim, x) if far else e
                dq, singular = _newton_columns(J, ea, inverse, damping, xp)
                go = go & xp.not_(singular)
                if limited:
                    dq = _respect_limits(arm, aim, q, J, ea, dq, alpha, limited, (lo, hi), inner, pose, xp)
            else:
                dq = _gradient_columns(J, e)
            q_new = _take_step(q, dq, alpha, limited, (lo, hi), xp)
            stalled = go & (_largest([(a - b) / (1 + abs(b)) for a, b in zip(q_new, q)], xp) < _STALL)
            for j in wrap:
                q_new[j] = _wrap(q_new[j])
            if history:
                records.append((idx, q, x, err, [xp.where(go, d, np.nan) for d in dq]))
            keep = go & xp.not_(stalled)
            if xp.all(keep):
                q = q_new
                continue
            ending = _ending(err, tol, bound, size, singular, k == max_iter, xp)
            if xp is FLOATS:
                q_end[0], code[0], nit[0], err_end[0] = q, ending, k, err
                break
            end = ~keep
            i = idx[end]
            q_end[i], code[i], nit[i], err_end[i] = stack(q).T[end], ending[end], k, err[end]
            q, idx, bound = [c[keep] for c in q_new], idx[keep], bound[keep]
            if idx.size == 0:
                break
    # Name why the runs that ended without converging stopped, where a better reason is known.
    ended = (code == _CODE["stalled"]) | (code == _CODE["max_iter"])
    if np.hypot(t[0], t[1]) > arm.reach * (1 + 1e-12):
        code[ended] = _CODE["out_of_reach"]
    elif clip:
        code[(code == _CODE["stalled"]) & np.any(arm.at_limit(q_end), -1)] = _CODE["limit"]
    final = {"q": q_end, "code": code, "nit": nit, "error": err_end}
    return final, _history(records, B) if history else dict.fromkeys(_HISTORY)


_HISTORY = ("qs", "positions", "errors", "dqs")


def _take_step(q, dq, alpha, limited, limits, xp):
    """q + α·Δq with the limited joints clipped into their limits; n columns."""
    new = [a + alpha * d for a, d in zip(q, dq)]
    for j in limited:
        new[j] = xp.minimum(xp.maximum(new[j], limits[0][j]), limits[1][j])
    return new


def _largest(columns, xp):
    """max_j |c_j| over a sequence of columns."""
    if xp is FLOATS:
        return max(map(abs, columns))
    size = abs(columns[0])
    for c in columns[1:]:
        size = np.maximum(size, abs(c))
    return size


def _ending(err, tol, bound, size, singular, capped, xp):
    """Why runs stop: the status code of each, by precedence diverged > converged >
    max_iter > singular > stalled (what is left once the others are ruled out)."""
    code = xp.where(singular, _CODE["singular"], _CODE["stalled"])
    code = xp.where(capped, _CODE["max_iter"], code)
    code = xp.where(err < tol, _CODE["converged"], code)
    return xp.where((err <= bound) & (size <= _DIVERGED), code, _CODE["diverged"])


def _history(records, B):
    """The loop's records as whole arrays (B, K + 1, ...): runs that stopped repeat their
    last q, K(q) and ‖e‖, and have NaN steps."""
    if B == 1:                                # one start, on floats
        return {key: np.array([r[j] for r in records], float)[None] for j, key in enumerate(_HISTORY, start=1)}
    every = records[-1][0].size == B          # no run stopped before the last iteration
    hist = {}
    for j, key in enumerate(_HISTORY, start=1):
        rows = [stack(r[j]) if j != 3 else r[j] for r in records]
        if not every:
            for k, (idx, *_) in enumerate(records):
                if idx.size < B:              # fill in the runs that have stopped
                    full = np.full(rows[k].shape[:-1] + (B,), np.nan) if key == "dqs" else rows[k - 1].copy()
                    full[..., idx] = rows[k]
                    rows[k] = full
        hist[key] = np.moveaxis(np.stack(rows), -1, 0)
    return hist


def _respect_limits(arm, aim, q, J, e, dq, alpha, limited, limits, inner, pose, xp):
    """Newton's step where it pushes a joint that sits on its limit further out.

    Two ways to respect the limit: clip the step, or freeze the joint and solve the step
    again without it. Where a joint is blocked, take whichever lands nearer the aim.
    On columns (:mod:`planar_arm._columns`); returns the step.
    """
    blocked = [((q[j] <= inner[j][0]) & (dq[j] < 0)) | ((q[j] >= inner[j][1]) & (dq[j] > 0)) for j in limited]
    hit = blocked[0]
    for b in blocked[1:]:
        hit = hit | b
    if not xp.any(hit):
        return dq
    rows = None if xp is FLOATS or hit.all() else np.flatnonzero(hit)   # else: the runs that are blocked
    if rows is not None:
        q, e, dq_all, dq = [c[rows] for c in q], [c[rows] for c in e], dq, [c[rows] for c in dq]
        J = [[c[rows] if np.ndim(c) else c for c in row] for row in J]
        blocked = [b[rows] for b in blocked]
    # J with the blocked joints' columns zeroed
    free = dict(zip(limited, map(xp.not_, blocked)))
    Jf = [[c * free[j] if j in free else c for j, c in enumerate(row)] for row in J]
    # The right formula where what is left of J has full row rank, else the SVD route.
    resolved, singular = _newton_columns(Jf, e, "right" if len(J) == 2 else "svd", 0.0, xp)
    if xp.any(singular):
        resolved = [xp.where(singular, s, r) for s, r in zip(pinv._svd_columns(Jf, e, xp=xp), resolved)]

    clipped, freed = (_take_step(q, step, alpha, limited, limits, xp) for step in (dq, resolved))
    if xp is FLOATS:
        better = _distance(arm, aim, freed, pose, xp) < _distance(arm, aim, clipped, pose, xp)
    else:                   # both candidates in one kinematics call
        d = _distance(arm, aim, [np.concatenate(pair) for pair in zip(clipped, freed)], pose, xp)
        better = d[len(d) // 2:] < d[:len(d) // 2]
    chosen = [xp.where(better, r, s) for r, s in zip(resolved, dq)]
    if rows is None:
        return chosen
    for d, c in zip(dq_all, chosen):
        d[rows] = c
    return dq_all


def _at_limits(arm, q):
    """'l2 = 5' for every joint sitting on a limit, joined by commas."""
    shown = arm.to_degrees(q)
    return ", ".join(f"{j.name} = {v:g}" + ("°" if j.kind == "revolute" else "")
                     for j, v, hit in zip(arm.joints, shown, arm.at_limit(q)) if hit)


def _message(arm, status, nit, err, tol, q, max_iter, t):
    if status == "converged":
        return f"converged in {nit} iterations (‖e‖ = {err:.2g} < tol {tol:g})"
    if status == "diverged":
        return (f"diverged after {nit} iterations: the error grew without bound — "
                "try a smaller step size α")
    if status == "max_iter":
        stuck = _at_limits(arm, q)
        return (f"iteration cap reached: {max_iter} iterations, ‖e‖ = {err:.3g} is still above tol {tol:g}"
                + (f" ({stuck} sits on its limit)" if stuck else ""))
    if status == "out_of_reach":
        r = np.hypot(t[0], t[1])
        return (f"target out of reach: ‖(x, y)‖ = {r:.4g} > {arm.reach:g}, the arm's reach; the closest "
                f"reachable point is {r - arm.reach:.4g} away, and the run ended at ‖e‖ = {err:.4g}")
    if status == "limit":
        return (f"stuck at a joint limit ({_at_limits(arm, q)}): the step points outside the limits; "
                f"‖e‖ = {err:.3g} after {nit} iterations")
    if status == "singular":
        return (f"singular Jacobian after {nit} iterations: its inverse does not exist here — "
                "use inverse='svd' or 'damped'")
    return f"stalled after {nit} iterations: ‖e‖ = {err:.3g} stopped decreasing (a local minimum of E)"


def _defaults(method, alpha, max_iter):
    """The step size and iteration cap a method uses when none is given."""
    alpha = (1.0 if method == "newton" else 0.01) if alpha is None else alpha
    return alpha, (500 if max_iter is None else max_iter)


def solve(arm, target, q0, method="newton", alpha=None, tol=1e-6, max_iter=None,
          inverse=None, damping=0.1, limits="clip"):
    r"""Solve IK from one start, keeping the whole history.

    Parameters
    ----------
    arm : Arm
    target : array_like, shape (2,) or (3,)
        (x, y), or (x, y, θ) with θ in radians.
    q0 : array_like, shape (n,)
        The start (radians and lengths). Must lie within the limits unless ``limits="ignore"``.
    method : {"newton", "gradient"}
    alpha : float, optional
        Step size α > 0. Default 1 for Newton (the full step), 0.01 for gradient descent (the sheet's).
    tol : float, default 1e-6
        Converged when ‖t − K(q)‖ < tol.
    max_iter : int, optional
        At most this many steps (history of at most max_iter + 1 entries).
        Default 500.
    inverse : {"right", "svd", "damped", "inv"}, optional
        Newton's inverse; default "inv" for a square Jacobian, else "right".
    damping : float, default 0.1
        λ for ``inverse="damped"``.
    limits : {"clip", "ignore"}
        "clip" keeps every joint in its limits after each step (l2 in [5, 10]);
        "ignore" lets plain Newton go where it wants.

    Returns
    -------
    IKResult

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> r = solve(PS05_ARM, [5, 10], deg(90, 0, 8), limits="ignore")
    >>> r.success, round(float(r.q[2]), 2)
    (True, 1.18)
    """
    t = _target(arm, target)
    alpha, max_iter = _defaults(method, alpha, max_iter)
    alpha, tol, max_iter, inverse, damping = _options(arm, t, method, alpha, tol, max_iter,
                                                      inverse, damping, limits)
    q0 = arm.check(as_vectors(q0, "q0", arm.n), check_limits=limits == "clip")
    if q0.ndim != 1:
        raise ValueError(f"q0 must have shape ({arm.n},) — use solve_batch for many starts, got {q0.shape}")
    final, hist = _loop(arm, t, q0[None], method, alpha, tol, max_iter, inverse, damping, limits, True)
    status = STATUSES[final["code"][0]]
    nit = int(final["nit"][0])
    h = {key: v[0, : nit + 1] for key, v in hist.items()}
    q = final["q"][0]
    return IKResult(q=q, success=status == "converged", status=status,
                    message=_message(arm, status, nit, h["errors"][-1], tol, q, max_iter, t),
                    nit=nit, error=float(final["error"][0]), arm=arm, method=method, inverse=inverse, alpha=alpha, tol=tol, target=t,
                    limits=limits, **h)


def newton(arm, target, q0, alpha=1.0, tol=1e-6, max_iter=500, inverse=None, damping=0.1,
           limits="clip"):
    r"""Newton's method: :math:`q_{k+1} = q_k + \alpha\,J(q_k)^{+}\,[t - K(q_k)]`.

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

    See :func:`solve` for the parameters.

    Examples
    --------
    >>> from planar_arm import PS05_ARM, deg
    >>> r = gradient_descent(PS05_ARM, [5, 10], deg(90, 0, 8))
    >>> r.success
    True
    """
    return solve(arm, target, q0, "gradient", alpha, tol, max_iter, None, 0.1, limits)


def solve_batch(arm, target, q0s, method="newton", alpha=None, tol=1e-6, max_iter=None,
                inverse=None, damping=0.1, limits="clip", history=False):
    r"""Solve IK from many starts at once, vectorised (for basin-of-attraction maps).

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
    t = _target(arm, target)
    alpha, max_iter = _defaults(method, alpha, max_iter)
    alpha, tol, max_iter, inverse, damping = _options(arm, t, method, alpha, tol, max_iter,
                                                      inverse, damping, limits)
    q0s = arm.check(as_vectors(q0s, "q0s", arm.n), check_limits=limits == "clip")
    shape = q0s.shape[:-1]
    final, hist = _loop(arm, t, q0s.reshape(-1, arm.n), method, alpha, tol, max_iter, inverse,
                        damping, limits, history)
    status = np.array(STATUSES)[final["code"]].reshape(shape)
    counts = {s: int(np.sum(status == s)) for s in STATUSES if np.any(status == s)}
    h = {key: (None if v is None else v.reshape(shape + v.shape[1:])) for key, v in hist.items()}
    return IKResult(q=final["q"].reshape(shape + (arm.n,)), success=status == "converged",
                    status=status, message=", ".join(f"{v} {k}" for k, v in counts.items()),
                    nit=final["nit"].reshape(shape), method=method, inverse=inverse, alpha=alpha,
                    tol=tol, target=t, limits=limits, error=final["error"].reshape(shape), arm=arm, **h)
