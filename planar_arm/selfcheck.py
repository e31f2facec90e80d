r"""Self-checks for students: hand in a number, get "right" or "not yet" and the reason why.

Each ``check_*`` function takes your answer (a list, a numpy array or a sympy Matrix of
numbers) and the configuration in the sheet's units — **angles in degrees**, then the
length l2 — and returns a :class:`CheckResult`. It never raises on a malformed answer:
a wrong shape, NaN or text is reported in the message.

Answers are judged at the precision you wrote them: ``-0.0464`` is right for
:math:`-18/388 = -0.046392\ldots` (4 decimals), ``-0.04644`` is not (5 decimals, and the
fifth is off). Every check asks for a minimum precision (e.g. 3 decimals for J), and allows
2·10⁻⁵ of an entry's size for intermediates rounded along the way (18.0003 passes for 18). A
sympy number counts with the digits it prints (``sp.N(x, 3)``), a float32 with its own.

When the answer is wrong the message names the slip where it recognises one —
degrees used as radians, a flipped sign, a transpose, a wrong shape, :math:`J^TJ` instead
of :math:`JJ^T`, a step added in radians to angles in degrees, the worked solution's own
slips — and otherwise says which entry is off and what it should be.

How it is built: every ``check_*`` function describes its question as data — a
:class:`Problem` with the right value, the entries' names and formulas, and the known
:class:`Mistake`\ s, each the wrong value it produces with the sentence that explains it —
and hands it to one judge, :func:`_judge`, which is the same for every question.

Examples
--------
>>> check_jacobian([[-18, -8, 0], [0, 0, 1]], (90, 0, 8)).ok
True
>>> r = check_jacobian([[-18, 0], [-8, 0], [0, 1]], (90, 0, 8))
>>> r.ok, r.slips
(False, ('transpose', 'shape'))
"""

import html
from dataclasses import dataclass, field, replace
from functools import partial

import numpy as np

from . import ik, pinv, sheet
from ._validate import as_finite, positive
from .arm import L1, L2_LIMITS_TEXT
from .convergence import as_position

__all__ = ["CheckResult", "check_position", "check_jacobian", "check_pinv", "check_newton_step",
           "check_gradient", "check_gradient_step", "check_pose_jacobian"]

ARM = sheet.ARM
_JOINTS = ("α1", "α2", "l2")
_L1 = f"{L1:g}"                 # l1 as the formulas write it
_DEG = 180.0 / np.pi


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
    expected: np.ndarray = None
    answer: np.ndarray = None

    @property
    def headline(self):
        return f"{'✔ Right' if self.ok else '✘ Not yet'}: {self.what}"

    @property
    def message(self):
        """The whole verdict as text."""
        return "\n".join([self.headline] + [f"  • {r}" for r in self.reasons])

    def __repr__(self):            # str() falls back on it too
        return self.message

    def _repr_html_(self):
        colour = "#2e7d32" if self.ok else "#c62828"
        items = "".join(f"<li>{html.escape(r)}</li>" for r in self.reasons)
        return (f'<div style="border-left: 4px solid {colour}; padding: 4px 10px; margin: 4px 0">'
                f'<b style="color: {colour}">{html.escape(self.headline)}</b>'
                + (f'<ul style="margin: 4px 0">{items}</ul>' if items else "") + "</div>")


# ---- the problems, as data ------------------------------------------------------------------

@dataclass
class Mistake:
    """A slip the judge recognises by the wrong value it produces.

    Attributes
    ----------
    key : str
        Short name, reported in :attr:`CheckResult.slips`, e.g. ``"sign"``.
    value : ndarray
        What the slip gives. Of the right value's shape it explains a wrong answer; of
        another shape, an answer of that shape.
    hint : str
        The sentence said when the whole answer is this slip.
    label : str
        A short phrase said beside a single entry the slip explains (empty: never).
    whole : bool
        The slip changes all its entries at once (a transpose, the sign of e), so that it explains
        an entry only where the answer's right entries agree with it too; otherwise (a derivative's
        sign, say) it may be made in one entry alone.
    """

    key: str
    value: np.ndarray
    hint: str
    label: str = ""
    whole: bool = False

    def __post_init__(self):
        self.value = np.asarray(self.value, float)


@dataclass
class Problem:
    """One question: its right value and what the judge needs to explain a wrong answer.

    Attributes
    ----------
    what : str
        The question, e.g. ``"J(q) at q = (90°, 0°, 8)"``.
    expected : ndarray
        The right value (round-off below 1e-12 of its size is set to 0: cos 90° = 6e-17 is 0).
    names : array_like of str, same shape as `expected`
        Each entry's name, e.g. ``"∂x/∂α1"``.
    shape_help : str
        What the answer looks like, said when its shape is wrong.
    mistakes : list of Mistake
        The known slips, in the order they are tried.
    formulas : array_like of str, same shape as `expected`, optional
        Each entry's formula, shown beside its right value.
    min_decimals : int
        The precision asked for; coarser answers are "too coarse" even if rounded right.
    angle : ndarray of bool, optional
        Entries that are angles in degrees, compared modulo 360°.
    accepted : list of (ndarray, str)
        Other right values, each with the note said when the answer matches it.
    note : str
        Said when the answer matches `expected`.
    huge_note : str
        What entries beyond 10⁶ times the expected size usually mean here (empty: not checked).
    test : callable, optional
        The answer -> a sentence with a test the student can run on it.
    """

    what: str
    expected: np.ndarray
    names: np.ndarray
    shape_help: str
    mistakes: list
    formulas: np.ndarray | None = None
    min_decimals: int = 3
    angle: np.ndarray | None = None
    accepted: list = field(default_factory=list)
    note: str = ""
    huge_note: str = ""
    test: object = None

    def __post_init__(self):
        self.expected = np.asarray(self.expected, float)
        self.angle = np.zeros(self.expected.shape, bool) if self.angle is None else self.angle
        self.expected = _clean(self.expected, self.scale)
        self.names = np.array(self.names, dtype=object)
        self.formulas = None if self.formulas is None else np.array(self.formulas, dtype=object)

    @property
    def scale(self):
        """The size of `expected` (see :func:`_size`), at least 1: what "small" is measured against."""
        return float(np.max(_size(self.expected, self.angle), initial=1.0))

    @property
    def shown(self):
        """How many decimals a right value is shown with: three more than asked for."""
        return self.min_decimals + 3

    @property
    def shape_text(self):
        """What is said of the answer's shape when it cannot be read or its shape is wrong."""
        return f"expected shape {self.expected.shape}: {self.shape_help}"

    def verdict(self, ok, reasons, slips, answer=None):
        """The :class:`CheckResult` for this problem."""
        return CheckResult(ok, self.what, tuple(reasons), tuple(slips), self.expected, answer)


