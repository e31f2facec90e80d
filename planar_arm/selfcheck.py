r"""Self-checks for students: hand in a number, get "right" or "not yet" and the reason why.

Each ``check_*`` function takes your answer (a list, a numpy array or a sympy Matrix of
numbers) and the configuration in the sheet's units — **angles in degrees**, then the
length l2 — and returns a :class:`CheckResult`. It never raises on a malformed answer:
a wrong shape, NaN or text is reported in the message.

Answers are judged at the precision you wrote them: ``-0.0464`` is right for
:math:`-18/388 = -0.046392\ldots` (4 decimals), ``-0.04644`` is not (5 decimals, and the
fifth is off). Every check asks for a minimum precision (e.g. 3 decimals for J).

When the answer is wrong the message names the slip where it recognises one —
degrees used as radians, a flipped sign, a transpose, a wrong shape, :math:`J^TJ` instead
of :math:`JJ^T`, a step added in radians to angles in degrees, the worked solution's own
slips — and otherwise says which entry is off and what it should be.

Examples
--------
>>> check_jacobian([[-18, -8, 0], [0, 0, 1]], (90, 0, 8)).ok
True
>>> r = check_jacobian([[-18, 0], [-8, 0], [0, 1]], (90, 0, 8))
>>> r.ok, r.slips
(False, ('transpose', 'shape'))
"""

import html
from dataclasses import dataclass, field

import numpy as np

from . import ik, pinv, sheet
from .arm import PS05_ARM

__all__ = ["CheckResult", "check_position", "check_jacobian", "check_pinv", "check_newton_step",
           "check_gradient", "check_gradient_step", "check_pose_jacobian"]

ARM = PS05_ARM
_JOINTS = ("α1", "α2", "l2")
_DEG = 180.0 / np.pi


def _radians_hint(q_deg):
    """The sentence for the slip 'degrees handed to np.cos', with the student's own numbers."""
    a = next((v for v in np.asarray(q_deg, float)[:2] if v != 0), 90.0)
    text = "(" + ", ".join(f"{v:g}" for v in np.asarray(q_deg, float)) + ")"
    return (f"degrees were used where radians are needed — numpy's trigonometric functions take radians: "
            f"np.cos({a:g}) is the cosine of {a:g} radians, not of {a:g}°. Convert first: np.radians({a:g}), "
            f"or PS05_ARM.from_degrees({text}).")


@dataclass(frozen=True)
class CheckResult:
    """The verdict on one answer.

    Attributes
    ----------
    ok : bool
        True when the answer is right at the precision it was written.
    what : str
        What was checked, e.g. ``"J(q) at q = (90°, 0°, 8)"``.
    reasons : tuple of str
        Why: the slip recognised, then the entries that are off with their right values.
    slips : tuple of str
        Short keys of the recognised slips (``"degrees_as_radians"``, ``"sign"``,
        ``"transpose"``, ``"shape"``, ``"JtJ"``, ``"nan"``, …); empty when none was recognised.
    expected : ndarray
        The right value.
    answer : ndarray or None
        The answer as read (None if it could not be read as numbers).
    """

    ok: bool
    what: str
    reasons: tuple = ()
    slips: tuple = ()
    expected: np.ndarray = field(default=None, repr=False)
    answer: np.ndarray = field(default=None, repr=False)

    @property
    def headline(self):
        return f"{'✔ Right' if self.ok else '✘ Not yet'}: {self.what}"

    @property
    def message(self):
        """The whole verdict as text."""
        return "\n".join([self.headline] + [f"  • {r}" for r in self.reasons])

    def __str__(self):
        return self.message

    def __repr__(self):
        return self.message

    def _repr_html_(self):
        colour = "#2e7d32" if self.ok else "#c62828"
        items = "".join(f"<li>{html.escape(r)}</li>" for r in self.reasons)
        return (f'<div style="border-left: 4px solid {colour}; padding: 4px 10px; margin: 4px 0">'
                f'<b style="color: {colour}">{html.escape(self.headline)}</b>'
                + (f'<ul style="margin: 4px 0">{items}</ul>' if items else "") + "</div>")


# ---- number formatting and precision -------------------------------------------------------

def _fmt(x):
    x = float(x)
    return "nan" if np.isnan(x) else f"{x + 0.0:.6g}"


def _fmt_array(a):
    a = np.asarray(a, float)
    if a.ndim == 0:
        return _fmt(a)
    return "[" + ", ".join(_fmt_array(r) for r in a) + "]"


def _q_text(q_deg):
    a1, a2, l2 = (float(v) for v in q_deg)
    return f"({a1:g}°, {a2:g}°, {l2:g})"


def _decimals(x):
    """How many decimals a number was written with (its shortest repr)."""
    s = np.format_float_positional(float(x), unique=True, trim="-")
    return len(s.split(".")[1]) if "." in s else 0


