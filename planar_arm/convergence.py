r"""The convergence lab's numbers: where the iterates go, and how fast they get there.

The sheet says "keep on iterating"; this module computes *why* the iterates go where they
go. It draws nothing: the figures of these results live in :mod:`planar_arm.plotting`
(:func:`~planar_arm.plotting.plot_family`, :func:`~planar_arm.plotting.plot_basins`,
:func:`~planar_arm.plotting.plot_sweep`, :func:`~planar_arm.plotting.plot_order`).

* **The solution family in joint space.** For a position target the arm is redundant: the
  solutions of K(q) = t form two curves in (α1, α2, l2), one per sign of α2
  (:func:`planar_arm.closed_form.position_family`); :func:`family_degrees` gives them in
  degrees, :func:`branch_of` names the branch a solved q reached.
* **Basins of attraction.** :func:`basin_map` solves a grid of starts (α1, α2) at a fixed l2
  in one call of :func:`planar_arm.ik.solve_batch` and labels each start by the branch it
  reached or by how it failed.
* **Step-size sweep.** :func:`step_sweep` counts iterations against α and compares the
  outcome with the local bound α < 2/σ_max² of gradient descent (α < 2 for Newton).
* **Convergence order.** :func:`convergence_order` fits log‖e_{k+1}‖ against log‖e_k‖;
  :func:`predicted_rate` gives the linear rate the linearisation predicts.

Angles are radians inside and degrees in every result meant for reading.
"""

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import closed_form, ik, pinv
from ._validate import as_finite, as_vector, as_vectors, choice, count, positive, scalar
from .arm import L1, L2_LIMITS_TEXT, PS05_ARM, as_arm
from .ik import IKResult
from .transforms import wrap_angle

__all__ = ["BRANCHES", "as_position", "lab_arm", "runs_with_history", "Family", "family_degrees", "Nearest",
           "nearest_branch", "branch_of", "LABELS", "BASIN_VIEWS", "BasinMap", "basin_map", "basin_labels",
           "KINDS", "StepSweep", "step_sweep", "Order", "convergence_order", "predicted_rate", "MAX_GRID"]

#: The two branches of the position family, by the sign of the wrapped α2.
BRANCHES = ("α2 ≥ 0", "α2 < 0")

#: A basin map's labels: the branch reached (0, 1), or how the run failed (2…6).
LABELS = ("branch α2 ≥ 0", "branch α2 < 0", "diverged", "iteration cap", "stuck at a limit",
          "out of reach", "stalled / singular")
_FAILURE_CODE = {"diverged": 2, "max_iter": 3, "limit": 4, "out_of_reach": 5, "stalled": 6,
                 "singular": 6}

#: How a step-size sweep classifies each run.
KINDS = ("converged", "slow", "unstable", "stuck")

#: What a basin map's figure can colour: the branch reached, the iterations, the failure.
BASIN_VIEWS = ("branch", "nit", "failure")


def as_position(target):
    """`target` as a position (x, y), shape (2,); ValueError otherwise."""
    t = as_finite(target, "target")
    if t.shape != (2,):
        raise ValueError(f"target must be a position (x, y), shape (2,), got {t.shape}")
    return t


def lab_arm(arm):
    """`arm` if it is the sheet's chain, :data:`~planar_arm.arm.PS05_ARM`'s: the family and the
    branches are the closed form of R(α1) T(l1) R(α2) T(l2) with :data:`~planar_arm.arm.L1` and
    :data:`~planar_arm.arm.L2_LIMITS` (:mod:`~planar_arm.closed_form`); ValueError otherwise."""
    def chain(a):           # each factor's kind and length, and l2's limits (α's may have any)
        return [(e.kind, e.length, e.limits if e.kind == "prismatic" else None) for e in a.elements]
    if chain(as_arm(arm)) != chain(PS05_ARM):
        raise ValueError(f"arm must be the sheet's, R(α1) T({L1:g}) R(α2) T(l2) with l2 in {L2_LIMITS_TEXT}: "
                         "the solution family is its closed form (to teach another such arm, change L1 "
                         f"and L2_LIMITS in planar_arm/arm.py), got {arm!r}")
    return arm


