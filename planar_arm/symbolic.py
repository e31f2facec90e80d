r"""The sheet's derivations done by sympy: the products and derivatives it works out by hand.

One function per formula, in the sheet's order:

* :func:`rot`, :func:`trans`, :func:`chain`, :func:`chain_product` — the factors
  :math:`R(\alpha_1)\,T(l_1)\,R(\alpha_2)\,T(l_2)` and their product;
* :func:`K`, :func:`pose_K` — forward kinematics, simplified with the angle-sum identities
  to :math:`(l_2\cos(\alpha_1+\alpha_2) + l_1\cos\alpha_1,\; l_2\sin(\alpha_1+\alpha_2) + l_1\sin\alpha_1)`;
* :func:`J`, :func:`J_minor`, :func:`pose_J`, :func:`pose_J_det` — the Jacobian :math:`DK`,
  the 2×2 minor that proves rank 2, and the square pose Jacobian with :math:`\det = l_1\cos\alpha_2`;
* :func:`right_pinv` — :math:`J^T(JJ^T)^{-1}` as a function of q ("works always, but heavy"),
  with its size before and after simplification;
* :func:`E`, :func:`grad_E`, :func:`grad_E_chain_rule` — the error function, its gradient by
  direct differentiation, and the chain-rule form :math:`-J^T(t - K)`.

:func:`numeric` turns any of these into a batched numpy function of ``q`` (radians), so
the tests and notebooks can compare the derivations with the package's numbers.

Every expression uses the joint symbols :data:`A1`, :data:`A2`, :data:`L2` and, by
default, the sheet's :math:`l_1 = 10`; pass ``l1=L1_SYMBOL`` for the general arm.
sympy is imported here and nowhere else in the package.

Examples
--------
>>> K()
Matrix([
[l_2*cos(alpha_1 + alpha_2) + 10*cos(alpha_1)],
[l_2*sin(alpha_1 + alpha_2) + 10*sin(alpha_1)]])
>>> pose_J_det()
10*cos(alpha_2)
"""

from functools import lru_cache, wraps
from inspect import signature
from itertools import permutations
from typing import NamedTuple

import numpy as np
import sympy as sp

from . import arm, sheet
from ._validate import as_vector, as_vectors, choice

__all__ = ["A1", "A2", "L2", "Q", "L1", "L1_SYMBOL", "TX", "TY", "rot", "trans", "chain",
           "chain_product", "K", "pose_K", "J", "J_minor", "pose_J", "pose_J_det",
           "RightPinv", "right_pinv", "E", "grad_E", "grad_E_chain_rule", "size",
           "trig_simplify", "numeric", "position", "pose", "jacobian", "pose_jacobian",
           "pinv_right", "error_function", "gradient"]

#: The joint symbols α1, α2, l2 (real).
A1, A2, L2 = sp.symbols("alpha_1 alpha_2 l_2", real=True)
#: The joint vector q = (α1, α2, l2) as a column.
Q = sp.ImmutableMatrix([A1, A2, L2])
#: The sheet's fixed link length, :data:`planar_arm.arm.L1` as an exact number.
L1 = sp.nsimplify(arm.L1)
#: l1 as a symbol, for the general arm.
L1_SYMBOL = sp.Symbol("l_1", positive=True)
#: Target symbols, for E(t) with a general target.
TX, TY = sp.symbols("t_x t_y", real=True)
#: The sheet's target (5, 10), :data:`planar_arm.sheet.TARGET` as exact numbers.
TARGET = tuple(sp.nsimplify(v) for v in sheet.TARGET)


# ---- checking what comes in ---------------------------------------------------------

def _expr(x, name):
    """`x` as a sympy expression (a number, a symbol or a formula in them); ValueError naming
    `name` otherwise (None, a list, a string: make symbols with ``sp.Symbol``)."""
    try:
        e = sp.sympify(x, strict=True)
    except (sp.SympifyError, TypeError):
        e = None
    if not isinstance(e, sp.Expr):
        raise ValueError(f"{name} must be a number or a sympy expression, got {x!r}")
    return e


def _length(x, name):
    """A length: a symbol (or formula), or a finite number > 0."""
    e = _expr(x, name)
    if e.is_number and not (e.is_finite and e.is_positive):
        raise ValueError(f"{name} must be a length > 0 or a symbol, got {x!r}")
    return e


