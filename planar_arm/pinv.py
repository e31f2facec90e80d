r"""Pseudo-inverses of a Jacobian, and when each one applies.

For :math:`A` of shape m×n (here :math:`J = DK`, 2×3):

=========  =====================================  ==========================================
method     formula                                applies when
=========  =====================================  ==========================================
left       :math:`(A^TA)^{-1}A^T`                 rank n (independent columns; needs m ≥ n);
                                                  then :math:`A^+A = I_n`
right      :math:`A^T(AA^T)^{-1}`                 rank m (independent rows; needs m ≤ n);
                                                  then :math:`AA^+ = I_m`
svd        :math:`V\,W^+U^T`                      always (small singular values cut off)
damped     :math:`A^T(AA^T + \lambda^2 I)^{-1}`   always for λ > 0; biased, but bounded
                                                  near singularities
inv        :math:`A^{-1}` (:func:`inverse`)       square and non-singular
=========  =====================================  ==========================================

All functions take stacks of matrices, shape (..., m, n). Each checks its argument and says
when it does not apply; the solvers call :func:`pseudo_inverse` instead, which computes the same
matrix as the one named, for a J already known to be valid, and gives NaN, not an error, where that
inverse does not exist (a determinant test instead of the rank test; see there).
"""

from typing import NamedTuple

import numpy as np

from ._validate import as_matrices, choice, non_negative, positive

__all__ = ["left", "right", "svd", "damped", "inverse", "pseudo_inverse", "SVD", "RANK_TOL", "METHODS"]

#: What :func:`pseudo_inverse` computes, by name.
METHODS = ("right", "svd", "damped", "inv")

#: Relative size below which a singular value counts as zero (rank tests and the SVD cut-off).
RANK_TOL = 1e-10
# The smallest normal float: the floor of the cut-offs, so that a zero matrix has rank 0.
_TINY = np.finfo(float).tiny


def _rank_deficient(A, k):
    """True where the stacked matrices have fewer than k singular values above the tolerance."""
    s = np.linalg.svd(A, compute_uv=False)
    return s[..., k - 1] <= RANK_TOL * np.maximum(s[..., 0], _TINY)


def left(A):
    r"""Left pseudo-inverse :math:`A^+ = (A^TA)^{-1}A^T`, so that :math:`A^+A = I`.

    Applies when the columns of A are linearly independent (rank n, so m ≥ n).

    Parameters
    ----------
    A : array_like, shape (..., m, n)

    Returns
    -------
    A_pinv : ndarray, shape (..., n, m)

    Raises
    ------
    ValueError
        If m < n or the columns are dependent; the message says which method applies.

    Examples
    --------
    >>> left([[1.0], [1.0]])
    array([[0.5, 0.5]])
    """
    A = as_matrices(A, "A")
    m, n = A.shape[-2:]
    if m < n:
        raise ValueError(f"left pseudo-inverse needs m >= n (a tall matrix), A is {m}×{n}: "
                         "its columns cannot be independent — use the right pseudo-inverse")
    if np.any(_rank_deficient(A, n)):
        raise ValueError(f"left pseudo-inverse needs linearly independent columns, "
                         f"but A ({m}×{n}) has rank < {n}: AᵀA is singular — use svd or damped")
    return np.linalg.solve(A.mT @ A, A.mT)


def right(A):
    r"""Right pseudo-inverse :math:`A^+ = A^T(AA^T)^{-1}`, so that :math:`AA^+ = I`.

    Applies when the rows of A are linearly independent (rank m, so m ≤ n): the
    case of the sheet's 2×3 Jacobian, whose columns 2–3 have the minor −l2 ≠ 0.

    Parameters
    ----------
    A : array_like, shape (..., m, n)

    Returns
    -------
    A_pinv : ndarray, shape (..., n, m)

    Raises
    ------
    ValueError
        If m > n or the rows are dependent; the message says which method applies.

    Examples
    --------
    >>> right([[-18.0, -8.0, 0.0], [0.0, 0.0, 1.0]]).round(6) + 0.0
    array([[-0.046392,  0.      ],
           [-0.020619,  0.      ],
           [ 0.      ,  1.      ]])
    """
    A = as_matrices(A, "A")
    m, n = A.shape[-2:]
    if m > n:
        raise ValueError(f"right pseudo-inverse needs m <= n (a wide matrix), A is {m}×{n}: "
                         "its rows cannot be independent — use the left pseudo-inverse")
    if np.any(_rank_deficient(A, m)):
        raise ValueError(f"right pseudo-inverse needs linearly independent rows, "
                         f"but A ({m}×{n}) has rank < {m}: AAᵀ is singular — use svd or damped")
    return A.mT @ np.linalg.inv(A @ A.mT)