def runs_with_history(result, name="result", single=False):
    """One IKResult or a sequence of them, each a single-start run with its history, as a list
    (with `single`, exactly one IKResult, not a sequence)."""
    if single and not isinstance(result, IKResult):
        raise ValueError(f"{name} must be an IKResult, got {type(result).__name__}")
    results = list(result) if isinstance(result, (list, tuple)) else [result]
    if not results:
        raise ValueError(f"{name} must hold at least one IKResult")
    for r in results:
        if not isinstance(r, IKResult):
            raise ValueError(f"{name} must be an IKResult or a sequence of them, got {type(r).__name__}")
        if r.qs is None or np.ndim(r.q) != 1:
            raise ValueError(f"{name} must come from a single-start solve (ik.solve, ik.newton, "
                             f"ik.gradient_descent) with its history, got q of shape {np.shape(r.q)}")
    return results


# ---- 1. the solution family ---------------------------------------------------------------

class Family(NamedTuple):
    r"""The position family in degrees, for drawing.

    Attributes
    ----------
    l2 : ndarray, shape (k,)
    a1, a2 : ndarray, shape (2, k)
        α1 and α2 in degrees, wrapped to (−180°, 180°]; row b is branch b
        (0: α2 ≥ 0, 1: α2 < 0, both +180° where the elbow is folded flat, r = |l1 − l2|);
        NaN where that l2 cannot reach the target.
    """

    l2: np.ndarray
    a1: np.ndarray
    a2: np.ndarray


def family_degrees(target, l2=None):
    r"""The solution family of K(q) = t in degrees: for each l2, the two branches of α2.

    A view of :func:`planar_arm.closed_form.position_family` for plotting.

    Parameters
    ----------
    target : array_like, shape (2,)
    l2 : array_like, shape (k,), optional
        Where to sample; default 201 points over [5, 10].

    Returns
    -------
    Family

    Examples
    --------
    >>> fam = family_degrees([5, 10], l2=[5.0, 10.0])
    >>> fam.a2.round(3)
    array([[  90.   ,  112.024],
           [ -90.   , -112.024]])
    """
    fam = closed_form.position_family(as_position(target), l2=l2)
    a1, a2 = np.degrees(wrap_angle(fam.q[..., 0])), np.degrees(wrap_angle(fam.q[..., 1]))
    return Family(fam.l2, a1, a2)


class Nearest(NamedTuple):
    """The closed-form solution nearest to q at q's own l2.

    Attributes
    ----------
    branch : ndarray of int, shape (...)
        0 (α2 ≥ 0) or 1 (α2 < 0); −1 where q's l2 cannot reach the target.
    distance : ndarray, shape (...)
        The angular distance √(Δα1² + Δα2²) to it in degrees, each Δ wrapped; NaN where unreachable.
    """

    branch: np.ndarray
    distance: np.ndarray


def nearest_branch(q, target):
    r"""Which branch of the family is nearest to q, at q's own l2, and how far (degrees).

    A solved q lies on the family: its distance is ~0 and ``branch`` equals :func:`branch_of`.

    Parameters
    ----------
    q : array_like, shape (..., 3)
        (α1, α2, l2) in radians and length.
    target : array_like, shape (2,)

    Returns
    -------
    Nearest

    Examples
    --------
    >>> from planar_arm import deg
    >>> nb = nearest_branch(deg(90, 0, 8), [5, 10])
    >>> int(nb.branch), round(float(nb.distance), 2)
    (1, 105.55)
    """
    q = as_vectors(q, "q", 3)
    t = as_position(target)
    flat = q.reshape(-1, 3)
    fam = closed_form.position_family(t, l2=flat[:, 2])                 # q: (2, k, 3)
    d = np.degrees(wrap_angle(fam.q[..., :2] - flat[None, :, :2]))
    dist = np.sqrt(np.sum(d * d, axis=-1))              # (2, k), NaN on both branches where l2 cannot reach t
    branch = np.where(np.isnan(dist[0]), -1, np.argmin(dist, axis=0))
    return Nearest(branch.reshape(q.shape[:-1]), dist.min(axis=0).reshape(q.shape[:-1]))


def _branch_sign(q):
    return (wrap_angle(q[..., 1]) < 0).astype(int)