def _difference(a, b, angle):
    d = np.asarray(a, float) - np.asarray(b, float)
    return np.where(angle, (d + 180.0) % 360.0 - 180.0, d)


def _written(a):
    """Per entry of a float array: how many decimals it was written with."""
    return np.vectorize(_decimals, otypes=[int])(a) if a.size else np.zeros(a.shape, int)


def _tolerance(answer, expected, min_decimals):
    """Per entry: half a unit of the last decimal written (at least `min_decimals`), and a small relative floor."""
    written = _written(answer)
    decimals = np.minimum(np.maximum(written, min_decimals), 12)
    return np.maximum(0.5 * 10.0 ** -decimals, 2e-5 * np.abs(expected)) * (1 + 1e-9) + 1e-12, written


def _close(a, b, angle, scale, min_decimals=1):
    """Loose agreement, used to recognise a slip: `a` may be rounded (at the decimals it was written
    with, at least `min_decimals`) or carry rounded intermediates (a relative 1e-4); `b` is the exact
    value of the slip."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    written = np.clip(_written(a), min_decimals, 12)
    tol = np.maximum(0.75 * 10.0 ** -written, np.maximum(1e-4 * np.abs(b), 1e-6 * scale)) + 1e-9
    return np.abs(_difference(a, b, angle)) <= tol


# ---- the judging engine --------------------------------------------------------------------

@dataclass
class _Candidate:
    """A recognised slip: the value it produces, a sentence for a full match, a phrase per entry."""

    key: str
    explanation: str
    value: np.ndarray
    label: str = ""


@dataclass
class _Problem:
    what: str
    expected: np.ndarray
    names: np.ndarray                       # entry names, same shape as expected
    formulas: np.ndarray | None = None      # entry formulas, or None
    candidates: list = field(default_factory=list)
    shape_candidates: list = field(default_factory=list)
    shape_help: str = ""
    min_decimals: int = 3
    angle: np.ndarray | None = None         # entries compared modulo 360
    accepted: list = field(default_factory=list)   # other right values: (value, note)
    note_ok: str = ""
    test: object = None                     # answer -> a sentence testing a defining property, or None
    huge_note: str = ""                     # what huge entries (|a| > 1e6 · scale) usually mean here


def _read(answer):
    """The answer as a float array, or an explanation of why it cannot be read."""
    if answer is None:
        return None, "there is no answer yet (got None): put your numbers in a list or an array"
    try:
        a = np.array(answer, dtype=float)
    except (TypeError, ValueError) as exc:
        text = str(exc)
        if "sequence" in text or "inhomogeneous" in text:
            why = "its rows have different lengths"
        elif "Symbol" in text or "expression" in text or "symbol" in text:
            why = "it still contains symbols — substitute numbers first (e.g. with .subs({...}) and float)"
        else:
            why = f"it is a {type(answer).__name__} ({text})"
        return None, f"could not read the answer as numbers: {why}"
    return a, None


def _names_matrix(rows, cols, derivative=True):
    return np.array([[f"∂{r}/∂{c}" if derivative else f"[{r}, {c}]" for c in cols] for r in rows], dtype=object)


def _clean(x, scale):
    """Round-off below 1e-12 of the scale set to zero (cos 90° = 6e-17 is 0)."""
    x = np.asarray(x, float)
    return np.where(np.abs(x) < 1e-12 * scale, 0.0, x) + 0.0


def _near(exp, a, angle):
    """The expected value shown on the answer's branch: angles shifted by whole turns towards the answer."""
    return np.where(angle, exp + 360.0 * np.round((a - exp) / 360.0), exp)


def _scale(x):
    """The size of an expected value, at least 1: what 'small' is measured against."""
    return max(1.0, float(np.max(np.abs(x)))) if x.size else 1.0