def _matrix_or_expr(x, name):
    """`x` as a sympy Matrix (kept) or expression (:func:`_expr`)."""
    return sp.ImmutableMatrix(x) if isinstance(x, sp.MatrixBase) else _expr(x, name)


def _cached(derivation):
    """`derivation`, worked out once per arguments (``lru_cache``). A list or an array, such as
    a target ``[5, 10]``, is read as a tuple; any other argument that cannot be a cache key is
    refused with a ValueError naming it."""
    cached = lru_cache(maxsize=None)(derivation)
    names = list(signature(derivation).parameters)

    @wraps(derivation)
    def call(*args, **kwargs):
        args = [_key(value, name) for value, name in zip(args, names)]
        return cached(*args, **{name: _key(value, name) for name, value in kwargs.items()})
    return call


def _key(value, name):
    """`value` as a cache key: a list or an array as a tuple; ValueError if it has none."""
    key = value.tolist() if isinstance(value, np.ndarray) else value
    key = tuple(key) if isinstance(key, list) else key
    try:
        hash(key)
    except TypeError:
        raise ValueError(f"{name} must be a number, a symbol or a tuple of them, got {value!r}") from None
    return key


# ---- simplification -----------------------------------------------------------------

def size(expr):
    """How heavy an expression is: sympy's operation count (``count_ops``)."""
    return int(sp.count_ops(_matrix_or_expr(expr, "expr")))


def trig_simplify(expr):
    r"""Simplify a polynomial in sines and cosines of the joint angles.

    trigsimp alone is slow and erratic on the large expressions of :math:`J^T(JJ^T)^{-1}`.
    Here every :math:`\sin\alpha_i, \cos\alpha_i` becomes a symbol :math:`s_i, c_i`, the
    polynomial is reduced modulo :math:`c_i^2 + s_i^2 - 1` (a Gröbner normal form, which is
    unique), factored, turned back into sines and cosines and tidied with the angle-sum
    identities by trigsimp.

    Examples
    --------
    >>> trig_simplify(sp.sin(A1)**2 * L2 + sp.cos(A1)**2 * L2)
    l_2
    """
    if isinstance(expr, sp.MatrixBase):
        return sp.ImmutableMatrix(expr.applyfunc(trig_simplify))
    expr = _expr(expr, "expr")
    angles = sorted(expr.free_symbols & {A1, A2}, key=str)
    if not angles:
        return sp.factor(sp.simplify(expr))
    c = {a: sp.Dummy(f"c_{a}") for a in angles}
    s = {a: sp.Dummy(f"s_{a}") for a in angles}
    unit_circles = [c[a] ** 2 + s[a] ** 2 - 1 for a in angles]
    back = {c[a]: sp.cos(a) for a in angles} | {s[a]: sp.sin(a) for a in angles}
    result = []
    for part in sp.fraction(sp.together(expr)):        # numerator, then denominator
        p = sp.expand(sp.expand_trig(part))
        p = p.subs({sp.cos(a): c[a] for a in angles}).subs({sp.sin(a): s[a] for a in angles})
        gens = [s[a] for a in angles] + [c[a] for a in angles] + sorted(p.free_symbols - set(back), key=str)
        _, p = sp.reduced(p, unit_circles, *gens, order="lex")
        result.append(sp.trigsimp(sp.factor(p).subs(back)))
    return result[0] / result[1]


# ---- Problem 1: forward kinematics ---------------------------------------------------

def rot(a):
    r"""The sheet's :math:`R(a)`: rotation by `a` in homogeneous coordinates (3×3).

    Examples
    --------
    >>> rot(A1)
    Matrix([
    [cos(alpha_1), -sin(alpha_1), 0],
    [sin(alpha_1),  cos(alpha_1), 0],
    [           0,             0, 1]])
    """
    a = _expr(a, "a")
    c, s = sp.cos(a), sp.sin(a)
    return sp.ImmutableMatrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def trans(l):
    r"""The sheet's :math:`T(l)`: translation by `l` along the current x axis (3×3).

    Examples
    --------
    >>> trans(L2)
    Matrix([
    [1, 0, l_2],
    [0, 1,   0],
    [0, 0,   1]])
    """
    return sp.ImmutableMatrix([[1, 0, _expr(l, "l")], [0, 1, 0], [0, 0, 1]])