# ---- numbers: formatting, precision, closeness ----------------------------------------------

def _fmt(a, decimals=None):
    """A number or a nested array as text, ``[[a, b], [c, d]]``, −0 written as 0.

    Each number has 6 significant digits (NaN is nan); or, given `decimals`, it is a right value,
    written with at most that many decimals (three more than a problem asks for, enough to round
    from without rounding twice), trailing zeros dropped.
    """
    a = np.asarray(a, float)
    if a.ndim:
        return "[" + ", ".join(_fmt(r, decimals) for r in a) + "]"
    if decimals is None:
        return f"{float(a) + 0.0:.6g}"
    return np.format_float_positional(np.round(float(a), decimals) + 0.0, trim="-")


def _q_text(q_deg, degree="°"):
    """q as the sheet writes it, ``(90°, 0°, 8)``; with ``degree=""`` as Python does, ``(90, 0, 8)``."""
    a1, a2, l2 = (float(v) for v in q_deg)
    return f"({a1:g}{degree}, {a2:g}{degree}, {l2:g})"


def _clean(x, scale):
    """Round-off below 1e-12 of the scale set to zero (in a float array `x`)."""
    return np.where(np.abs(x) < 1e-12 * scale, 0.0, x) + 0.0


def _written(a):
    """Per entry of a float array: how many decimals it was written with (its shortest repr)."""
    texts = [np.format_float_positional(x, unique=True, trim="-") for x in np.ravel(a).astype(float)]
    return np.array([len(t.partition(".")[2]) for t in texts], int).reshape(np.shape(a))


def _difference(a, b, angle):
    """a − b, with angle entries taken the short way round (in (−180, 180])."""
    d = np.asarray(a, float) - np.asarray(b, float)
    return np.where(angle, (d + 180.0) % 360.0 - 180.0, d)


def _near(exp, a, angle):
    """The expected value shown on the answer's branch: angles shifted by whole turns towards the answer."""
    return np.where(angle, exp + 360.0 * np.round((a - exp) / 360.0), exp)


def _size(x, angle):
    """Each entry's size, which relative tolerances scale with; an angle's is at most a turn (360°),
    as angles are compared modulo 360 (q(1) = −25693.101° is 226.899° and is judged as one)."""
    return np.where(angle, np.minimum(np.abs(x), 360.0), np.abs(x))


def _tolerance(written, expected, min_decimals, angle):
    """Per entry: half a unit of the last decimal written (`written`, from :func:`_written`; at least
    `min_decimals`) with a small relative floor."""
    decimals = np.minimum(np.maximum(written, min_decimals), 12)
    return np.maximum(0.5 * 10.0 ** -decimals, 2e-5 * _size(expected, angle)) * (1 + 1e-9) + 1e-12


def _close(a, b, angle, scale):
    """Loose agreement, used to recognise a slip: `a` may be rounded (at the decimals it was written
    with, at least 1) or carry rounded intermediates (a relative 1e-4); `b` is the exact value of the
    slip. Both are float arrays or numbers."""
    written = np.clip(_written(a), 1, 12)
    tol = np.maximum(0.75 * 10.0 ** -written, np.maximum(1e-4 * _size(b, angle), 1e-6 * scale)) + 1e-9
    return np.abs(_difference(a, b, angle)) <= tol


# ---- the judge ------------------------------------------------------------------------------

def _judge(answer, p):
    """The verdict on `answer` for problem `p`: the first of these steps that applies decides.

    The answer cannot be read as numbers; it holds NaN or inf; its shape is wrong; it is
    right (at the precision written); it is wrong — then which slip, and which entries.
    """
    a, unreadable = _read(answer, p.expected.shape)
    if a is None:
        return p.verdict(False, [unreadable, p.shape_text], ["unreadable"])
    if not np.isfinite(a).all():
        return p.verdict(False, [_not_finite(a, p)], ["nan"], a)
    if a.shape != p.expected.shape:
        why, slips = _wrong_shape(a, p)
        return p.verdict(False, [why, p.shape_text], slips, a)
    right = _right(a, p)
    if right:
        return p.verdict(True, [right], [], a)
    return p.verdict(False, *_wrong(a, _nearest(a, p)), a)


#: Why numpy could not read an answer, by the words in its error: (words, the reason said).
_UNREADABLE = [(("sequence", "inhomogeneous"), "its rows have different lengths"),
               (("Symbol", "expression", "symbol"),
                "it still contains symbols — substitute numbers first (e.g. with .subs({...}) and float)")]


