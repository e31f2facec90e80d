r"""The problem sheet PS05 as data: its givens, and every number its worked solution prints.

Each printed number is kept exactly as the sheet writes it, next to a function that
computes it with this package. Where the sheet's hand arithmetic slipped, the entry
says so and why; :func:`compare` lines the two up for the notebooks and the tests.
Angles are in degrees where the sheet uses degrees; the steps Δq it prints in radians
stay radians (each entry's ``what`` says which).
"""

from dataclasses import dataclass

import numpy as np

from . import ik, pinv
from ._validate import choice, texts
from .arm import PS05_ARM

__all__ = ["ARM", "Q0_DEG", "TARGET", "ALPHA_NEWTON", "ALPHA_GRADIENT", "q0",
           "Printed", "PRINTED", "FORMULA_SLIPS", "computed", "compare", "slips", "as_printed"]

#: The arm of the sheet: R(α1) T(10) R(α2) T(l2), l2 ∈ [5, 10].
ARM = PS05_ARM
#: The start (α1, α2, l2) = (90°, 0°, 8).
Q0_DEG = (90.0, 0.0, 8.0)
#: The goal position p_e(n_g) = (5, 10).
TARGET = (5.0, 10.0)
#: The step size of the sheet's Newton example.
ALPHA_NEWTON = 0.1
#: The step size of the sheet's gradient-descent example.
ALPHA_GRADIENT = 0.01


def q0():
    """The sheet's start in radians, shape (3,)."""
    return ARM.from_degrees(Q0_DEG)


@dataclass(frozen=True)
class Printed:
    """One number (or matrix) as the worked solution prints it.

    Attributes
    ----------
    name : str
        Key, e.g. ``"J_pinv_right"``.
    what : str
        What it is, in words.
    value : ndarray
        As printed (angles in the sheet's units, see the module's note).
    decimals : int
        How many decimals the sheet shows; agreement is judged at that precision (0: an exact
        integer).
    slip : str or None
        Why the printed value is wrong, where it is.
    """

    name: str
    what: str
    value: np.ndarray
    decimals: int
    slip: str | None = None


def _p(name, what, value, decimals, slip=None):
    return Printed(name, what, np.array(value, dtype=float), decimals, slip)


_ENTRIES = [
    _p("K_q0", "K(q0), the end-effector at the start", [0, 18], 0),
    _p("J_q0", "J(q0), the Jacobian at the start", [[-18, -8, 0], [0, 0, 1]], 0),
    _p("JJt_q0", "J Jᵀ at the start, the Gram matrix the right pseudo-inverse inverts",
       [[388, 0], [0, 1]], 0),
    _p("J_pinv_right", "J⁺(q0) by the right formula Jᵀ(JJᵀ)⁻¹", [[-0.04644, 0], [-0.02064, 0], [0, 1]], 5,
       "−18/388 = −0.046392 and −8/388 = −0.020619; the sheet's −0.04644 and −0.02064 are 18 and 8 "
       "times 1/388 rounded to 0.00258 first (it is 0.0025773), a rounding too early to keep five "
       "decimals (the SVD route on the same page gets −0.04640 and −0.02061, off only in the "
       "fifth decimal, from V rounded to three)"),
    _p("S_q0", "the singular values σ1, σ2 of J(q0) (the diagonal of W)", [19.698, 1], 3),
    _p("U_q0", "U of the SVD of J(q0), compared up to sign", [[1, 0], [0, 1]], 0),
    _p("Vt_q0", "Vᵀ of the SVD of J(q0), compared up to sign", [[-0.914, -0.406, 0], [0, 0, 1], [0, 0, 0]], 3,
       "Vᵀ must be orthogonal, so its third row cannot be zero: it is the unit null-space "
       "direction ±(−0.406, 0.914, 0). J⁺ = V W⁺ Uᵀ is unchanged because that row meets the "
       "zero third row of W⁺"),
    _p("W_pinv_q0", "W⁺, the singular values inverted and transposed", [[0.05077, 0], [0, 1], [0, 0]], 5),
    _p("J_pinv_svd", "J⁺(q0) by the SVD, V W⁺ Uᵀ", [[-0.04640, 0], [-0.02061, 0], [0, 1]], 5),
    _p("e_q0", "the error t − K(q0)", [5, -8], 0),
    _p("newton_dq0", "Newton's Δq at q0 = J⁺(q0)(t − K(q0)) (radians, radians, length)",
       [-0.23220, -0.10320, 8], 5,
       "J⁺ e = (−18·5/388, −8·5/388, 1·(−8)) = (−0.231959, −0.103093, −8): the first two "
       "carry the J⁺ slip, and the third lost its sign (l2 must shrink, e_y = −8)"),
    _p("newton_dq0_deg", "Newton's Δq at q0 with the angles in degrees", [-13.30, -5.91, 8], 2,
       "from the slipped Δq: −13.30° should be −13.29° (−0.231959 rad), and l2 changes by −8, not "
       "+8; −5.91° rounds right (−5.907°)"),
    _p("newton_q1", "Newton's q(1) = q0 + 0.1 Δq (degrees, degrees, length)", [88.670, 359.319, 8.8], 3,
       "0° − 0.591° is −0.591° ≡ 359.409°, not 359.319° (an arithmetic slip), and l2 "
       "becomes 8 − 0.8 = 7.2, not 8.8 (the sign slip of Δq); its 88.670° carries the J⁺ slip (88.671°)"),
    _p("gradient_Jt_q0", "Jᵀ(q0), which the gradient step multiplies e by", [[-18, 0], [-8, 0], [0, 1]], 0),
    _p("gradient_alpha_step_q0", "α Jᵀ e with α = 0.01 (radians, radians, length)", [-0.9, -0.4, -0.08], 2),
    _p("gradient_alpha_step_q0_deg", "the same step with the angles in degrees", [-51.57, -22.92, -0.08], 2),
    _p("gradient_q1", "gradient descent's q(1) with α = 0.01 (degrees, degrees, length)",
       [38.43, 337.08, 7.92], 2),
]