def _judge(answer, p):
    exp = np.asarray(p.expected, float)
    scale = _scale(exp)
    exp = _clean(exp, scale)
    a, problem = _read(answer)
    if a is None:
        return CheckResult(False, p.what, (problem, f"expected shape {exp.shape}: {p.shape_help}"), ("unreadable",),
                           exp, None)
    if a.shape != exp.shape and exp.ndim == 1 and a.size == exp.size and max(a.shape, default=0) == exp.size:
        a = a.reshape(exp.shape)                    # a column or row vector is the same vector
    bad = ~np.isfinite(a)
    if bad.any():
        where = (f"at {', '.join(str(n) for n in p.names[bad][:4])}" if a.shape == exp.shape
                 else f"({int(bad.sum())} of {a.size} entries)")
        kinds = sorted({"NaN" if np.isnan(v) else "inf" for v in a[bad]})
        return CheckResult(False, p.what,
                           (f"the answer contains {' and '.join(kinds)} {where}. NaN comes from 0/0 or from an "
                            "undefined value (e.g. np.nan, or arccos of a number outside [−1, 1]); inf from "
                            "dividing by zero, e.g. inverting a singular matrix. Every entry here is a finite number.",),
                           ("nan",), exp, a)
    if a.shape != exp.shape:
        return _judge_shape(a, p, exp, scale)
    angle = np.zeros(exp.shape, bool) if p.angle is None else p.angle
    tol, written = _tolerance(a, exp, p.min_decimals)
    for value, note in [(exp, p.note_ok)] + p.accepted:
        diff = np.abs(_difference(a, value, angle))
        if np.all(diff <= tol):
            reasons = [f"it agrees with the exact value {_fmt_array(_clean(_near(value, a, angle), scale))} "
                       "at the precision you wrote" + (f"; {note}." if note else ".")]
            return CheckResult(True, p.what, tuple(reasons), (), exp, a)
    diff = np.abs(_difference(a, exp, angle))
    wrong = diff > tol
    reasons, slips = [], []
    huge = bool(p.huge_note) and np.max(np.abs(a)) > 1e6 * scale
    if huge:
        slips.append("singular")
        reasons.append(f"some entries are huge (up to {_fmt(np.max(np.abs(a)))}): {p.huge_note}")
    coarse = wrong & (diff <= 0.5 * 10.0 ** -written.astype(float) * (1 + 1e-9)) & (written < p.min_decimals)
    live = [c for c in p.candidates if c.value.shape == exp.shape
            and not np.all(_close(c.value, exp, angle, scale))]
    if np.all(coarse == wrong):
        slips.append("precision")
        reasons.append(f"rounded correctly, but too coarsely: give at least {p.min_decimals} decimals "
                       f"(the right value is {_fmt_array(exp)}).")
    else:
        # A recognised slip explains the whole answer, and explains it better than the right value does.
        for c in live:
            if (np.all(_close(a, c.value, angle, scale))
                    and np.all(np.abs(_difference(a, c.value, angle)) <= diff + 1e-12)):
                if c.key not in slips:                 # at most two readings of the same numbers
                    reasons.append(c.explanation if not slips else "or: " + c.explanation)
                    slips.append(c.key)
                if len(slips) == 2:
                    break
        if not slips or huge:
            if np.all(diff <= 1e-3 * np.maximum(np.abs(exp), 1e-2 * scale) + 1e-9):
                slips.append("rounding")
                reasons.append("nearly right: every entry agrees to about 3 significant digits, but not at the "
                               "precision you wrote. Did you round an intermediate result (such as π/2 ≈ 1.5708 "
                               "or 1/388 ≈ 0.0026)? Carry full precision and round only the final answer.")
    if "precision" not in slips:
        matched = any(c.key in slips for c in live)
        reasons.extend(_entry_lines(a, exp, wrong, p, live, angle, scale, with_hints=not matched))
        if p.test is not None:
            reasons.append(p.test(a))
    return CheckResult(False, p.what, tuple(reasons), tuple(slips), exp, a)


def _entry_lines(a, exp, wrong, p, candidates, angle, scale, with_hints=True):
    """One line per wrong entry: what it is, what it should be, and (unless the slip is already named) a hint."""
    lines = []
    idx = list(zip(*np.nonzero(wrong)))
    for i in idx[:6]:
        hints = []
        if exp[i] != 0 and a[i] != 0 and _close(a[i], -exp[i], False, scale) and not angle[i]:
            hints.append("the sign is flipped")
        elif exp[i] != 0 and not angle[i]:
            ratio = a[i] / exp[i]
            if abs(ratio - _DEG) < 1e-3 * _DEG or abs(ratio - 1 / _DEG) < 1e-3 / _DEG:
                hints.append("off by the factor 180/π = 57.3: a degrees/radians conversion")
        for c in candidates:
            if (c.label and _close(a[i], c.value[i], angle[i], scale)
                    and not _close(c.value[i], exp[i], angle[i], scale)
                    and abs(_difference(a[i], c.value[i], angle[i])) <= abs(_difference(a[i], exp[i], angle[i]))):
                hints.append(c.label)
        right = _fmt(_near(exp[i], a[i], angle[i]))
        if p.formulas is not None and p.formulas[i]:
            right += f" = {p.formulas[i]}"
        line = f"{p.names[i]}: you have {_fmt(a[i])}, the right value is {right}"
        hints = list(dict.fromkeys(hints))[:2] if with_hints else []
        lines.append(line + (f" ({'; '.join(hints)})" if hints else "") + ".")
    if len(idx) > 6:
        lines.append(f"… and {len(idx) - 6} more entries are off.")
    return lines