class SVD(NamedTuple):
    r"""The SVD route :math:`A^+ = V W^+ U^T` with its factors.

    Attributes
    ----------
    pinv : ndarray, shape (..., n, m)
        :math:`A^+`.
    U : ndarray, shape (..., m, m)
    S : ndarray, shape (..., min(m, n))
        The singular values, largest first (the diagonal of W).
    Vt : ndarray, shape (..., n, n)
        :math:`V^T`; its last n − rank rows span the null space of A.
    rank : ndarray of int, shape (...)
        Singular values kept (above ``cutoff`` · σ_max).
    """

    pinv: np.ndarray
    U: np.ndarray
    S: np.ndarray
    Vt: np.ndarray
    rank: np.ndarray

    @property
    def W(self):
        """The m×n matrix with S on its diagonal, as the sheet writes it."""
        W = np.zeros(self.S.shape[:-1] + (self.U.shape[-1], self.Vt.shape[-1]))       # m×n
        k = np.arange(self.S.shape[-1])
        W[..., k, k] = self.S
        return W


def svd(A, cutoff=RANK_TOL):
    r"""Pseudo-inverse by singular value decomposition, :math:`A = U W V^T \Rightarrow A^+ = V W^+ U^T`.

    :math:`W^+` is W transposed with every singular value σ > cutoff·σ_max replaced by
    1/σ and the rest by 0. Applies to every matrix, singular or not.

    Parameters
    ----------
    A : array_like, shape (..., m, n)
    cutoff : float, default 1e-10
        Relative threshold below which singular values count as zero.

    Returns
    -------
    SVD
        ``pinv`` and the factors ``U``, ``S``, ``Vt`` (full, square U and V).

    Examples
    --------
    >>> r = svd([[-18.0, -8.0, 0.0], [0.0, 0.0, 1.0]])
    >>> r.S.round(3)
    array([19.698,  1.   ])
    >>> r.pinv.round(5) + 0.0
    array([[-0.04639,  0.     ],
           [-0.02062,  0.     ],
           [ 0.     ,  1.     ]])
    """
    return _svd(as_matrices(A, "A"), non_negative(cutoff, "cutoff"))


def _svd(A, cutoff=RANK_TOL):
    """:func:`svd` without checks."""
    U, S, Vt = np.linalg.svd(A, full_matrices=True)
    keep = S > np.maximum(cutoff * S[..., :1], _TINY)
    S_inv = np.divide(1.0, S, out=np.zeros_like(S), where=keep)
    k = S.shape[-1]
    pinv = Vt[..., :k, :].mT @ (S_inv[..., :, None] * U[..., :, :k].mT)
    return SVD(pinv, U, S, Vt, keep.sum(axis=-1))


def damped(A, damping=0.1):
    r"""Damped least squares :math:`A^T(AA^T + \lambda^2 I)^{-1}` (Levenberg–Marquardt step).

    Defined for every A when λ > 0. It trades a little accuracy for bounded steps
    near singular configurations: each singular value σ is inverted as
    :math:`\sigma / (\sigma^2 + \lambda^2)` instead of :math:`1/\sigma`; that is how it is
    computed, so that it exists in floating point too (for a singular A with a tiny λ, whose
    :math:`AA^T + \lambda^2 I` rounds to singular, and for a λ whose square overflows).

    Parameters
    ----------
    A : array_like, shape (..., m, n)
    damping : float, default 0.1
        λ > 0.

    Returns
    -------
    A_pinv : ndarray, shape (..., n, m)

    Examples
    --------
    >>> damped([[2.0, 0.0]], damping=1.0)
    array([[0.4],
           [0. ]])
    """
    return _damped(as_matrices(A, "A"), positive(damping, "damping"))


def _damped(A, lam):
    r""":func:`damped` without checks, computed through the SVD :math:`A = U\,\mathrm{diag}(\sigma)\,V^T`
    as :math:`V\,\mathrm{diag}\big(\sigma / (\sigma^2 + \lambda^2)\big)\,U^T`, the same matrix. Written
    as :math:`(\sigma/h)/h` with :math:`h = \sqrt{\sigma^2 + \lambda^2}` (``np.hypot``), it stays
    finite where the formula as written fails: λ² below rounding beside :math:`AA^T` (a singular A
    then has a singular :math:`AA^T + \lambda^2 I`), or λ² overflowing (λ > 1e154). (Finite, not
    small: a λ below the rounding noise of a zero singular value, about 1e-16 σ_max, inverts that
    noise almost as 1/σ.)"""
    U, S, Vt = np.linalg.svd(A, full_matrices=False)
    h = np.hypot(S, lam)
    return Vt.mT @ ((S / h / h)[..., :, None] * U.mT)