def _read(answer, shape):
    """The answer as a float array (a row or column read as the vector `shape` asks for), and None;
    or None and why it cannot be read."""
    if answer is None:
        return None, "there is no answer yet (got None): put your numbers in a list or an array"
    try:
        written = _as_written(answer)
        if np.iscomplexobj(written):
            raise TypeError("complex numbers have no place in this answer")
        a = np.array(written, dtype=float)
    except OverflowError:
        return None, "could not read the answer as numbers: one is too large for a float (above 1.8e308)"
    except Exception as exc:          # whatever the answer is; RecursionError for a list inside itself
        why = next((reason for words, reason in _UNREADABLE if any(w in str(exc) for w in words)),
                   f"it is a {type(answer).__name__} ({exc})")
        return None, f"could not read the answer as numbers: {why}"
    if a.shape != shape and len(shape) == 1 and a.size == shape[0] and max(a.shape, default=0) == a.size:
        a = a.reshape(shape)
    return a, None


def _as_written(answer):
    """The answer with each number as the student sees it: a sympy Float by the digits it prints
    (``sp.N(x, 3)`` shows −0.0464 but holds −0.0463943…), a float32 by its own shortest form (and 0
    where it is its round-off: cos 90° is −4.4e-8 in float32)."""
    if isinstance(answer, np.ndarray) and answer.dtype.kind == "f" and answer.dtype.itemsize < 8:
        x = np.array([float(str(v)) for v in answer.ravel()]).reshape(answer.shape)
        tiny = 8 * np.finfo(answer.dtype).eps * np.max(np.abs(x), initial=0.0)    # its round-off: 0
        return np.where(np.abs(x) < tiny, 0.0, x)
    if hasattr(answer, "tolist") and not isinstance(answer, (np.ndarray, np.generic)):   # sympy Matrix
        answer = answer.tolist()
    if isinstance(answer, np.ndarray) and answer.dtype == object:      # np.array(sympy Matrix), say
        answer = answer.tolist()
    if isinstance(answer, (list, tuple)):
        return [_as_written(v) for v in answer]
    if getattr(answer, "is_Float", False) or isinstance(answer, (np.float32, np.float16)):
        return float(str(answer))
    return answer


def _not_finite(a, p):
    """The reason for an answer holding NaN or inf: where (or how many), and where such values come from."""
    bad = ~np.isfinite(a)
    where = (f"at {', '.join(str(n) for n in p.names[bad][:4])}" if a.shape == p.expected.shape
             else f"({int(bad.sum())} of {a.size} entries)")
    kinds = sorted({"NaN" if np.isnan(v) else "inf" for v in a[bad]})
    return (f"the answer contains {' and '.join(kinds)} {where}. NaN comes from 0/0 or from an undefined "
            "value (e.g. np.nan, or arccos of a number outside [−1, 1]); inf from dividing by zero, e.g. "
            "inverting a singular matrix. Every entry of the right answer is a finite number.")


def _wrong_shape(a, p):
    """Why the answer has the wrong shape, and the slips: a mistake of that shape, or what the shape says."""
    exp = p.expected
    for m in p.mistakes:
        if m.value.shape == a.shape and np.all(_close(a, m.value, False, p.scale)):
            return m.hint, [m.key, "shape"]
    same = a.size == exp.size and np.all(_close(a.reshape(exp.shape), exp, False, p.scale))
    flipped = a.ndim == 2 and a.T.shape == exp.shape
    transposed = flipped and np.all(_close(a.T, exp, False, p.scale))
    if flipped and (transposed or not same):
        numbers = (" and the right numbers: you transposed it." if transposed
                   else " (but not the right numbers either).")
        return (f"the answer has shape {a.shape}, its transpose has the right shape {exp.shape}" + numbers,
                ["transpose", "shape"])
    if a.size != exp.size:
        count = f"{a.size} number" + ("" if a.size == 1 else "s")
        return f"the answer has shape {a.shape} ({count}), not {exp.shape} ({exp.size} numbers).", ["shape"]
    arrange = " — the numbers are right, arrange them as rows and columns." if same else "."
    return f"the answer has shape {a.shape}, not {exp.shape}{arrange}", ["shape"]


def _right(a, p):
    """The sentence for an answer that matches the right value (or an accepted one) at the precision
    written; None if it matches none."""
    written = _written(a)
    for value, note in [(p.expected, p.note)] + p.accepted:
        tol = _tolerance(written, value, p.min_decimals, p.angle)
        if np.all(np.abs(_difference(a, value, p.angle)) <= tol):
            shown = _fmt(_clean(_near(value, a, p.angle), p.scale), p.shown)
            return (f"it agrees with the exact value {shown} at the precision you wrote"
                    + (f"; {note}." if note else "."))
    return None


def _nearest(a, p):
    """`p` with the right value nearest to the answer (the smallest sum of differences) as its expected
    value: a clipped q(1) is then told which of its entries are off from the clipped value."""
    best = min([p.expected] + [value for value, _ in p.accepted],
               key=lambda value: np.sum(np.abs(_difference(a, value, p.angle))))
    return p if best is p.expected else replace(p, expected=best)