def _judge_shape(a, p, exp, scale):
    for c in p.shape_candidates:
        if c.value.shape == a.shape and np.all(_close(a, c.value, False, scale)):
            return CheckResult(False, p.what, (c.explanation, f"expected shape {exp.shape}: {p.shape_help}"),
                               (c.key, "shape"), exp, a)
    reasons, slips = [], ["shape"]
    if a.ndim == 2 and a.T.shape == exp.shape:
        slips.insert(0, "transpose")
        t = np.all(_close(a.T, exp, False, scale))
        reasons.append(f"the answer has shape {a.shape}, its transpose has the right shape {exp.shape}"
                       + (" and the right numbers: you transposed it." if t else " (but not the right numbers either)."))
    elif a.size == exp.size:
        same = np.all(_close(a.reshape(exp.shape), exp, False, scale))
        reasons.append(f"the answer has shape {a.shape}, not {exp.shape}"
                       + (" — the numbers are right, arrange them as rows and columns." if same else "."))
    else:
        count = f"{a.size} number" + ("" if a.size == 1 else "s")
        reasons.append(f"the answer has shape {a.shape} ({count}), not {exp.shape} ({exp.size} numbers).")
    reasons.append(f"expected shape {exp.shape}: {p.shape_help}")
    return CheckResult(False, p.what, tuple(reasons), tuple(slips), exp, a)


# ---- the quantities, computed by the package -----------------------------------------------

def _q(q_deg):
    q_deg = np.asarray(q_deg, dtype=float)
    if q_deg.shape != (3,):
        raise ValueError(f"q_deg must be (α1 in degrees, α2 in degrees, l2), shape (3,), got {q_deg.shape}")
    return q_deg, ARM.check(ARM.from_degrees(q_deg))


def _raw(q_deg):
    """The slip 'degrees used as radians': the same numbers, read as radians."""
    return np.asarray(q_deg, float)


def _per_degree(J):
    """J with its angle columns per degree instead of per radian."""
    return J * np.where(ARM.revolute_mask, 1 / _DEG, 1.0)


def _local_angle_position(q):
    """The slip 'α2 measured from the x axis': (l2 cos α2 + 10 cos α1, l2 sin α2 + 10 sin α1)."""
    a1, a2, l2 = q
    return np.array([l2 * np.cos(a2) + 10 * np.cos(a1), l2 * np.sin(a2) + 10 * np.sin(a1)])


def _local_angle_jacobian(q):
    a1, a2, l2 = q
    return np.array([[-10 * np.sin(a1), -l2 * np.sin(a2), np.cos(a2)],
                     [10 * np.cos(a1), l2 * np.cos(a2), np.sin(a2)]])


def _is_sheet_start(q_deg):
    return np.allclose(q_deg, sheet.Q0_DEG)


_LOCAL = ("the second link points along α1 + α2: α2 is measured from link 1, not from the x axis "
          "(the chain R(α1)·T(10)·R(α2) turns by both angles before T(l2))")
_K_FORMULAS = np.array(["l2·cos(α1+α2) + 10·cos α1", "l2·sin(α1+α2) + 10·sin α1"], dtype=object)
_J_FORMULAS = np.array([["−l2·sin(α1+α2) − 10·sin α1", "−l2·sin(α1+α2)", "cos(α1+α2)"],
                        ["l2·cos(α1+α2) + 10·cos α1", "l2·cos(α1+α2)", "sin(α1+α2)"]], dtype=object)
_J_HELP = "J = ∂K/∂q is 2×3, one row per output (x, y), one column per joint (α1, α2, l2)"


def check_position(answer, q_deg=sheet.Q0_DEG):
    r"""Check K(q) = (x_e, y_e) at `q_deg` = (α1°, α2°, l2).

    Examples
    --------
    >>> check_position([0, 18], (90, 0, 8)).ok
    True
    >>> check_position([-8.07, 16.1], (90, 0, 8)).slips
    ('degrees_as_radians',)
    """
    q_deg, q = _q(q_deg)
    exp = ARM.position(q)
    a1, a2, l2 = q
    candidates = [
        _Candidate("degrees_as_radians", _radians_hint(q_deg),
                   ARM.position(_raw(q_deg), check_limits=False), "degrees used as radians"),
        _Candidate("local_angle", _LOCAL + ".", _local_angle_position(q), "α2 used without α1"),
        _Candidate("order", "the factors were multiplied in the reverse order: in world coordinates the chain is "
                   "R(α1)·T(l1)·R(α2)·T(l2)·(0, 0, 1)ᵀ, base first.",
                   np.array([l2 + 10 * np.cos(a2), 10 * np.sin(a2)])),
        _Candidate("lengths_swapped", "l1 and l2 are swapped: the fixed link l1 = 10 comes first from the base, "
                   "the prismatic l2 second.",
                   np.array([10 * np.cos(a1 + a2) + l2 * np.cos(a1), 10 * np.sin(a1 + a2) + l2 * np.sin(a1)])),
        _Candidate("swapped", "x and y are swapped: K(q) = (x_e, y_e).", exp[::-1]),
        _Candidate("sign", "a sign of sin is flipped: R(α) = [[cos α, −sin α], [sin α, cos α]] turns "
                   "counter-clockwise for α > 0.", exp * [1, -1], "sign of the sin terms"),
        _Candidate("sign", "both signs are flipped.", -exp),
    ]
    shape_candidates = [
        _Candidate("homogeneous", "that is the homogeneous vector (x, y, 1): K(q) is its first two entries.",
                   np.append(exp, 1.0)),
        _Candidate("pose", "that is the pose (x, y, θ): the position K(q) is only (x, y).", ARM.pose(q)),
    ]
    return _judge(answer, _Problem(f"K(q) at q = {_q_text(q_deg)}", exp, np.array(["x_e", "y_e"], dtype=object),
                                   _K_FORMULAS, candidates, shape_candidates,
                                   "K(q) = (x_e, y_e), two numbers", min_decimals=3))