def chain(l1=L1):
    r"""The four factors :math:`R(\alpha_1), T(l_1), R(\alpha_2), T(l_2)`, base first."""
    return (rot(A1), trans(_length(l1, "l1")), rot(A2), trans(L2))


@_cached
def chain_product(l1=L1, simplify=True):
    r"""The end-effector frame :math:`R(\alpha_1)T(l_1)R(\alpha_2)T(l_2)` (3×3).

    Parameters
    ----------
    l1 : sympy expression, default 10
    simplify : bool
        True: with the angle-sum identities applied (:math:`\cos(\alpha_1+\alpha_2)`, …).
        False: multiplied out term by term, as the sheet writes it.

    Examples
    --------
    >>> chain_product()[:2, 2]
    Matrix([
    [l_2*cos(alpha_1 + alpha_2) + 10*cos(alpha_1)],
    [l_2*sin(alpha_1 + alpha_2) + 10*sin(alpha_1)]])
    """
    if simplify not in (True, False):            # (the string "False" would be true)
        raise ValueError(f"simplify must be True or False, got {simplify!r}")
    product = sp.ImmutableMatrix(sp.Mul(*chain(l1)).applyfunc(sp.expand))
    return sp.ImmutableMatrix(product.applyfunc(sp.trigsimp)) if simplify else product


@_cached
def K(l1=L1, simplify=True):
    r"""Forward kinematics :math:`K(q) = (x_e, y_e)` as a 2×1 column.

    The frame product applied to the origin :math:`(0, 0, 1)^T`, its first two entries.
    With ``simplify=False`` it is the sheet's multiplied-out form
    :math:`c\alpha_1 c\alpha_2 l_2 - s\alpha_1 s\alpha_2 l_2 + 10\,c\alpha_1, \dots`

    Examples
    --------
    >>> K(simplify=False)[0]
    -l_2*sin(alpha_1)*sin(alpha_2) + l_2*cos(alpha_1)*cos(alpha_2) + 10*cos(alpha_1)
    >>> K(l1=L1_SYMBOL)[1]
    l_1*sin(alpha_1) + l_2*sin(alpha_1 + alpha_2)
    """
    origin = sp.ImmutableMatrix([0, 0, 1])
    return sp.ImmutableMatrix((chain_product(l1, simplify) @ origin)[:2, :])


@_cached
def pose_K(l1=L1):
    r"""Pose forward kinematics :math:`(x_e, y_e, \theta_e)`, :math:`\theta_e = \alpha_1 + \alpha_2` (3×1).

    The heading is read off the frame's rotation block, :math:`\operatorname{atan2}(F_{10}, F_{00})`;
    the prismatic joint does not turn the end-effector.

    Examples
    --------
    >>> pose_K()[2]
    alpha_1 + alpha_2
    """
    F = chain_product(l1)
    c, s = F[0, 0], F[1, 0]
    if isinstance(c, sp.cos) and isinstance(s, sp.sin) and c.args == s.args:
        theta = c.args[0]          # the rotation block is R(α1 + α2)
    else:
        theta = sp.atan2(s, c)
    return sp.ImmutableMatrix([*K(l1), theta])


# ---- Problem 2: the Jacobian -------------------------------------------------------------

@_cached
def J(l1=L1):
    r"""The Jacobian :math:`J = DK = \partial K / \partial q` (2×3), simplified.

    Examples
    --------
    >>> J()
    Matrix([
    [-l_2*sin(alpha_1 + alpha_2) - 10*sin(alpha_1), -l_2*sin(alpha_1 + alpha_2), cos(alpha_1 + alpha_2)],
    [ l_2*cos(alpha_1 + alpha_2) + 10*cos(alpha_1),  l_2*cos(alpha_1 + alpha_2), sin(alpha_1 + alpha_2)]])
    """
    return sp.ImmutableMatrix(K(l1).jacobian(Q).applyfunc(sp.trigsimp))


def J_minor(columns=(1, 2), l1=L1):
    r"""The 2×2 minor of J made of two of its columns, counted from 0 (default (1, 2): the α2 and
    l2 columns).

    The α2 and l2 columns give :math:`-l_2`, never zero for :math:`l_2 \in [5, 10]`: J always has rank 2.

    Examples
    --------
    >>> J_minor()
    -l_2
    >>> J_minor((0, 2))
    -l_2 - 10*cos(alpha_2)
    """
    pair = choice(tuple(columns) if isinstance(columns, (list, tuple)) else columns, "columns",
                  tuple(permutations(range(3), 2)))
    return trig_simplify(J(_length(l1, "l1"))[:, [int(c) for c in pair]].det())