def _wrong(a, p):
    """Reasons and slips for a wrong answer of the right shape.

    Too coarse, if the answer is the right value rounded too early; otherwise huge entries,
    up to two mistakes that explain the whole answer better than the right value does (or
    rounded intermediates when none does), then each wrong entry and the problem's test.
    """
    written = _written(a)
    diff = np.abs(_difference(a, p.expected, p.angle))
    wrong = diff > _tolerance(written, p.expected, p.min_decimals, p.angle)
    coarse = wrong & (diff <= 0.5 * 10.0 ** -written.astype(float) * (1 + 1e-9)) & (written < p.min_decimals)
    coarse &= a != 0             # a 0 says "exactly zero" (∂x/∂l2 is 0 at q0, not elsewhere), not "rounded"
    if np.all(coarse == wrong):
        return [f"rounded correctly, but too coarsely: give at least {p.min_decimals} decimals "
                f"(the right value is {_fmt(p.expected, p.shown)})."], ["precision"]
    reasons, slips = [], []
    if p.huge_note and np.max(np.abs(a)) > 1e6 * p.scale:
        slips = ["singular"]
        reasons = [f"some entries are huge (up to {_fmt(np.max(np.abs(a)))}): {p.huge_note}"]
    live = [m for m in p.mistakes if m.value.shape == a.shape
            and not np.all(_close(m.value, p.expected, p.angle, p.scale))]
    near = [(m, np.abs(_difference(a, m.value, p.angle))) for m in live]
    matches = [m for m, off in near if np.all(_close(a, m.value, p.angle, p.scale))     # nearer everywhere,
               and np.all(off <= diff + 1e-12) and np.all(off[wrong] < diff[wrong])]   # where wrong strictly
    for m in matches:
        if len(slips) < 2 and m.key not in slips:      # at most two readings of the same numbers
            reasons.append("or: " + m.hint if slips else m.hint)
            slips.append(m.key)
    if not matches and np.all(diff <= 1e-3 * np.maximum(_size(p.expected, p.angle), 1e-2 * p.scale) + 1e-9):
        slips.append("rounding")
        reasons.append("nearly right: every entry agrees to about 3 significant digits, but not at the "
                       "precision you wrote. Did you round an intermediate result (such as π/2 ≈ 1.5708 "
                       "or 1/388 ≈ 0.0026)? Carry full precision and round only the final answer.")
    # a slip of the whole answer that its right entries rule out explains none of its wrong ones
    live = [m for m in live if not m.whole or np.all(_close(a, m.value, p.angle, p.scale)[~wrong])]
    reasons += _entry_lines(a, wrong, p, live, hints=not matches)
    if p.test is not None:
        reasons.append(p.test(a))
    return reasons, slips


def _entry_lines(a, wrong, p, live, hints):
    """One line per wrong entry (at most six): what it is, what it should be, and up to two hints."""
    lines = []
    where = list(zip(*np.nonzero(wrong)))
    for i in where[:6]:
        near = _near(p.expected[i], a[i], p.angle[i])    # on the answer's turn, if that is close to it
        # (1e20 + 88.67 is no float: then the expected value is shown, not its turn)
        held = abs(_difference(near, p.expected[i], p.angle[i])) < 10.0 ** -p.shown
        right = _fmt(near if abs(near - a[i]) <= 10 and held else p.expected[i], p.shown)
        if p.formulas is not None and p.formulas[i]:
            right += f" = {p.formulas[i]}"
        said = _entry_hints(a[i], i, p, live)[:2] if hints else []
        lines.append(f"{p.names[i]}: you have {_fmt(a[i])}, the right value is {right}"
                     + (f" ({'; '.join(said)})" if said else "") + ".")
    if len(where) > 6:
        more = len(where) - 6
        lines.append(f"… and {more} more {'entry is' if more == 1 else 'entries are'} off.")
    return lines


def _entry_hints(x, i, p, live):
    """Phrases for the wrong entry x = answer[i]: a flipped sign or a factor 180/π, and the labels of
    the mistakes that explain this entry better than the right value does."""
    exp, angle, hints = p.expected[i], p.angle[i], []
    if exp != 0 and not angle:
        ratio = x / exp
        if x != 0 and _close(x, -exp, False, p.scale):
            hints.append("the sign is flipped")
        elif abs(ratio - _DEG) < 1e-3 * _DEG or abs(ratio - 1 / _DEG) < 1e-3 / _DEG:
            hints.append("off by the factor 180/π = 57.3: a degrees/radians conversion")
    # (a written 0 means exactly 0: only a slip whose entry is 0 too explains it, not one of 0.03)
    hints += [m.label for m in live if m.label and (x != 0 or abs(m.value[i]) < 1e-12 * p.scale)
              and _close(x, m.value[i], angle, p.scale)
              and not _close(m.value[i], exp, angle, p.scale)
              and abs(_difference(x, m.value[i], angle)) <= abs(_difference(x, exp, angle))]
    return list(dict.fromkeys(hints))


# ---- the quantities and the slips, computed by the package ----------------------------------

def _q(q_deg):
    """`q_deg` checked — (α1°, α2°, l2), finite, within the joint limits — and the same q in radians."""
    q_deg = as_finite(q_deg, "q_deg")
    if q_deg.shape != (3,):
        raise ValueError(f"q_deg must be (α1 in degrees, α2 in degrees, l2), shape (3,), got {q_deg.shape}")
    return q_deg, ARM.check(ARM.from_degrees(q_deg), name=f"q_deg = {_q_text(q_deg, degree='')}")


def _degrees_as_radians(q_deg, value):
    """The slip 'degrees handed to np.cos': `value` is the quantity computed from `q_deg`'s numbers
    read as radians; the hint quotes the student's own numbers."""
    a = next((v for v in q_deg[:2] if v != 0), 90.0)
    hint = (f"degrees were used where radians are needed — numpy's trigonometric functions take radians: "
            f"np.cos({a:g}) is the cosine of {a:g} radians, not of {a:g}°. Convert first: np.radians({a:g}), "
            f"or PS05_ARM.from_degrees({_q_text(q_deg, degree='')}).")
    return Mistake("degrees_as_radians", value, hint, "degrees used as radians")


def _at_start(q_deg, value_at, what, through=""):
    """The slip 'the sheet's value at q0, for another q': `value_at(q)` at the sheet's start, with a hint
    that `what` depends on q (`through`: how); no slip where `q_deg` is that start."""
    if np.allclose(q_deg, sheet.Q0_DEG):
        return []
    hint = (f"that is {what} at the sheet's start q0 = {_q_text(sheet.Q0_DEG)}: it depends on q{through}, so "
            f"work it out anew at q = {_q_text(q_deg)}.")
    return [Mistake("at_start", value_at(sheet.q0()), hint)]


def _per_degree(J):
    """J with its angle columns per degree instead of per radian."""
    return J * np.where(ARM.revolute_mask, 1 / _DEG, 1.0)