def check_jacobian(answer, q_deg=sheet.Q0_DEG):
    r"""Check the Jacobian J(q) = ∂K/∂q (2×3) at `q_deg` = (α1°, α2°, l2).

    Examples
    --------
    >>> check_jacobian([[-18, -8, 0], [0, 0, 1]]).ok
    True
    """
    q_deg, q = _q(q_deg)
    exp = ARM.jacobian(q)
    cos_sign = exp.copy()
    cos_sign[0, :2] *= -1
    sin_sign = exp.copy()
    sin_sign[1, :2] *= -1
    no_l1 = exp.copy()
    no_l1[:, 0] = exp[:, 1]
    candidates = [
        _Candidate("degrees_as_radians", _radians_hint(q_deg),
                   ARM.jacobian(_raw(q_deg), check_limits=False), "degrees used as radians"),
        _Candidate("per_degree", "the angle columns are per degree (factor π/180): differentiate with respect to "
                   "the angle in radians — the sheet's J, and every step computed with it, is in radians; "
                   "convert Δq to degrees only at the end.", _per_degree(exp), "per degree instead of per radian"),
        _Candidate("sign", "every sign is flipped: J = ∂K/∂q, not ∂(−K)/∂q (or t − K differentiated).", -exp),
        _Candidate("sign", "the sign of the x row's angle entries is flipped: d/dα cos α = −sin α.", cos_sign,
                   "d/dα cos α = −sin α"),
        _Candidate("sign", "the sign of the y row's angle entries is flipped: d/dα sin α = +cos α.", sin_sign,
                   "d/dα sin α = +cos α"),
        _Candidate("local_angle", _LOCAL + ", so both angle columns contain sin(α1+α2), cos(α1+α2).",
                   _local_angle_jacobian(q), "α2 used without α1"),
        _Candidate("missing_l1", "the α1 column misses the fixed link: turning α1 swings link 1 too, which adds "
                   "−10·sin α1 (x) and 10·cos α1 (y).", no_l1, "missing the 10·sin α1 / 10·cos α1 term"),
        _Candidate("rows_swapped", "the rows are swapped: row 1 is ∂x/∂q, row 2 is ∂y/∂q.", exp[::-1]),
    ]
    shape_candidates = [
        _Candidate("transpose", "that is Jᵀ, the transpose: J has one row per output (x, y) and one column per "
                   "joint (α1, α2, l2).", exp.T),
        _Candidate("pose", "that is the pose Jacobian, with the θ row (1, 1, 0): the position Jacobian is its "
                   "first two rows.", ARM.jacobian(q, pose=True)),
        _Candidate("homogeneous", "the third row comes from the homogeneous 1 (its derivative is 0): drop it, "
                   "J has the rows x and y only.", np.vstack([exp, np.zeros(3)])),
    ]
    return _judge(answer, _Problem(f"J(q) at q = {_q_text(q_deg)}", exp, _names_matrix(("x", "y"), _JOINTS),
                                   _J_FORMULAS, candidates, shape_candidates, _J_HELP, min_decimals=3))