def branch_of(q, target, tol=1e-5):
    r"""The branch a solved q reached: 0 where the wrapped α2 ≥ 0, 1 where α2 < 0.

    Parameters
    ----------
    q : array_like, shape (..., 3)
        (α1, α2, l2) in radians and length, e.g. ``IKResult.q``.
    target : array_like, shape (2,)
    tol : float, default 1e-5
        q counts as a solution when ‖t − K(q)‖ < tol (K from :mod:`~planar_arm.closed_form`).

    Returns
    -------
    branch : ndarray of int, shape (...)
        0 or 1, and −1 where q is not a solution (it lies on no branch).

    Examples
    --------
    >>> from planar_arm import closed_form
    >>> fam = closed_form.position_family([5, 10], l2=[8.0])
    >>> branch_of(fam.q[:, 0], [5, 10])
    array([0, 1])
    >>> from planar_arm import deg
    >>> int(branch_of(deg(90, 0, 8), [5, 10]))
    -1
    """
    q = as_vectors(q, "q", 3)
    t = as_position(target)
    tol = positive(tol, "tol")
    err = np.linalg.norm(closed_form.position(q) - t, axis=-1)
    return np.where(err < tol, _branch_sign(q), -1)


# ---- 2. basins of attraction -------------------------------------------------------------

@dataclass(frozen=True)
class BasinMap:
    r"""Where each start of a grid (α1, α2) at fixed l2 ends up.

    Attributes
    ----------
    a1, a2 : ndarray, shape (n,)
        The grid's α1 (columns) and α2 (rows) in degrees, from −180° in steps of 360°/n.
    l2 : float
        The starts' l2.
    label : ndarray of int, shape (n, n)
        ``label[i, j]`` for the start (a1[j], a2[i]): an index into :data:`LABELS` —
        0 / 1 the branch reached (sign of α2), 2 diverged, 3 iteration cap, 4 stuck at a
        limit, 5 out of reach, 6 stalled or singular.
    result : IKResult
        The batched run; its ``q`` (n, n, 3), ``status``, ``nit`` and ``error`` (n, n).
    target : ndarray, shape (2,)
    """

    a1: np.ndarray
    a2: np.ndarray
    l2: float
    label: np.ndarray
    result: IKResult = field(repr=False)
    target: np.ndarray

    @property
    def nit(self):
        """Iterations of each start, shape (n, n)."""
        return self.result.nit

    @property
    def method(self):
        return self.result.method

    @property
    def alpha(self):
        return self.result.alpha

    @property
    def counts(self):
        """How many starts got each label, ``{label name: count}`` (labels that occur)."""
        return {name: int(np.sum(self.label == i)) for i, name in enumerate(LABELS)
                if np.any(self.label == i)}

    def fraction(self, name):
        """Share of the starts with the label `name` (one of :data:`LABELS`)."""
        choice(name, "name", LABELS)
        return float(np.mean(self.label == LABELS.index(name)))

    def at(self, a1, a2):
        """The label (a name from :data:`LABELS`) of the grid start nearest to (a1, a2), in degrees.

        Examples
        --------
        >>> from planar_arm import PS05_ARM
        >>> basin_map(PS05_ARM, [5, 10], n=8).at(90, 0)        # the sheet's start, at l2 = 8
        'branch α2 < 0'
        """
        a1, a2 = scalar(a1, "a1"), scalar(a2, "a2")
        step = 360.0 / self.a1.size
        j, i = (int(np.round((180.0 - (180.0 - v) % 360.0 + 180.0) / step)) % self.a1.size for v in (a1, a2))
        return LABELS[int(self.label[i, j])]


def basin_labels(result):
    """Label a batched result for :class:`BasinMap`: branch 0/1 where it converged, else the failure code.

    Parameters
    ----------
    result : IKResult
        From :func:`planar_arm.ik.solve_batch`, q of shape (..., 3).

    Returns
    -------
    label : ndarray of int, shape (...)
    """
    if not isinstance(result, IKResult):
        raise ValueError(f"result must be an IKResult (from ik.solve_batch), got {type(result).__name__}")
    label = np.full(np.shape(result.success), _FAILURE_CODE["stalled"])
    for status, code in _FAILURE_CODE.items():
        label[result.status == status] = code
    label[result.success] = _branch_sign(result.q[result.success])
    return label


#: The largest grid :func:`basin_map` solves: n × n = a million starts (Newton: seconds, 0.5 GB).
MAX_GRID = 1000