_LOCAL = ("the second link points along α1 + α2: α2 is measured from link 1, not from the x axis "
          f"(the chain R(α1)·T({_L1})·R(α2) turns by both angles before T(l2))")
_K_FORMULAS = [f"l2·cos(α1+α2) + {_L1}·cos α1", f"l2·sin(α1+α2) + {_L1}·sin α1"]
_J_FORMULAS = [[f"−l2·sin(α1+α2) − {_L1}·sin α1", "−l2·sin(α1+α2)", "cos(α1+α2)"],
               [f"l2·cos(α1+α2) + {_L1}·cos α1", "l2·cos(α1+α2)", "sin(α1+α2)"]]


def _derivatives(rows):
    """The names ∂row/∂joint of a Jacobian's entries."""
    return [[f"∂{r}/∂{c}" for c in _JOINTS] for r in rows]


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
    K = ARM.position(q)
    a1, a2, l2 = q
    mistakes = [
        _degrees_as_radians(q_deg, ARM.position(q_deg, check_limits=False)),
        Mistake("local_angle", [l2 * np.cos(a2) + L1 * np.cos(a1), l2 * np.sin(a2) + L1 * np.sin(a1)],
                _LOCAL + ".", "α2 used without α1"),
        Mistake("order", [l2 + L1 * np.cos(a2), L1 * np.sin(a2)],
                "the factors were multiplied in the reverse order: in world coordinates the chain is "
                "R(α1)·T(l1)·R(α2)·T(l2)·(0, 0, 1)ᵀ, base first."),
        Mistake("lengths_swapped",
                [L1 * np.cos(a1 + a2) + l2 * np.cos(a1), L1 * np.sin(a1 + a2) + l2 * np.sin(a1)],
                f"l1 and l2 are swapped: the fixed link l1 = {_L1} comes first from the base, the prismatic "
                "l2 second."),
        Mistake("swapped", K[::-1], "x and y are swapped: K(q) = (x_e, y_e)."),
        Mistake("sign", K * [1, -1], "a sign of sin is flipped: R(α) = [[cos α, −sin α], [sin α, cos α]] "
                "turns counter-clockwise for α > 0.", "sign of the sin terms"),
        Mistake("sign", -K, "both signs are flipped."),
        Mistake("homogeneous", np.append(K, 1.0),
                "that is the homogeneous vector (x, y, 1): K(q) is its first two entries."),
        Mistake("pose", ARM.pose(q), "that is the pose (x, y, θ): the position K(q) is only (x, y)."),
        *_at_start(q_deg, ARM.position, "K(q)"),
    ]
    return _judge(answer, Problem(
        f"K(q) at q = {_q_text(q_deg)}", K, ["x_e", "y_e"], "K(q) = (x_e, y_e), two numbers", mistakes,
        formulas=_K_FORMULAS))


def check_jacobian(answer, q_deg=sheet.Q0_DEG):
    r"""Check the Jacobian J(q) = ∂K/∂q (2×3) at `q_deg` = (α1°, α2°, l2).

    Examples
    --------
    >>> check_jacobian([[-18, -8, 0], [0, 0, 1]]).ok
    True
    """
    q_deg, q = _q(q_deg)
    J = ARM.jacobian(q)
    a1, a2, l2 = q
    mistakes = [
        _degrees_as_radians(q_deg, ARM.jacobian(q_deg, check_limits=False)),
        Mistake("per_degree", _per_degree(J),
                "the angle columns are per degree (factor π/180): differentiate with respect to the angle "
                "in radians — the sheet's J, and every step computed with it, is in radians; convert Δq to "
                "degrees only at the end.", "per degree instead of per radian"),
        Mistake("sign", -J, "every sign is flipped: J = ∂K/∂q, not ∂(−K)/∂q (or t − K differentiated)."),
        Mistake("sign", J * [[-1, -1, 1], [1, 1, 1]], "the sign of the x row's angle entries is flipped: "
                "d/dα cos α = −sin α.", "d/dα cos α = −sin α"),
        Mistake("sign", J * [[1, 1, 1], [-1, -1, 1]], "the sign of the y row's angle entries is flipped: "
                "d/dα sin α = +cos α.", "d/dα sin α = +cos α"),
        Mistake("local_angle", [[-L1 * np.sin(a1), -l2 * np.sin(a2), np.cos(a2)],
                                [L1 * np.cos(a1), l2 * np.cos(a2), np.sin(a2)]],
                _LOCAL + ", so both angle columns contain sin(α1+α2), cos(α1+α2).", "α2 used without α1"),
        Mistake("missing_l1", J[:, [1, 1, 2]],
                f"the α1 column misses the fixed link: turning α1 swings link 1 too, which adds "
                f"−{_L1}·sin α1 (x) and {_L1}·cos α1 (y).", f"missing the {_L1}·sin α1 / {_L1}·cos α1 term"),
        Mistake("rows_swapped", J[::-1], "the rows are swapped: row 1 is ∂x/∂q, row 2 is ∂y/∂q."),
        Mistake("transpose", J.T, "that is Jᵀ, the transpose: J has one row per output (x, y) and one column "
                "per joint (α1, α2, l2)."),
        Mistake("pose", ARM.jacobian(q, pose=True), "that is the pose Jacobian, with the θ row (1, 1, 0): "
                "the position Jacobian is its first two rows."),
        Mistake("homogeneous", np.vstack([J, np.zeros(3)]), "the third row comes from the homogeneous 1 (its "
                "derivative is 0): drop it, J has the rows x and y only."),
        *_at_start(q_deg, ARM.jacobian, "J(q)"),
    ]
    return _judge(answer, Problem(
        f"J(q) at q = {_q_text(q_deg)}", J, _derivatives("xy"),
        "J = ∂K/∂q is 2×3, one row per output (x, y), one column per joint (α1, α2, l2)", mistakes,
        formulas=_J_FORMULAS))