def check_pose_jacobian(answer, q_deg=sheet.Q0_DEG):
    r"""Check the pose Jacobian ∂(x, y, θ)/∂q (3×3) at `q_deg`; its det is 10·cos α2.

    Examples
    --------
    >>> check_pose_jacobian([[-18, -8, 0], [0, 0, 1], [1, 1, 0]]).ok
    True
    """
    q_deg, q = _q(q_deg)
    exp = ARM.jacobian(q, pose=True)
    J = exp[:2]

    def theta_row(row):
        return np.vstack([J, row])

    det = 10 * np.cos(q[1])
    singular = abs(det) < 1e-9
    det = 0.0 if singular else det
    note = (f"det = 10·cos α2 = {_fmt(det)}: " + ("singular here (α2 = ±90°), so J⁻¹ does not exist"
                                                 if singular else "invertible here, so Newton can use J⁻¹"))
    candidates = [
        _Candidate("prismatic_turns", "the prismatic joint does not turn the end-effector: θ = α1 + α2, so "
                   "∂θ/∂l2 = 0 — the row is (1, 1, 0).", theta_row([1, 1, 1]), "l2 does not change θ"),
        _Candidate("theta_row", "θ = α1 + α2 depends on both angles: the row is (1, 1, 0).", theta_row([1, 0, 0])),
        _Candidate("theta_row", "θ = α1 + α2 depends on both angles: the row is (1, 1, 0).", theta_row([0, 1, 0])),
        _Candidate("homogeneous", "the third row is ∂θ/∂q = (1, 1, 0), not the homogeneous coordinate's zero row.",
                   theta_row([0, 0, 0])),
        _Candidate("per_degree", "the θ row is in degrees per radian: θ and the angles share a unit, so "
                   "∂θ/∂α1 = ∂θ/∂α2 = 1.", theta_row([_DEG, _DEG, 0])),
        _Candidate("degrees_as_radians", _radians_hint(q_deg),
                   ARM.jacobian(_raw(q_deg), pose=True, check_limits=False), "degrees used as radians"),
        _Candidate("transpose", "that is the transpose: rows are the outputs (x, y, θ), columns the joints "
                   "(α1, α2, l2).", exp.T, "transposed"),
        _Candidate("sign", "every sign is flipped.", -exp),
    ]
    shape_candidates = [
        _Candidate("position_only", "that is the position Jacobian (2×3); the pose adds the row "
                   "∂θ/∂q = (1, 1, 0).", J),
    ]
    formulas = np.vstack([_J_FORMULAS, np.array(["∂(α1 + α2)/∂α1", "∂(α1 + α2)/∂α2", "∂(α1 + α2)/∂l2"],
                                                dtype=object)])
    return _judge(answer, _Problem(f"pose Jacobian at q = {_q_text(q_deg)}", exp,
                                   _names_matrix(("x", "y", "θ"), _JOINTS), formulas, candidates,
                                   shape_candidates, "∂(x, y, θ)/∂q is 3×3: rows x, y, θ; columns α1, α2, l2",
                                   min_decimals=3, note_ok=note))


def check_pinv(answer, q_deg=sheet.Q0_DEG):
    r"""Check the pseudo-inverse J⁺(q) = Jᵀ(JJᵀ)⁻¹ (3×2) at `q_deg`.

    Examples
    --------
    >>> check_pinv([[-0.0464, 0], [-0.0206, 0], [0, 1]]).ok
    True
    >>> check_pinv([[-0.04644, 0], [-0.02064, 0], [0, 1]]).slips
    ('sheet',)
    """
    q_deg, q = _q(q_deg)
    J = ARM.jacobian(q)
    exp = pinv.right(J)
    G = J @ J.T
    candidates = []
    if _is_sheet_start(q_deg):
        p = sheet.PRINTED["J_pinv_right"]
        candidates.append(_Candidate("sheet", "these are the worked solution's printed digits, where its hand "
                                     f"division slipped: {p.slip}.", p.value, "the worked solution's slipped digit"))
    candidates += [
        _Candidate("degrees_as_radians", _radians_hint(q_deg),
                   pinv.svd(ARM.jacobian(_raw(q_deg), check_limits=False)).pinv, "degrees used as radians"),
        _Candidate("transpose_only", "that is Jᵀ, the transpose — gradient descent's direction, not the "
                   "pseudo-inverse. J⁺ = Jᵀ(JJᵀ)⁻¹ also needs the inverse Gram matrix.", J.T),
        _Candidate("not_inverted", "that is Jᵀ(JJᵀ), without the inverse: J⁺ = Jᵀ(JJᵀ)⁻¹.", J.T @ G),
        _Candidate("per_degree", "that is the pseudo-inverse of J per degree. Work in radians: the pseudo-inverse "
                   "picks the smallest step, and what 'smallest' means depends on the units.",
                   pinv.svd(_per_degree(J)).pinv),
        _Candidate("sign", "every sign is flipped.", -exp, "sign"),
    ]
    shape_candidates = [
        _Candidate("transpose", "that is (J⁺)ᵀ = (JJᵀ)⁻¹J: the inverse goes on the right, J⁺ = Jᵀ(JJᵀ)⁻¹, which "
                   "is 3×2 (one row per joint).", exp.T),
        _Candidate("J_itself", "that is J itself (2×3); J⁺ is 3×2.", J),
        _Candidate("JJt", "that is JJᵀ, the Gram matrix: J⁺ = Jᵀ(JJᵀ)⁻¹ still needs its inverse and Jᵀ in front.", G),
        _Candidate("JJt_inverse", "that is (JJᵀ)⁻¹: multiply by Jᵀ from the left, J⁺ = Jᵀ(JJᵀ)⁻¹.", np.linalg.inv(G)),
        _Candidate("identity", "that is JJ⁺ = I (2×2), the right inverse's defining property, not J⁺ itself.",
                   np.eye(2)),
        _Candidate("JtJ", "that is JᵀJ, the left pseudo-inverse's Gram matrix. For this wide 2×3 J it is 3×3 of "
                   "rank 2 — singular, so (JᵀJ)⁻¹ does not exist. Use JJᵀ (2×2, invertible): "
                   "J⁺ = Jᵀ(JJᵀ)⁻¹.", J.T @ J),
        _Candidate("projector", "that is J⁺J, the projector onto the row space of J (3×3); J⁺ itself is 3×2.",
                   exp @ J),
    ]
    names = np.array([[f"[{r}, e_{c}]" for c in ("x", "y")] for r in _JOINTS], dtype=object)

    def test(a):
        return (f"a test you can run yourself: J·(your J⁺) = {_fmt_array(_clean(J @ a, 1.0).round(4))}; "
                "for the right J⁺ it is the 2×2 identity (JJ⁺ = I, the right inverse's defining property).")

    return _judge(answer, _Problem(f"J⁺(q) at q = {_q_text(q_deg)}", exp, names, None, candidates,
                                   shape_candidates, "J⁺ = Jᵀ(JJᵀ)⁻¹ is 3×2: one row per joint (α1, α2, l2), "
                                   "one column per error component (x, y)", min_decimals=4, test=test,
                                   huge_note="that is what inverting a (nearly) singular matrix gives. For this "
                                             "wide J, JᵀJ (3×3) is singular; the Gram matrix to invert is JJᵀ (2×2)."))