@_cached
def pose_J(l1=L1):
    r"""The pose Jacobian :math:`\partial(x_e, y_e, \theta_e)/\partial q`, square (3×3).

    Examples
    --------
    >>> pose_J()[2, :]
    Matrix([[1, 1, 0]])
    """
    return sp.ImmutableMatrix(pose_K(l1).jacobian(Q).applyfunc(sp.trigsimp))


def pose_J_det(l1=L1):
    r"""det of the pose Jacobian, :math:`l_1\cos\alpha_2`: singular at :math:`\alpha_2 = \pm 90°`.

    Examples
    --------
    >>> pose_J_det(L1_SYMBOL)
    l_1*cos(alpha_2)
    """
    return trig_simplify(pose_J(_length(l1, "l1")).det())


# ---- Problem 2: the pseudo-inverse as a function of q ----------------------------------

class RightPinv(NamedTuple):
    r"""The right pseudo-inverse :math:`J^T(JJ^T)^{-1}` as a formula.

    Attributes
    ----------
    matrix : sympy Matrix, shape (n, m)
        The simplified :math:`J^+(q)`.
    gram_det : sympy expression
        :math:`\det(JJ^T)`, the common denominator (zero exactly where J loses rank).
    ops_raw : int
        Operation count of :math:`J^T \operatorname{adj}(JJ^T) / \det(JJ^T)` before simplifying.
    ops : int
        Operation count after simplifying.
    """

    matrix: sp.ImmutableMatrix
    gram_det: sp.Expr
    ops_raw: int
    ops: int


@lru_cache(maxsize=None)
def _right_pinv(jacobian):
    G = jacobian @ jacobian.T
    det = G.det(method="berkowitz")
    numerator = jacobian.T @ G.adjugate()
    det_s = trig_simplify(det)
    matrix = trig_simplify(numerator) / det_s
    return RightPinv(matrix, det_s, size(numerator / det), size(matrix))


def right_pinv(jacobian=None):
    r"""The right pseudo-inverse :math:`J^+ = J^T(JJ^T)^{-1}` of a symbolic J, simplified.

    It "works always" — one formula for every q where the rows of J are independent —
    "but is heavy": even simplified it is a few hundred operations, against a handful
    for evaluating J at numbers and running an SVD.

    Parameters
    ----------
    jacobian : sympy Matrix, shape (m, n), optional
        Default :func:`J`, the sheet's 2×3 Jacobian.

    Returns
    -------
    RightPinv

    Examples
    --------
    >>> r = right_pinv()
    >>> r.matrix.shape, r.ops < r.ops_raw
    ((3, 2), True)
    >>> numeric(r.matrix)([np.pi / 2, 0, 8]).round(6) + 0.0
    array([[-0.046392,  0.      ],
           [-0.020619,  0.      ],
           [ 0.      ,  1.      ]])
    """
    if not (jacobian is None or isinstance(jacobian, sp.MatrixBase) and jacobian.rows < jacobian.cols):
        raise ValueError(f"jacobian must be a wide sympy Matrix (fewer rows than columns), got {jacobian!r}")
    return _right_pinv(sp.ImmutableMatrix(J() if jacobian is None else jacobian))


# ---- Problem 3b: the error function and its gradient --------------------------------

def _target(t):
    """The target as a column: the symbols (t_x, t_y) for None, else exact numbers."""
    if t is None:
        return sp.ImmutableMatrix([TX, TY])
    if np.shape(t) != (2,):
        raise ValueError(f"t must be a position (x, y), or None for the symbols (t_x, t_y), got {t!r}")
    return sp.ImmutableMatrix([sp.nsimplify(_expr(v, "t")) for v in t])


@_cached
def E(t=TARGET, l1=L1):
    r"""The IK error function :math:`E(q) = \tfrac12 \lVert t - K(q) \rVert^2 = \tfrac12 (t-K)^T(t-K)`.

    Parameters
    ----------
    t : pair of numbers or symbols, default the sheet's (5, 10); None for symbols (t_x, t_y)

    Examples
    --------
    >>> numeric(E())([np.pi / 2, 0, 8]).round(9)
    np.float64(44.5)
    """
    e = _target(t) - K(l1)
    return sp.Rational(1, 2) * (e.T @ e)[0, 0]