def check_pose_jacobian(answer, q_deg=sheet.Q0_DEG):
    r"""Check the pose Jacobian ∂(x, y, θ)/∂q (3×3) at `q_deg`; its det is 10·cos α2.

    Examples
    --------
    >>> check_pose_jacobian([[-18, -8, 0], [0, 0, 1], [1, 1, 0]]).ok
    True
    """
    q_deg, q = _q(q_deg)
    pose_J = ARM.jacobian(q, pose=True)
    J = pose_J[:2]
    det = L1 * np.cos(q[1])
    singular = abs(det) < 1e-9
    note = f"det = {_L1}·cos α2 = {_fmt(0.0 if singular else det)}: " + (
        "singular here (α2 = ±90°), so J⁻¹ does not exist" if singular
        else "invertible here, so Newton can use J⁻¹")
    theta_depends = "θ = α1 + α2 depends on both angles: the row is (1, 1, 0)."
    mistakes = [
        Mistake("prismatic_turns", np.vstack([J, [1, 1, 1]]), "the prismatic joint does not turn the "
                "end-effector: θ = α1 + α2, so ∂θ/∂l2 = 0 — the row is (1, 1, 0).", "l2 does not change θ"),
        Mistake("theta_row", np.vstack([J, [1, 0, 0]]), theta_depends),
        Mistake("theta_row", np.vstack([J, [0, 1, 0]]), theta_depends),
        Mistake("homogeneous", np.vstack([J, [0, 0, 0]]),
                "the third row is ∂θ/∂q = (1, 1, 0), not the homogeneous coordinate's zero row."),
        Mistake("per_degree", np.vstack([J, [_DEG, _DEG, 0]]), "the θ row is in degrees per radian: θ and "
                "the angles share a unit, so ∂θ/∂α1 = ∂θ/∂α2 = 1."),
        _degrees_as_radians(q_deg, ARM.jacobian(q_deg, pose=True, check_limits=False)),
        Mistake("transpose", pose_J.T, "that is the transpose: rows are the outputs (x, y, θ), columns the "
                "joints (α1, α2, l2).", "transposed", whole=True),
        Mistake("sign", -pose_J, "every sign is flipped."),
        Mistake("rows_swapped", pose_J[[1, 0, 2]], "the x and y rows are swapped: the rows are ∂x/∂q, ∂y/∂q, "
                "∂θ/∂q, in that order."),
        Mistake("rows_order", pose_J[[2, 0, 1]], "the θ row comes first here: the rows are ∂x/∂q, ∂y/∂q, "
                "∂θ/∂q, in the order of the pose (x, y, θ)."),
        Mistake("position_only", J,
                "that is the position Jacobian (2×3); the pose adds the row ∂θ/∂q = (1, 1, 0)."),
        *_at_start(q_deg, partial(ARM.jacobian, pose=True), "the pose Jacobian"),
    ]
    formulas = _J_FORMULAS + [["∂(α1 + α2)/∂α1", "∂(α1 + α2)/∂α2", "∂(α1 + α2)/∂l2"]]
    return _judge(answer, Problem(
        f"pose Jacobian at q = {_q_text(q_deg)}", pose_J, _derivatives("xyθ"),
        "∂(x, y, θ)/∂q is 3×3: rows x, y, θ; columns α1, α2, l2", mistakes, formulas=formulas, note=note))


def _right_inverse_test(J, a):
    """The test a student can run on an answer `a` for J⁺: J·a must be the 2×2 identity."""
    return (f"a test you can run yourself: J·(your J⁺) = {_fmt(_clean(J @ a, 1.0).round(4))}; "
            "for the right J⁺ it is the 2×2 identity (JJ⁺ = I, the right inverse's defining property).")