def _sheet_start():
    """The sheet's start q0 (radians, and degrees as printed), J(q0) and e = t − K(q0) for its target t."""
    q0 = sheet.q0()
    return q0, np.asarray(sheet.Q0_DEG), ARM.jacobian(q0), ik.error(np.array(sheet.TARGET), ARM.position(q0))


def _step_problem(what, q0, dq, alpha, candidates, min_decimals=2):
    """The judged q(1) = q0 + α·Δq in degrees (angles modulo 360), plus the clipped variant if it leaves the limits."""
    q1 = q0 + alpha * dq
    exp = ARM.to_degrees(q1)
    accepted, note = [], "angles are compared modulo 360°"
    clipped = ARM.clip(q1)
    if not np.array_equal(clipped, q1):
        accepted.append((ARM.to_degrees(clipped),
                         f"clipped into the limits l2 ∈ [5, 10], as the package's solver does (unclipped: "
                         f"{_fmt_array(exp)})"))
        note = f"unclipped, l2 = {_fmt(exp[2])} leaves [5, 10], and the package's solver clips it to the limit"
    return _Problem(what, exp, np.array(["α1 (°)", "α2 (°)", "l2"], dtype=object),
                    None, candidates, [], "q(1) = (α1 in degrees, α2 in degrees, l2), three numbers",
                    min_decimals=min_decimals, angle=ARM.revolute_mask.copy(), accepted=accepted, note_ok=note)


def check_newton_step(answer_q1_deg, alpha=sheet.ALPHA_NEWTON):
    r"""Check Newton's first iterate q(1) = q0 + α·J⁺(q0)[t − K(q0)] from the sheet's start.

    Start q0 = (90°, 0°, 8), target t = (5, 10). The answer is (α1°, α2°, l2); angles
    are accepted modulo 360 (−0.591° and 359.409° are the same angle).

    Examples
    --------
    >>> check_newton_step([88.671, -0.591, 7.2]).ok
    True
    >>> check_newton_step([88.671, 359.409, 8.8]).slips
    ('step_sign',)
    """
    q0, q0_deg, J, e = _sheet_start()
    dq = pinv.right(J) @ e
    step_sign = q0 + alpha * dq * np.where(ARM.revolute_mask, 1, -1)
    candidates = [
        _Candidate("sheet", "that is the worked solution's printed q(1), which holds two slips: "
                   + sheet.PRINTED["newton_q1"].slip + ".", sheet.PRINTED["newton_q1"].value,
                   "the worked solution's printed value (a slip)"),
        _Candidate("radians_into_degrees", "the step in radians was added to angles in degrees: convert Δα with "
                   "·180/π first (Δq = J⁺e has its angles in radians).", q0_deg + alpha * dq,
                   "a radian step added to degrees"),
        _Candidate("step_sign", "the l2 step has the wrong sign: Δl2 = (third row of J⁺)·e = 1·e_y = −8, so l2 "
                   "shrinks to 8 − 0.8 = 7.2 (the target lies below the tip).", ARM.to_degrees(step_sign),
                   "Δl2 has the wrong sign"),
        _Candidate("error_sign", "the step goes the wrong way: the error is e = t − K(q), target minus where the "
                   "tip is; K(q) − t steps away from the target.", ARM.to_degrees(q0 - alpha * dq), "wrong sign of e"),
        _Candidate("no_alpha", f"that is the full step, α = 1: q(1) = q0 + α·Δq with α = {alpha:g}.",
                   ARM.to_degrees(q0 + dq)),
        _Candidate("gradient", "that is a gradient-descent step (Jᵀe); Newton's step uses the pseudo-inverse, "
                   "Δq = J⁺e.", ARM.to_degrees(q0 + alpha * J.T @ e)),
        _Candidate("per_degree", "the step was computed with J per degree. The pseudo-inverse picks the smallest "
                   "step, and 'smallest' depends on the units: work in radians and convert Δq at the end.",
                   q0_deg + alpha * pinv.svd(_per_degree(J)).pinv @ e),
    ]
    return _judge(answer_q1_deg, _step_problem(f"Newton's q(1) with α = {alpha:g}", q0, dq, alpha,
                                               candidates))