#: Every printed number, by name.
PRINTED = {p.name: p for p in _ENTRIES}

#: Slips in the sheet's formulas (not numbers), in words.
FORMULA_SLIPS = {
    "gradient_transpose": "The sheet ends the chain rule with ∇E = −J(q)ᵀ·(t − K(q))ᵀ. With e = t − K(q) a "
                          "column vector the gradient is −J(q)ᵀ e: the second transpose would make it a "
                          "3×2 times 1×2 product, which is not defined.",
    "norm_as_outer_product": "The sheet writes |x|² = x xᵀ, and so defines E(q) = ½[t − K(q)][t − K(q)]ᵀ. "
                             "For a column vector that is the 2×2 outer product; the squared norm is xᵀx, "
                             "and E(q) = ½ eᵀe (the sheet's x is a row vector there, then a column in "
                             "D(xᵀx) = 2xᵀ).",
    "pinv_bracket": "In the concrete right pseudo-inverse the sheet writes Jᵀ · J · (Jᵀ)⁻¹; the bracket "
                    "belongs around the product: Jᵀ (J Jᵀ)⁻¹. Its next line (388 and 1) computes the "
                    "right thing.",
    "m_greater_n": "'m > n ⇒ linearly independent columns' is a condition, not a consequence: a tall "
                   "matrix can have dependent columns, as a wide one can have dependent rows (its "
                   "'m < n ⇒ linearly independent rows'). The left formula needs rank n, the right one "
                   "rank m.",
}


def computed():
    """Every quantity of :data:`PRINTED`, computed with the package (degrees where the sheet uses them).

    Returns
    -------
    dict of str to ndarray
    """
    q = q0()
    J = ARM.jacobian(q)
    e = ik.error(TARGET, ARM.position(q))
    s = pinv.svd(J)
    dq = ik.newton_step(J, e)
    g = ik.gradient_step(J, e)
    return {
        "K_q0": ARM.position(q),
        "J_q0": J,
        "JJt_q0": J @ J.T,
        "J_pinv_right": pinv.right(J),
        "S_q0": s.S,
        "U_q0": s.U,
        "Vt_q0": s.Vt,
        "W_pinv_q0": np.linalg.pinv(s.W),
        "J_pinv_svd": s.pinv,
        "e_q0": e,
        "newton_dq0": dq,
        "newton_dq0_deg": ARM.to_degrees(dq),
        "newton_q1": ARM.to_degrees(q + ALPHA_NEWTON * dq) % [360, 360, np.inf],
        "gradient_Jt_q0": J.T,
        "gradient_alpha_step_q0": ALPHA_GRADIENT * g,
        "gradient_alpha_step_q0_deg": ARM.to_degrees(ALPHA_GRADIENT * g),
        "gradient_q1": ARM.to_degrees(q + ALPHA_GRADIENT * g) % [360, 360, np.inf],
    }


def _agrees(printed, value):
    """Whether `value` is what the sheet prints: its integers exactly, its decimals to 1.5 units
    of the last digit shown (the sheet rounds along the way: −0.04640 for −0.046392)."""
    atol = 1e-9 if printed.decimals == 0 else 1.5 * 10.0**-printed.decimals
    # SVD factors are unique only up to the signs of singular-vector pairs; compare what is unique.
    unique = np.abs if printed.name in ("U_q0", "Vt_q0") else np.asarray
    return bool(np.allclose(unique(printed.value), unique(value), atol=atol, rtol=0))


def compare(names=None):
    """The sheet's numbers beside the computed ones.

    Parameters
    ----------
    names : sequence of str, optional
        Keys of :data:`PRINTED`; default all.

    Returns
    -------
    list of dict
        ``name, what, printed, computed, agrees, slip`` per entry. ``agrees`` allows 1.5
        units of the last digit the sheet prints (it rounds along the way); ``slip`` is the
        explanation where the sheet is wrong.
    """
    values = computed()
    rows = []
    for name in PRINTED if names is None else texts(names, "names"):
        p = PRINTED[choice(name, "names entry", tuple(PRINTED))]
        rows.append({"name": name, "what": p.what, "printed": p.value, "computed": values[name],
                     "agrees": _agrees(p, values[name]), "slip": p.slip})
    return rows


def slips():
    """The names of the printed numbers that are slips."""
    return [p.name for p in _ENTRIES if p.slip]


def as_printed():
    """Whether the givens are still the worked solution's: every printed number without a slip
    agrees with the package's (an edit of the arm, the target or the start changes some)."""
    return all(row["agrees"] for row in compare() if row["slip"] is None)