def _printed_pinvs():
    """The worked solution's two printed J⁺(q0) as mistakes: the right formula's early rounding, and
    the SVD route's digits, from V rounded to three decimals."""
    printed, by_svd = sheet.PRINTED["J_pinv_right"], sheet.PRINTED["J_pinv_svd"]
    return [
        Mistake("sheet", printed.value, "these are the worked solution's printed digits, where its hand "
                f"arithmetic slipped: {printed.slip}.", "the worked solution's slipped digit"),
        Mistake("sheet_svd", by_svd.value, "these are the worked solution's SVD-route digits: it rounded V "
                "to three decimals before multiplying, which moves the fifth decimal; at full precision "
                "the entries are −18/388 = −0.046392 and −8/388 = −0.020619.",
                "the worked solution's SVD digits"),
    ]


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
    P = pinv.right(J)
    G = J @ J.T
    mistakes = [
        _degrees_as_radians(q_deg, pinv.svd(ARM.jacobian(q_deg, check_limits=False)).pinv),
        Mistake("transpose_only", J.T, "that is Jᵀ, the transpose — gradient descent's direction, not the "
                "pseudo-inverse. J⁺ = Jᵀ(JJᵀ)⁻¹ also needs the inverse Gram matrix."),
        Mistake("not_inverted", J.T @ G, "that is Jᵀ(JJᵀ), without the inverse: J⁺ = Jᵀ(JJᵀ)⁻¹."),
        Mistake("per_degree", pinv.svd(_per_degree(J)).pinv, "that is the pseudo-inverse of J per degree. "
                "Work in radians: the pseudo-inverse picks the smallest step, and what 'smallest' means "
                "depends on the units."),
        Mistake("sign", -P, "every sign is flipped."),
        Mistake("transpose", P.T, "that is (J⁺)ᵀ = (JJᵀ)⁻¹J: the inverse goes on the right, J⁺ = Jᵀ(JJᵀ)⁻¹, "
                "which is 3×2 (one row per joint)."),
        Mistake("J_itself", J, "that is J itself (2×3); J⁺ is 3×2."),
        Mistake("JJt", G, "that is JJᵀ, the Gram matrix: J⁺ = Jᵀ(JJᵀ)⁻¹ still needs its inverse and Jᵀ in "
                "front."),
        Mistake("JJt_inverse", np.linalg.inv(G), "that is (JJᵀ)⁻¹: multiply by Jᵀ from the left, "
                "J⁺ = Jᵀ(JJᵀ)⁻¹."),
        Mistake("identity", np.eye(2),
                "that is JJ⁺ = I (2×2), the right inverse's defining property, not J⁺ itself."),
        Mistake("JtJ", J.T @ J, "that is JᵀJ, the left pseudo-inverse's Gram matrix. For this wide 2×3 J it "
                "is 3×3 of rank 2 — singular, so (JᵀJ)⁻¹ does not exist. Use JJᵀ (2×2, invertible): "
                "J⁺ = Jᵀ(JJᵀ)⁻¹."),
        Mistake("projector", P @ J,
                "that is J⁺J, the projector onto the row space of J (3×3); J⁺ itself is 3×2."),
        *_at_start(q_deg, lambda q0: pinv.right(ARM.jacobian(q0)), "J⁺(q)"),
    ]
    if np.allclose(q_deg, sheet.Q0_DEG) and sheet.as_printed():     # printed digits: at the sheet's q0 only
        mistakes = _printed_pinvs() + mistakes
    return _judge(answer, Problem(
        f"J⁺(q) at q = {_q_text(q_deg)}", P, [[f"[{r}, e_{c}]" for c in "xy"] for r in _JOINTS],
        "J⁺ = Jᵀ(JJᵀ)⁻¹ is 3×2: one row per joint (α1, α2, l2), one column per error component (x, y)",
        mistakes, min_decimals=4, test=partial(_right_inverse_test, J),
        huge_note="that is what inverting a (nearly) singular matrix gives. For this wide J, JᵀJ (3×3) is "
                  "singular; the Gram matrix to invert is JJᵀ (2×2)."))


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
    t = as_position(target)
    e = ik.error(t, ARM.position(q))
    g = ik.gradient(ARM, t, q)
    mistakes = [
        Mistake("sign", -g, "the sign is flipped: that is Jᵀ(t − K) = −∇E, the downhill direction gradient "
                "descent steps along. The gradient itself points uphill: ∇E = −Jᵀ(t − K(q)) (the minus comes "
                "from differentiating t − K).", "the sign is flipped"),
        Mistake("factor_two", 2 * g,
                "that is 2∇E: E = ½‖t − K‖² carries the ½ so that the 2 from the square cancels."),
        _degrees_as_radians(q_deg, ik.gradient(ARM, t, q_deg)),
        Mistake("per_degree", _per_degree(g), "the angle entries are per degree (factor π/180): the gradient "
                "is with respect to the angles in radians.", "per degree instead of per radian"),
        Mistake("error_only", e,
                "that is the error e = t − K(q) (2 entries); ∇E has one entry per joint: ∇E = −Jᵀe."),
        Mistake("error_only", -e,
                "that is K(q) − t (2 entries); ∇E has one entry per joint: ∇E = −Jᵀ(t − K)."),
        Mistake("value", ik.error_function(ARM, t, q),
                "that is E(q) itself, a number; its gradient has one entry per joint."),
        *_at_start(q_deg, partial(ik.gradient, ARM, t), "∇E", " through J(q) and e = t − K(q)"),
    ]
    return _judge(answer, Problem(
        f"∇E(q) at q = {_q_text(q_deg)}, t = ({t[0]:g}, {t[1]:g})", g, [f"∂E/∂{j}" for j in _JOINTS],
        "∇E has one entry per joint: (∂E/∂α1, ∂E/∂α2, ∂E/∂l2)", mistakes,
        formulas=[f"−(column {j} of J)·(t − K)" for j in _JOINTS]))


def _first_step(alpha):
    """What a first step from the sheet's start is computed from: α, checked, and the start q0
    (radians, and degrees as printed), J(q0) and e = t − K(q0) for the sheet's target t.

    α is a number in (0, 10]: beyond that q(1)'s angles run round many turns, and at α = 1e12 not
    even their degrees modulo 360 survive in floating point.
    """
    alpha = positive(alpha, "alpha")
    if alpha > 10:
        raise ValueError(f"alpha must be at most 10 for a step checked by hand, got {alpha:g}")
    q0 = sheet.q0()
    return alpha, q0, np.asarray(sheet.Q0_DEG), ARM.jacobian(q0), ik.error(sheet.TARGET, ARM.position(q0))


def _step_problem(method, dq, alpha, sheet_alpha, mistakes):
    """The problem 'the first iterate q(1) = q0 + α·Δq from the sheet's start' of `method` (its name,
    as the title says it: "Newton's q(1) with α = 0.1"), in degrees (angles modulo 360); a step that
    leaves the limits may also be given clipped, as the package's solver does. Besides the method's
    own `mistakes`: q(1) left in radians, the step alone (with or without α), and the sheet's α used
    for another."""
    q1, decimals = sheet.q0() + alpha * dq, 2
    exp = ARM.to_degrees(q1)
    mistakes = mistakes + [
        Mistake("radians", q1, "that is q(1) with its angles in radians: give them in degrees (·180/π), as "
                "the sheet does.", "in radians, not degrees"),
        Mistake("step_only", ARM.to_degrees(alpha * dq), "that is the step α·Δq (angles in degrees): q(1) "
                f"adds it to q0 = {_q_text(sheet.Q0_DEG)}."),
        Mistake("step_only", ARM.to_degrees(dq), "that is Δq itself (angles in degrees): q(1) = q0 + α·Δq."),
    ]
    if alpha != sheet_alpha:
        mistakes.append(Mistake("sheet_alpha", ARM.to_degrees(sheet.q0() + sheet_alpha * dq),
                                f"that is q(1) with the sheet's α = {sheet_alpha:g}; this check asks for "
                                f"α = {alpha:g}.", f"α = {sheet_alpha:g} used"))
    accepted, note = [], "angles are compared modulo 360°"
    clipped = ARM.clip(q1)
    if not np.array_equal(clipped, q1):
        accepted.append((ARM.to_degrees(clipped), f"clipped into the limits l2 ∈ {L2_LIMITS_TEXT}, as the "
                         f"package's solver does (unclipped: {_fmt(exp, decimals + 3)})"))
        note = (f"unclipped, l2 = {_fmt(exp[2])} leaves {L2_LIMITS_TEXT}, and the package's solver clips it "
                "to the limit")
    return Problem(f"{method}'s q(1) with α = {alpha:g}", exp, ["α1 (°)", "α2 (°)", "l2"],
                   "q(1) = (α1 in degrees, α2 in degrees, l2), three numbers", mistakes,
                   min_decimals=decimals, angle=ARM.revolute_mask.copy(), accepted=accepted, note=note)