def basin_map(arm, target, l2=8.0, n=200, method="newton", alpha=None, max_iter=200, tol=1e-6,
              inverse=None, damping=0.1, limits="clip"):
    r"""Basins of attraction: solve every start of an n×n grid (α1, α2) at fixed l2 at once.

    The grid covers [−180°, 180°)² (a1 = −180° + 360° j/n); all n² starts go to
    :func:`planar_arm.ik.solve_batch` in one call. 200×200 takes well under a second
    for Newton (α = 1) and gradient descent (α = 0.01) on two cores.

    Parameters
    ----------
    arm : Arm
        The sheet's arm (:func:`lab_arm`).
    target : array_like, shape (2,)
    l2 : float, default 8
        The starts' prismatic length, within its limits.
    n : int, default 200
        Grid points per axis, 2 … :data:`MAX_GRID`.
    method : {"newton", "gradient"}
    alpha : float, optional
        Step size; default 1 for Newton, 0.01 for gradient descent.
    max_iter : int, default 200
        The iteration cap: a start still running then is labelled "iteration cap".
    tol, inverse, damping, limits
        As for :func:`planar_arm.ik.solve`.

    Returns
    -------
    BasinMap

    Examples
    --------
    >>> from planar_arm import PS05_ARM
    >>> m = basin_map(PS05_ARM, [5, 10], n=20, method="gradient")
    >>> m.label.shape, m.counts
    ((20, 20), {'branch α2 ≥ 0': 200, 'branch α2 < 0': 200})
    """
    lab_arm(arm)
    t = as_position(target)
    n, l2 = count(n, "n", minimum=2), scalar(l2, "l2")
    if n > MAX_GRID:
        raise ValueError(f"n must be at most {MAX_GRID} (n × n starts are solved), got {n}")
    grid = -180.0 + 360.0 * np.arange(n) / n
    A1, A2 = np.meshgrid(np.radians(grid), np.radians(grid))         # rows: α2, columns: α1
    q0s = np.stack([A1, A2, np.full_like(A1, l2)], axis=-1)
    arm.check(q0s[:1, :1], check_limits=limits == "clip")               # "l2 = 12 is outside its limits"
    result = ik.solve_batch(arm, t, q0s, method=method, alpha=alpha, tol=tol, max_iter=max_iter,
                            inverse=inverse, damping=damping, limits=limits)
    return BasinMap(grid, grid.copy(), l2, basin_labels(result), result, t)



# ---- 3. step-size sweep ------------------------------------------------------------------

@dataclass(frozen=True)
class StepSweep:
    r"""Iterations to converge against the step size α, from one start.

    Attributes
    ----------
    method : str
    alphas : ndarray, shape (k,)
        Increasing.
    nit : ndarray of int, shape (k,)
    status : ndarray of str, shape (k,)
    kind : ndarray of str, shape (k,)
        One of :data:`KINDS` per α: "converged"; "slow" (the cap came while ‖e‖ was still
        falling steadily: α too small); "unstable" (diverged, or wandered without settling:
        α too large); "stuck" (on a limit, stalled, singular, out of reach).
    branch : ndarray of int, shape (k,)
        The branch reached (0: α2 ≥ 0, 1: α2 < 0), −1 where not converged.
    results : list of IKResult
        Every run, with its history.
    q0 : ndarray, shape (3,)
    q_solution : ndarray, shape (3,)
        The solution reached with the smallest converging α (the gradient flow's end);
        NaN if none converged.
    sigma_start, sigma_solution : float
        σ_max of J at the start and at q_solution.
    bound_start, bound_solution : float
        The local bound on α there: 2/σ_max² for gradient descent, 2 for Newton.
    explanation : str
        What the sweep shows about the bound, with its numbers.
    """

    method: str
    alphas: np.ndarray
    nit: np.ndarray
    status: np.ndarray
    kind: np.ndarray
    branch: np.ndarray
    results: list = field(repr=False)
    q0: np.ndarray = field(repr=False)
    q_solution: np.ndarray = field(repr=False)
    sigma_start: float = np.nan
    sigma_solution: float = np.nan
    bound_start: float = np.nan
    bound_solution: float = np.nan
    explanation: str = ""

    @property
    def converged(self):
        """Boolean mask over alphas, shape (k,)."""
        return self.kind == "converged"

    @property
    def largest_converging(self):
        """The largest α that converged (NaN if none)."""
        return float(self.alphas[self.converged].max()) if self.converged.any() else np.nan

    @property
    def first_unstable(self):
        """The smallest α classified unstable above the smallest converging one (NaN if none)."""
        if not self.converged.any():
            return np.nan
        above = (self.kind == "unstable") & (self.alphas > self.alphas[self.converged].min())
        return float(self.alphas[above].min()) if above.any() else np.nan