def check_gradient(answer, q_deg=sheet.Q0_DEG, target=sheet.TARGET):
    r"""Check the gradient ∇E(q) = −J(q)ᵀ[t − K(q)] at `q_deg` (target default (5, 10)).

    Examples
    --------
    >>> check_gradient([90, 40, 8]).ok
    True
    >>> check_gradient([-90, -40, -8]).slips
    ('sign',)
    """
    q_deg, q = _q(q_deg)
    t = np.asarray(target, float)
    e = ik.error(t, ARM.position(q))
    exp = ik.gradient(ARM, t, q)
    raw = _raw(q_deg)
    candidates = [
        _Candidate("sign", "the sign is flipped: that is Jᵀ(t − K) = −∇E, the downhill direction gradient "
                   "descent steps along. "
                   "The gradient itself points uphill: ∇E = −Jᵀ(t − K(q)) (the minus comes from "
                   "differentiating t − K).", -exp, "the sign is flipped"),
        _Candidate("factor_two", "that is 2∇E: E = ½‖t − K‖² carries the ½ so that the 2 from the square cancels.",
                   2 * exp),
        _Candidate("degrees_as_radians", _radians_hint(q_deg),
                   ik.gradient(ARM, t, raw), "degrees used as radians"),
        _Candidate("per_degree", "the angle entries are per degree (factor π/180): the gradient is with respect to "
                   "the angles in radians.", _per_degree(exp),
                   "per degree instead of per radian"),
    ]
    shape_candidates = [
        _Candidate("error_only", "that is the error e = t − K(q) (2 entries); ∇E has one entry per joint: "
                   "∇E = −Jᵀe.", e),
        _Candidate("error_only", "that is K(q) − t (2 entries); ∇E has one entry per joint: ∇E = −Jᵀ(t − K).", -e),
        _Candidate("value", "that is E(q) itself, a number; its gradient has one entry per joint.",
                   np.asarray(ik.error_function(ARM, t, q))),
    ]
    formulas = np.array([f"−(column {j} of J)·(t − K)" for j in _JOINTS], dtype=object)
    return _judge(answer, _Problem(f"∇E(q) at q = {_q_text(q_deg)}, t = ({t[0]:g}, {t[1]:g})", exp,
                                   np.array([f"∂E/∂{j}" for j in _JOINTS], dtype=object), formulas, candidates,
                                   shape_candidates, "∇E has one entry per joint: (∂E/∂α1, ∂E/∂α2, ∂E/∂l2)",
                                   min_decimals=3))


def check_gradient_step(answer_q1_deg, alpha=sheet.ALPHA_GRADIENT):
    r"""Check gradient descent's first iterate q(1) = q0 + α·J(q0)ᵀ[t − K(q0)] from the sheet's start.

    The answer is (α1°, α2°, l2); angles are accepted modulo 360.

    Examples
    --------
    >>> check_gradient_step([38.43, 337.08, 7.92]).ok
    True
    >>> check_gradient_step([89.1, -0.4, 7.92]).slips
    ('radians_into_degrees',)
    """
    q0, q0_deg, J, e = _sheet_start()
    g = J.T @ e                                   # −∇E
    candidates = [
        _Candidate("radians_into_degrees", "the step in radians was added to angles in degrees: convert Δα with "
                   "·180/π first (−0.9 rad = −51.57°).", q0_deg + alpha * g, "a radian step added to degrees"),
        _Candidate("uphill", "that step goes uphill, along +∇E: descent subtracts the gradient, "
                   "q(1) = q0 − α∇E = q0 + αJᵀ(t − K).", ARM.to_degrees(q0 - alpha * g), "uphill (sign of ∇E)"),
        _Candidate("no_alpha", f"that is the full step, α = 1: q(1) = q0 + α·Jᵀe with α = {alpha:g}.",
                   ARM.to_degrees(q0 + g)),
        _Candidate("newton", "that is a Newton step (J⁺e); gradient descent uses the transpose, Δq = Jᵀe.",
                   ARM.to_degrees(q0 + alpha * pinv.right(J) @ e)),
        _Candidate("per_degree", "the step was computed with J per degree; work in radians and convert Δq "
                   "at the end.", q0_deg + alpha * _per_degree(J).T @ e),
    ]
    return _judge(answer_q1_deg, _step_problem(f"gradient descent's q(1) with α = {alpha:g}", q0, g,
                                               alpha, candidates))