def _l2_step_sign(q0, alpha, dq, how):
    """The slip 'Δl2 with the wrong sign' in q(1) = q0 + α·Δq; `how` says what Δl2 is made of, e.g.
    ``"(third row of J⁺)·e = [0, 1]·[5, -8]"``."""
    l2, clipped = q0[2] + alpha * dq[2], ARM.clip(q0 + alpha * dq)[2]      # q(1)'s l2, and within its limits
    return Mistake("step_sign", ARM.to_degrees(q0 + alpha * dq * np.where(ARM.revolute_mask, 1, -1)),
                   f"the l2 step has the wrong sign: Δl2 = {how} = {_fmt(dq[2])}, so l2 "
                   f"{'shrinks' if dq[2] < 0 else 'grows'} to {_fmt(q0[2])} {'−' if dq[2] < 0 else '+'} "
                   f"{_fmt(abs(alpha * dq[2]))} = {_fmt(l2)}"
                   + (f", which the limits clip to {_fmt(clipped)}." if clipped != l2 else "."),
                   "Δl2 has the wrong sign")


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
    alpha, q0, q0_deg, J, e = _first_step(alpha)
    P = pinv.right(J)
    dq, printed = P @ e, sheet.PRINTED["newton_q1"]
    mistakes = [
        Mistake("radians_into_degrees", q0_deg + alpha * dq, "the step in radians was added to angles in "
                "degrees: convert Δα with ·180/π first (Δq = J⁺e has its angles in radians).",
                "a radian step added to degrees"),
        _l2_step_sign(q0, alpha, dq, f"(third row of J⁺)·e = {_fmt(_clean(P[2], 1.0))}·{_fmt(e)}"),
        Mistake("error_sign", ARM.to_degrees(q0 - alpha * dq), "the step goes the wrong way: the error is "
                "e = t − K(q), target minus where the tip is; K(q) − t steps away from the target.",
                "wrong sign of e", whole=True),
        Mistake("no_alpha", ARM.to_degrees(q0 + dq),
                f"that is the full step, α = 1: q(1) = q0 + α·Δq with α = {alpha:g}."),
        Mistake("gradient", ARM.to_degrees(q0 + alpha * J.T @ e), "that is a gradient-descent step (Jᵀe); "
                "Newton's step uses the pseudo-inverse, Δq = J⁺e."),
        Mistake("per_degree", q0_deg + alpha * pinv.svd(_per_degree(J)).pinv @ e, "the step was computed "
                "with J per degree. The pseudo-inverse picks the smallest step, and 'smallest' depends on "
                "the units: work in radians and convert Δq at the end."),
    ]
    if alpha == sheet.ALPHA_NEWTON and sheet.as_printed():     # its printed q(1): for its own givens only
        mistakes.insert(0, Mistake("sheet", printed.value, "that is the worked solution's printed q(1), "
                                   f"which holds two slips: {printed.slip}.",
                                   "the worked solution's printed value, a slip"))
    return _judge(answer_q1_deg, _step_problem("Newton", dq, alpha, sheet.ALPHA_NEWTON, mistakes))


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
    alpha, q0, q0_deg, J, e = _first_step(alpha)
    g = J.T @ e                                   # −∇E
    step = f"{alpha * g[0]:g} rad = {np.degrees(alpha * g[0]):.2f}°".replace("-", "−")     # Δα1
    mistakes = [
        Mistake("radians_into_degrees", q0_deg + alpha * g, "the step in radians was added to angles in "
                f"degrees: convert Δα with ·180/π first ({step}).", "a radian step added to degrees"),
        _l2_step_sign(q0, alpha, g, f"(third column of J)·e = {_fmt(_clean(J[:, 2], 1.0))}·{_fmt(e)}"),
        Mistake("uphill", ARM.to_degrees(q0 - alpha * g), "that step goes uphill, along +∇E: descent "
                "subtracts the gradient, q(1) = q0 − α∇E = q0 + αJᵀ(t − K).", "uphill: the sign of ∇E",
                whole=True),
        Mistake("no_alpha", ARM.to_degrees(q0 + g),
                f"that is the full step, α = 1: q(1) = q0 + α·Jᵀe with α = {alpha:g}."),
        Mistake("newton", ARM.to_degrees(q0 + alpha * pinv.right(J) @ e),
                "that is a Newton step (J⁺e); gradient descent uses the transpose, Δq = Jᵀe."),
        Mistake("per_degree", q0_deg + alpha * _per_degree(J).T @ e,
                "the step was computed with J per degree; work in radians and convert Δq at the end."),
    ]
    return _judge(answer_q1_deg, _step_problem("gradient descent", g, alpha, sheet.ALPHA_GRADIENT, mistakes))