@_cached
def grad_E(t=TARGET, l1=L1):
    r"""The gradient
    :math:`\nabla E = (\partial E/\partial\alpha_1, \partial E/\partial\alpha_2, \partial E/\partial l_2)^T`,
    by differentiating :func:`E` directly (3×1).

    Examples
    --------
    >>> numeric(grad_E())([np.pi / 2, 0, 8]).round(9) + 0.0
    array([90., 40.,  8.])
    """
    return sp.ImmutableMatrix([trig_simplify(sp.diff(E(t, l1), x)) for x in Q])


@_cached
def grad_E_chain_rule(t=TARGET, l1=L1):
    r"""The chain-rule form :math:`\nabla E = -J^T\,(t - K)` (3×1), unsimplified.

    With :math:`f(x) = \tfrac12\lVert x\rVert^2` (so :math:`Df = x^T`) and :math:`g = t - K`
    (so :math:`Dg = -J`): :math:`DE = (t-K)^T(-J)`, and the gradient is its transpose.
    """
    return sp.ImmutableMatrix(-J(l1).T @ (_target(t) - K(l1)))


# ---- numbers ----------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _lambdified(expr):
    free = expr.free_symbols - {A1, A2, L2}
    if free:
        raise ValueError(f"numeric() needs an expression in α1, α2, l2 only; "
                         f"it also has {sorted(map(str, free))}")
    unreal = [name for name, atom in [("zoo (complex infinity, as from 1/0)", sp.zoo), ("I", sp.I)]
              if expr.has(atom)]
    if unreal:
        raise ValueError(f"numeric() needs a real, finite expression; it has {' and '.join(unreal)}")
    if isinstance(expr, sp.MatrixBase):
        shape, entries = (expr.shape if expr.shape[1] != 1 else (expr.shape[0],)), list(expr)
    else:
        shape, entries = (), [expr]
    return shape, [sp.lambdify((A1, A2, L2), e, "numpy") for e in entries]


def numeric(expr):
    r"""A batched numpy function of q for a symbolic expression in α1, α2, l2.

    Parameters
    ----------
    expr : sympy expression or Matrix
        A column vector (k×1) becomes shape (k,), a matrix keeps its shape.

    Returns
    -------
    f : callable
        ``f(q)`` with ``q`` of shape (..., 3) in radians returns shape (..., *shape).

    Examples
    --------
    >>> numeric(K())([[np.pi / 2, 0, 8], [0, 0, 5]]).round(9) + 0.0
    array([[ 0., 18.],
           [15.,  0.]])
    """
    shape, entries = _lambdified(_matrix_or_expr(expr, "expr"))

    def f(q):
        q = as_vectors(q, "q", 3)
        a1, a2, l2 = np.moveaxis(q, -1, 0)
        values = [np.broadcast_to(np.asarray(g(a1, a2, l2), dtype=float), a1.shape) for g in entries]
        return np.stack(values, axis=-1).reshape(q.shape[:-1] + shape) if shape else values[0]

    return f


def position(q):
    """K(q) from the symbolic derivation, shape (..., 2)."""
    return numeric(K())(q)


def pose(q):
    """The pose (x, y, θ) from the symbolic derivation, shape (..., 3)."""
    return numeric(pose_K())(q)


def jacobian(q):
    """J(q) from the symbolic derivation, shape (..., 2, 3)."""
    return numeric(J())(q)


def pose_jacobian(q):
    """The pose Jacobian from the symbolic derivation, shape (..., 3, 3)."""
    return numeric(pose_J())(q)


def pinv_right(q):
    """J⁺(q) from the symbolic formula :func:`right_pinv`, shape (..., 3, 2)."""
    return numeric(right_pinv().matrix)(q)


def error_function(q, t=sheet.TARGET):
    """E(q) from the symbolic derivation, shape (...)."""
    return numeric(E(as_vector(t, "t", 2)))(q)


def gradient(q, t=sheet.TARGET):
    """∇E(q) from the symbolic derivation, shape (..., 3)."""
    return numeric(grad_E(as_vector(t, "t", 2)))(q)