def _kind(r):
    if r.success:
        return "converged"
    if r.status == "max_iter":
        tail = r.errors[r.errors.size // 2:]
        steady = np.all(np.diff(tail) <= 1e-12 * (1 + tail[:-1]))
        return "slow" if steady else "unstable"
    return "unstable" if r.status == "diverged" else "stuck"


def _local_bound(arm, method, q):
    """σ_max of the position Jacobian J(q) (NaN where q is: no α converged), and the local bound
    on α there: 2 for Newton, 2/σ_max² for gradient descent."""
    sigma = float(pinv.svd(arm.jacobian(q, check_limits=False)).S[0]) if np.isfinite(q).all() else np.nan
    return sigma, 2.0 if method == "newton" else 2.0 / sigma**2


def _sweep_explanation(method, alphas, kind, s0, s1, b0, b1, b_last):
    """What the sweep shows; b_last is the local bound where the largest converging α ended."""
    ok = kind == "converged"
    if method == "newton":
        odd = alphas[(kind == "unstable") & (alphas < 2)]
        text = ("Near a solution Newton's error shrinks by |1 − α| per step (J J⁺ = I), so the "
                "local bound is α < 2 wherever J has full rank: quadratic at α = 1, linear otherwise.")
        if ok.any():
            text += f" Here Newton converged for α from {alphas[ok].min():.3g} to {alphas[ok].max():.3g}."
        if odd.size:
            text += (f" Far from the solution the linearisation does not hold: "
                     f"{', '.join(f'{a:.3g}' for a in odd)} (below 2) still wandered without settling.")
        return text
    text = (f"Local bound α < 2/σ_max²: {b0:.3g} at the start (σ_max = {s0:.3g}) and {b1:.3g} at the "
            f"solution the smallest step reaches (σ_max = {s1:.3g}).")
    if ok.any():
        text += f" Gradient descent converged up to α = {alphas[ok].max():.3g}"
        bad = alphas[(kind == "unstable") & (alphas > alphas[ok].min())]
        text += f" and failed to settle from α = {bad.min():.3g} on." if bad.size else "."
    text += (" The bound is local: it holds where J is. The iterates travel through configurations "
             "with larger or smaller σ_max, and clipping at l2's limits changes J, so the bound at "
             "the start only governs the first steps; whether the iterates finally settle is decided "
             "by the bound at the solution they approach.")
    if ok.any() and alphas[ok].max() > b0:
        text += (f" Here the start's bound is conservative: α = {alphas[ok].max():.3g} > {b0:.3g} "
                 f"still converges, because J is smaller (σ_max {s1:.3g} < {s0:.3g}) where the "
                 "iterates end.")
    if ok.any() and alphas[ok].max() > b1:
        text += (f" And α = {alphas[ok].max():.3g}, above the bound {b1:.3g}, converges because it ends at "
                 f"another solution of the family, where the bound is {b_last:.3g}: each α may settle on a "
                 "different solution, with a bound of its own.")
    return text


def _step_sizes(alphas, method, bound):
    """The sweep's step sizes, sorted; by default 41 on a log scale (see :func:`step_sweep`)."""
    if alphas is None:
        alphas = np.geomspace(0.01, 4, 41) if method == "newton" else bound * np.geomspace(0.01, 10, 41)
    alphas = as_finite(alphas, "alphas")
    if alphas.ndim != 1 or alphas.size == 0 or np.any(alphas <= 0):
        raise ValueError(f"alphas must be a non-empty 1-D array of step sizes > 0, got {alphas!r}")
    return np.sort(alphas)


def step_sweep(arm, target, q0, method="gradient", alphas=None, max_iter=1000, tol=1e-6,
               inverse=None, limits="clip"):
    r"""Iterations to converge against α, and the local bound on α, from one start.

    For gradient descent the linearisation :math:`e_{k+1} \approx (I - \alpha J J^T) e_k` is
    stable when :math:`\alpha < 2/\sigma_{max}^2(J)`; for Newton :math:`e_{k+1} \approx (1 - \alpha)\, e_k`,
    stable for α < 2. Both are local.

    Parameters
    ----------
    arm : Arm
    target : array_like, shape (2,)
    q0 : array_like, shape (3,)
        The start, radians and length (as for :func:`planar_arm.ik.solve`; e.g. ``sheet.q0()``).
    method : {"newton", "gradient"}
    alphas : array_like, shape (k,), optional
        Step sizes > 0. Default 41 on a log scale: for Newton 0.01 to 4; for gradient
        descent 0.01 to 10 times the start's bound 2/σ_max².
    max_iter, tol, inverse, limits
        As for :func:`planar_arm.ik.solve` (here `max_iter` 1000).

    Returns
    -------
    StepSweep

    Examples
    --------
    >>> from planar_arm import PS05_ARM, sheet
    >>> s = step_sweep(PS05_ARM, [5, 10], sheet.q0(), alphas=[0.001, 0.01, 0.05])
    >>> s.kind.tolist(), round(s.bound_start, 5)
    (['converged', 'converged', 'unstable'], 0.00515)
    """
    lab_arm(arm)
    t = as_position(target)
    choice(method, "method", ik.METHODS)
    q0 = arm.check(as_vector(q0, "q0", arm.n), check_limits=limits == "clip")
    s0, b0 = _local_bound(arm, method, q0)
    alphas = _step_sizes(alphas, method, b0)
    runs = [ik.solve(arm, t, q0, method, a, tol, max_iter, inverse, limits=limits) for a in alphas]
    kind = np.array([_kind(r) for r in runs])
    ok = kind == "converged"
    q_solution = runs[int(np.argmax(ok))].q if ok.any() else np.full(3, np.nan)
    s1, b1 = _local_bound(arm, method, q_solution)
    b_last = _local_bound(arm, method, runs[np.flatnonzero(ok)[-1]].q)[1] if ok.any() else np.nan
    branch = np.array([int(_branch_sign(r.q)) if r.success else -1 for r in runs])
    return StepSweep(method, alphas, np.array([r.nit for r in runs]), np.array([r.status for r in runs]),
                     kind, branch, runs, q0, q_solution, s0, s1, b0, b1,
                     _sweep_explanation(method, alphas, kind, s0, s1, b0, b1, b_last))


# ---- 4. convergence order ----------------------------------------------------------------

class Order(NamedTuple):
    r"""The measured convergence order and linear rate.

    Attributes
    ----------
    order : float
        The slope of log‖e_{k+1}‖ against log‖e_k‖ (least squares).
    rate : float
        The linear rate ‖e_{k+1}‖/‖e_k‖ (geometric mean over the fitted pairs).
    pairs : ndarray, shape (p, 2)
        The pairs (‖e_k‖, ‖e_{k+1}‖) used.
    """

    order: float
    rate: float
    pairs: np.ndarray


def _errors(errors):
    if isinstance(errors, IKResult):
        errors = runs_with_history(errors, "errors", single=True)[0].errors
    e = as_finite(errors, "errors")
    if e.ndim != 1:
        raise ValueError(f"errors must be a 1-D history (or an IKResult), got shape {e.shape}")
    return e


def convergence_order(errors, lo=1e-10, hi=1e-1, floor=1e-13):
    r"""Measure the convergence order from an error history.

    Near a solution :math:`\lVert e_{k+1} \rVert \approx C \lVert e_k \rVert^p`; the order p is
    the slope of log‖e_{k+1}‖ against log‖e_k‖ (least squares), fitted over the asymptotic
    part: the pairs with ‖e_k‖ in [lo, hi] and ‖e_{k+1}‖ in [floor, hi], above round-off
    (≈ 1e-15 here). Newton with α = 1 gives p ≈ 2; Newton with a shorter step α < 1 p ≈ 1 with
    rate ≈ |1 − α|; the damped inverse and gradient descent p ≈ 1 (:func:`predicted_rate` gives
    each linear rate).

    Parameters
    ----------
    errors : IKResult or array_like, shape (k,)
        ``IKResult.errors``. Solve with a small ``tol`` (e.g. 1e-10) so the history reaches
        the window. Newton's quadratic phase is short (a few steps from 1e-1 to round-off);
        widen ``hi`` if it leaves fewer than two pairs.
    lo, hi : float
        The window for ‖e_k‖, 0 < lo < hi.
    floor : float, default 1e-13
        ‖e_{k+1}‖ below this is round-off and not used; 0 < floor <= lo.

    Returns
    -------
    Order

    Raises
    ------
    ValueError
        If fewer than two pairs with different ‖e_k‖ fall in the window.

    Examples
    --------
    >>> convergence_order([1e-1, 1e-2, 1e-4, 1e-8, 1e-16]).order.round(6)
    np.float64(2.0)
    >>> convergence_order(0.5 ** np.arange(40)).rate.round(6)
    np.float64(0.5)
    """
    e = _errors(errors)
    lo, hi, floor = _window(lo, hi, floor)
    a, b = e[:-1], e[1:]
    keep = (a >= lo) & (a <= hi) & (b >= floor) & (b <= hi)
    pairs = np.unique(a[keep]).size            # a slope needs two different ‖e_k‖
    if pairs < 2:
        raise ValueError(f"errors has {pairs} pair(s) (‖e_k‖, ‖e_k+1‖) with different ‖e_k‖ in the window "
                         f"‖e_k‖ in [{lo:g}, {hi:g}], ‖e_k+1‖ in [{floor:g}, {hi:g}], need at least 2: "
                         "solve with a smaller tol, or widen the window (Newton's fast phase is short: "
                         "try hi=1)")
    x, y = np.log(a[keep]), np.log(b[keep])
    order = np.polyfit(x, y, 1)[0]
    return Order(order, np.exp(np.mean(y - x)), np.column_stack([a[keep], b[keep]]))


def _window(lo, hi, floor):
    """The checked window of :func:`convergence_order`: 0 < floor ≤ lo < hi."""
    lo, hi, floor = positive(lo, "lo"), positive(hi, "hi"), positive(floor, "floor")
    if not lo < hi:
        raise ValueError(f"lo must be below hi, got lo = {lo:g}, hi = {hi:g}")
    if not floor <= lo:
        raise ValueError(f"floor must be at most lo, got floor = {floor:g}, lo = {lo:g}")
    return lo, hi, floor


def predicted_rate(arm, result):
    r"""The linear rate the linearisation at the solution predicts.

    Near q* one step maps the error by :math:`I - \alpha\,J M` with M the step's matrix
    (:math:`\Delta q = M e`), so the rate is the largest :math:`|1 - \alpha g_i|` over the
    gains :math:`g_i` of :math:`J M`, from the singular values :math:`\sigma_i` of :math:`J(q^*)`:

    * Newton: :math:`J J^+ = I`, so :math:`|1 - \alpha|` (0 means faster than linear: quadratic at
      α = 1); with the damped inverse :math:`g_i = \sigma_i^2 / (\sigma_i^2 + \lambda^2)`;
    * gradient descent: :math:`g_i = \sigma_i^2` (:math:`J J^T`).

    Parameters
    ----------
    arm : Arm
    result : IKResult
        A single-start run; q* is its last iterate. The rate is that of the linearisation there, so
        it speaks of convergence where q* is a solution (or next to one, as for a run stopped by
        l2's limit); elsewhere a rate above 1 says that steps of this α do not settle there.

    Returns
    -------
    float

    Examples
    --------
    >>> from planar_arm import PS05_ARM, sheet, ik
    >>> r = ik.gradient_descent(PS05_ARM, [5, 10], sheet.q0(), tol=1e-10)
    >>> round(predicted_rate(PS05_ARM, r), 3), round(float(convergence_order(r).rate), 3)
    (0.639, 0.639)
    """
    r = runs_with_history(result, single=True)[0]
    S = pinv.svd(as_arm(arm).jacobian(r.q, pose=r.pose, check_limits=False)).S
    if r.method == "gradient":
        gains = S**2
    else:
        gains = S**2 / (S**2 + r.damping**2) if r.inverse == "damped" else np.ones_like(S)
    return float(np.max(np.abs(1.0 - r.alpha * gains)))
