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
inverse    :math:`A^{-1}`                         square and non-singular
=========  =====================================  ==========================================

All functions take stacks of matrices, shape (..., m, n).
"""

from typing import NamedTuple

import numpy as np

from ._columns import ARRAYS, dot
from ._validate import as_matrices, non_negative, positive

__all__ = ["left", "right", "svd", "damped", "inverse", "SVD", "RANK_TOL"]

#: Relative size below which a singular value counts as zero (rank tests and the SVD cut-off).
RANK_TOL = 1e-10
_TINY = np.finfo(float).tiny   # the smallest normal float: the floor of the cut-offs, so a zero matrix has rank 0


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
    At = np.swapaxes(A, -1, -2)
    return np.linalg.solve(At @ A, At)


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
    return _right_unchecked(A)


def _right_unchecked(A, lam2=0.0):
    r""":math:`A^T(AA^T + \lambda^2 I)^{-1}` without the rank test; ``lam2`` = λ² (0 for the right formula).

    For two rows, the adjugate route of :func:`_right_columns` applied to the unit vectors.
    """
    m, n = A.shape[-2:]
    if m == 2:
        rows = np.moveaxis(A.reshape(-1, 2, n), 0, -1)                     # (2, n, B): rows of columns
        columns = [_right_columns(rows, unit, lam2)[0] for unit in ((1.0, 0.0), (0.0, 1.0))]
        return np.moveaxis(np.array(columns), -1, 0).swapaxes(-1, -2).reshape(A.shape[:-2] + (n, 2))
    return np.swapaxes(np.linalg.solve(A @ np.swapaxes(A, -1, -2) + lam2 * np.eye(m), A), -1, -2)


def _right_columns(A, b, lam2=0.0, xp=ARRAYS):
    r"""Apply the right pseudo-inverse, :math:`x = A^T(AA^T + \lambda^2 I)^{-1} b`, to 2×n matrices.

    The solvers' column layout (:mod:`planar_arm._columns`): ``A`` is two rows of n
    columns, ``b`` two columns. The 2×2 Gram matrix is inverted by its adjugate.
    ``lam2`` = λ² gives damped least squares; 0 the right formula.

    Returns
    -------
    x : list of n columns
    det, trace : column
        Of :math:`AA^T + \lambda^2 I`: the caller's rank test.
    """
    r0, r1 = A
    g00, g01, g11 = dot(r0, r0), dot(r0, r1), dot(r1, r1)
    if lam2:
        g00, g11 = g00 + lam2, g11 + lam2
    det = g00 * g11 - g01 * g01
    # x = Aᵀ adj(G) b / det
    u0, u1 = g11 * b[0] - g01 * b[1], g00 * b[1] - g01 * b[0]
    return [xp.divide(a0 * u0 + a1 * u1, det) for a0, a1 in zip(r0, r1)], det, g00 + g11


def _inverse_columns(A, b, xp=ARRAYS):
    r"""Apply the inverse of a 3×3 matrix, :math:`x = A^{-1} b = \operatorname{adj}(A)\,b / \det A`
    (Cramer's rule), in the column layout of :func:`_right_columns`.

    Returns
    -------
    x : list of 3 columns
    det, frob : column
        det A and ‖A‖_F (the caller's rank test).
    """
    (a, b_, c), (d, e, f), (g, h, i) = A
    # cofactors C[r][s] of A; A⁻¹[s][r] = C[r][s] / det
    C = [[e * i - f * h, f * g - d * i, d * h - e * g],
         [c * h - b_ * i, a * i - c * g, b_ * g - a * h],
         [b_ * f - c * e, c * d - a * f, a * e - b_ * d]]
    det = a * C[0][0] + b_ * C[0][1] + c * C[0][2]
    x = [xp.divide(C[0][s] * b[0] + C[1][s] * b[1] + C[2][s] * b[2], det) for s in range(3)]
    entries = [v for row in A for v in row]
    return x, det, xp.sqrt(dot(entries, entries))


def _svd_columns(A, b, cutoff=RANK_TOL, xp=ARRAYS):
    r"""Apply the SVD pseudo-inverse :math:`x = A^+ b` (singular values ≤ cutoff·σ_max cut off) to 2×n matrices.

    The same column layout as :func:`_right_columns`, but stable for every rank: the
    rows are orthogonalised (:math:`A^T = QR`, the longer row first), σ_max and σ_min
    are those of the 2×2 factor R, and where σ_min is cut off x is the minimum-norm
    solution of the rank-one part. Equal to :func:`svd`'s ``pinv @ b`` to rounding,
    without a LAPACK call per matrix.

    Returns
    -------
    x : list of n columns
    """
    where, divide = xp.where, xp.divide
    n0, n1 = dot(A[0], A[0]), dot(A[1], A[1])
    swap = n1 > n0
    p = [where(swap, a1, a0) for a0, a1 in zip(*A)]                       # the longer row first
    o = [where(swap, a0, a1) for a0, a1 in zip(*A)]
    bp, bo = where(swap, b[1], b[0]), where(swap, b[0], b[1])
    r11 = xp.sqrt(xp.maximum(n0, n1))
    u = [divide(c, r11) for c in p]
    r12 = dot(u, o)
    v = [c - r12 * d for c, d in zip(o, u)]
    r22 = xp.sqrt(dot(v, v))
    # σ_max² + σ_min² = ‖R‖_F², σ_max·σ_min = |det R| = r11·r22
    frob = r11 * r11 + r12 * r12 + r22 * r22
    s_max = xp.sqrt(0.5 * (frob + xp.sqrt(xp.maximum(frob * frob - 4 * (r11 * r22) ** 2, 0.0))))
    full = r11 * r22 > cutoff * s_max * s_max                             # σ_min > cutoff·σ_max
    z0 = divide(bp, r11)
    z1 = divide(bo - r12 * z0, r22 * r22)
    z_one = divide(r11 * bp + r12 * bo, frob)                             # rank one: A ≈ (r11, r12)ᵀ uᵀ
    some = s_max > _TINY
    return [where(some, where(full, z0 * a + z1 * c, z_one * a), 0.0) for a, c in zip(u, v)]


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
        m, n = self.U.shape[-1], self.Vt.shape[-1]
        W = np.zeros(self.S.shape[:-1] + (m, n))
        k = self.S.shape[-1]
        W[..., np.arange(k), np.arange(k)] = self.S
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
    A = as_matrices(A, "A")
    cutoff = non_negative(cutoff, "cutoff")
    U, S, Vt = np.linalg.svd(A, full_matrices=True)
    keep = S > np.maximum(cutoff * S[..., :1], _TINY)
    S_inv = np.divide(1.0, S, out=np.zeros_like(S), where=keep)
    k = S.shape[-1]
    pinv = np.swapaxes(Vt[..., :k, :], -1, -2) @ (S_inv[..., :, None] * np.swapaxes(U[..., :, :k], -1, -2))
    return SVD(pinv, U, S, Vt, keep.sum(axis=-1))


def damped(A, damping=0.1):
    r"""Damped least squares :math:`A^T(AA^T + \lambda^2 I)^{-1}` (Levenberg–Marquardt step).

    Defined for every A when λ > 0. It trades a little accuracy for bounded steps
    near singular configurations: each singular value σ is inverted as
    :math:`\sigma / (\sigma^2 + \lambda^2)` instead of :math:`1/\sigma`.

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
    A = as_matrices(A, "A")
    lam = positive(damping, "damping")
    return _right_unchecked(A, lam**2)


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