def inverse(A):
    r"""The plain inverse :math:`A^{-1}` of a square, non-singular matrix (the full-pose Jacobian).

    Examples
    --------
    >>> inverse([[2.0, 0.0], [0.0, 4.0]])
    array([[0.5 , 0.  ],
           [0.  , 0.25]])
    """
    A = as_matrices(A, "A")
    m, n = A.shape[-2:]
    if m != n:
        raise ValueError(f"inverse needs a square matrix, A is {m}×{n}: use "
                         + ("right" if m < n else "left") + " (or svd)")
    if np.any(_rank_deficient(A, n)):
        raise ValueError(f"inverse: A ({m}×{n}) is singular — use svd or damped")
    return np.linalg.inv(A)


def pseudo_inverse(A, method="right", damping=0.1):
    r"""The solvers' entry: :math:`A^+` by `method` for a stack of matrices, some of which may have none.

    A must be finite, of shape (..., m, n), and square for ``"inv"``, `method` one of the four and
    `damping` > 0 for ``"damped"`` (ValueError otherwise); nothing else raises: where the chosen
    inverse does not exist the result is NaN. It counts as not existing where
    :math:`\lvert\det AA^T\rvert \le \varepsilon^2 (\operatorname{tr} AA^T)^m` for ``"right"``
    (dependent rows; where rounding could have made up so small a determinant, it is taken from the
    singular values of A, as :math:`\prod \sigma_i^2`), and where
    :math:`\lvert\det A\rvert \le \varepsilon \lVert A \rVert_F^{n}`
    for ``"inv"`` (a singular square A), ε = :data:`RANK_TOL`; ``"svd"`` and ``"damped"`` always
    exist. For m = 2 these determinant tests match the rank test of :func:`right` and
    :func:`inverse` (σ_min ≤ ε σ_max, up to a factor below 2); for larger m they also flag some
    non-singular but badly conditioned matrices.

    Parameters
    ----------
    A : ndarray, shape (..., m, n)
    method : {"right", "svd", "damped", "inv"}
        :func:`right`, :func:`svd`, :func:`damped` or :func:`inverse`.
    damping : float
        λ for ``"damped"``.

    Returns
    -------
    A_pinv : ndarray, shape (..., n, m)

    Examples
    --------
    >>> pseudo_inverse(np.array([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0]]))
    array([[nan, nan],
           [nan, nan],
           [nan, nan]])
    """
    A, method = as_matrices(A, "A"), choice(method, "method", METHODS)
    if method == "inv" and A.shape[-2] != A.shape[-1]:
        m, n = A.shape[-2:]
        right = "'right', " if m < n else ""                   # a tall A has no right inverse
        raise ValueError(f"method 'inv' needs a square matrix, A is {m}×{n}: use {right}'svd' or 'damped'")
    if method == "svd":
        return _svd(A).pinv
    if method == "damped":
        return _damped(A, positive(damping, "damping"))
    if method == "right":
        return _right_or_nan(A)
    smallest = RANK_TOL * np.linalg.norm(A, axis=(-2, -1)) ** A.shape[-1]
    return _inverse_or_nan(A, np.abs(np.linalg.det(A)) > smallest)


def _right_or_nan(A):
    """:math:`A^T(AA^T)^{-1}` for a stack; NaN where det AAᵀ fails the test of :func:`pseudo_inverse`.

    AAᵀ rounded has its determinant off by about 1e-16 (tr AAᵀ)ᵐ, which can hide a rank loss: where
    det AAᵀ is below 1e-12 (tr AAᵀ)ᵐ, it is taken from the singular values of A instead (∏ σᵢ²).
    """
    G = A @ A.mT
    scale = G.trace(axis1=-2, axis2=-1) ** G.shape[-1]
    det = np.linalg.det(G)
    unsure = np.abs(det) <= 1e-12 * scale
    if unsure.any():
        s2 = np.linalg.svd(A, compute_uv=False) ** 2                        # the min(m, n) values σ²
        det = np.where(unsure, np.prod(s2, axis=-1) if A.shape[-2] <= A.shape[-1] else 0.0, det)
    return A.mT @ _inverse_or_nan(G, np.abs(det) > RANK_TOL**2 * scale)


def _inverse_or_nan(M, invertible):
    """M⁻¹ for a stack of square matrices; NaN where `invertible`, a mask over the stack, is False."""
    if invertible.all():
        return np.linalg.inv(M)
    singular = ~invertible[..., None, None]
    return np.where(singular, np.nan, np.linalg.inv(np.where(singular, np.eye(M.shape[-1]), M)))
