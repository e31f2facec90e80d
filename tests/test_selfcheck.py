"""The students' self-checks: right answers pass, typical slips are named, bad input is explained."""

import numpy as np
import pytest
import sympy as sp

from planar_arm import PS05_ARM, ik, pinv, sheet
from planar_arm.selfcheck import (CheckResult, check_gradient, check_gradient_step, check_jacobian,
                                  check_newton_step, check_pinv, check_pose_jacobian, check_position)

CONFIGS = [(90, 0, 8), (30, 45, 7), (-120, 150, 5), (10, -80, 10)]


def q(q_deg):
    return PS05_ARM.from_degrees(q_deg)


def newton_q1(alpha=0.1):
    q0 = sheet.q0()
    J = PS05_ARM.jacobian(q0)
    return PS05_ARM.to_degrees(q0 + alpha * pinv.right(J) @ (np.array(sheet.TARGET) - PS05_ARM.position(q0)))


def gradient_q1(alpha=0.01):
    q0 = sheet.q0()
    return PS05_ARM.to_degrees(q0 - alpha * ik.gradient(PS05_ARM, sheet.TARGET, q0))


def assert_names(result, *words):
    text = str(result)
    assert not result.ok, text
    for w in words:
        assert w in text, f"{w!r} not in:\n{text}"


# ---- right answers pass ----------------------------------------------------------------------

@pytest.mark.parametrize("q_deg", CONFIGS)
def test_right_answers_pass_at_many_configurations(q_deg):
    x = q(q_deg)
    assert check_position(PS05_ARM.position(x), q_deg).ok
    assert check_jacobian(PS05_ARM.jacobian(x), q_deg).ok
    assert check_pose_jacobian(PS05_ARM.jacobian(x, pose=True), q_deg).ok
    assert check_pinv(pinv.right(PS05_ARM.jacobian(x)), q_deg).ok
    assert check_gradient(ik.gradient(PS05_ARM, sheet.TARGET, x), q_deg).ok


def test_the_sheets_right_numbers_pass():
    assert check_position([0, 18]).ok
    assert check_jacobian([[-18, -8, 0], [0, 0, 1]]).ok
    assert check_pose_jacobian([[-18, -8, 0], [0, 0, 1], [1, 1, 0]]).ok
    assert check_pinv([[-0.04639, 0], [-0.02062, 0], [0, 1]]).ok     # the SVD route's digits (rounded)
    assert check_gradient([90, 40, 8]).ok
    assert check_gradient_step([38.43, 337.08, 7.92]).ok


def test_newton_step_accepts_angles_modulo_360_and_rounding():
    assert check_newton_step(newton_q1()).ok
    assert check_newton_step([88.671, -0.591, 7.2]).ok
    assert check_newton_step([88.671, 359.409, 7.2]).ok
    assert check_newton_step([88.671 + 360, 359.409 - 720, 7.2]).ok
    assert check_newton_step(newton_q1(0.5), alpha=0.5).ok
    assert not check_newton_step(newton_q1(0.5)).ok            # the default α is the sheet's 0.1


def test_gradient_step_accepts_other_alphas():
    assert check_gradient_step(gradient_q1(0.001), alpha=0.001).ok
    assert check_gradient_step(gradient_q1()).ok


@pytest.mark.parametrize("check, q1, alpha", [(check_gradient_step, gradient_q1, 5.0),
                                               (check_gradient_step, gradient_q1, 10.0)])
def test_a_large_step_is_judged_as_finely_as_a_small_one(check, q1, alpha):
    # q(1)'s angles run to thousands of degrees; a tolerance relative to that size once let
    # 0.3° off pass.  Angles count modulo 360, so their relative tolerance is measured against
    # a turn at most.
    right = np.round(q1(alpha), 3)
    assert abs(right[0]) > 5000
    assert check(right, alpha=alpha).ok
    assert not check(right + [0.3, 0, 0], alpha=alpha).ok
    assert not check(right + [0, 0.01, 0], alpha=alpha).ok
    assert not check([0, 0, 8], alpha=alpha).ok
    turned = right.copy()
    turned[:2] = (turned[:2] + 180) % 360 - 180
    assert check(turned, alpha=alpha).ok


def test_a_step_that_leaves_the_limits_may_be_given_clipped_or_not():
    raw = newton_q1(1.0)                                        # l2 = 8 − 8 = 0, outside [5, 10]
    assert raw[2] == pytest.approx(0.0)
    clipped = raw.copy()
    clipped[2] = 5.0
    assert check_newton_step(raw, alpha=1.0).ok
    r = check_newton_step(clipped, alpha=1.0)
    assert r.ok and "clipped" in str(r)


def test_column_vectors_and_sympy_matrices_are_read():
    assert check_position([[0], [18]]).ok
    assert check_gradient(np.array([[90, 40, 8]])).ok
    assert check_jacobian(sp.Matrix([[-18, -8, 0], [0, 0, 1]])).ok


def test_precision_is_judged_as_written():
    assert check_pinv([[-0.0464, 0], [-0.0206, 0], [0, 1]]).ok          # 4 decimals, correctly rounded
    r = check_pinv([[-0.05, 0], [-0.02, 0], [0, 1]])                     # too coarse
    assert_names(r, "at least 4 decimals")
    assert r.slips == ("precision",)
    r = check_pinv([[-0.04637, 0], [-0.02062, 0], [0, 1]])               # 5 decimals, the fifth off
    assert_names(r, "[α1, e_x]", "-0.0463918")


def test_rounded_intermediates_are_named_kindly():
    J = PS05_ARM.jacobian(np.array([1.5708, 0.0, 8.0]))                  # π/2 rounded
    r = check_jacobian(J)
    assert_names(r, "nearly right", "1.5708")
    assert "rounding" in r.slips


# ---- typical slips are diagnosed ------------------------------------------------------------------

def test_position_slips():
    deg_as_rad = PS05_ARM.position(np.array([90.0, 0.0, 8.0]))
    assert_names(check_position(deg_as_rad), "degrees", "radians", "np.radians")
    a1, a2, l2 = q((30, 45, 8))
    local = [l2 * np.cos(a2) + 10 * np.cos(a1), l2 * np.sin(a2) + 10 * np.sin(a1)]
    assert_names(check_position(local, (30, 45, 8)), "α1 + α2")
    assert_names(check_position([18, 0]), "swapped", "reverse order")       # at q0 both readings fit
    assert_names(check_position(PS05_ARM.position(q((30, 45, 8)))[::-1], (30, 45, 8)), "swapped")
    assert_names(check_position([0, 18, 1]), "homogeneous")
    assert_names(check_position(PS05_ARM.pose(q((30, 45, 8))), (30, 45, 8)), "pose")
    assert check_position([0, 18, 1]).slips == ("homogeneous", "shape")


def test_position_names_the_entry_that_is_off():
    r = check_position([0, 17])
    assert_names(r, "y_e", "17", "18", "l2·sin(α1+α2) + 10·sin α1")
    assert "x_e" not in str(r)


@pytest.mark.parametrize("q_deg", [(90, 0, 8), (30, 45, 7)])
def test_jacobian_slips(q_deg):
    x = q(q_deg)
    J = PS05_ARM.jacobian(x)
    assert_names(check_jacobian(J.T, q_deg), "transpose", "one row per output")
    assert_names(check_jacobian(-J, q_deg), "sign")
    assert_names(check_jacobian(PS05_ARM.jacobian(np.asarray(q_deg, float), check_limits=False), q_deg),
                 "degrees", "radians")
    assert_names(check_jacobian(J * [np.pi / 180, np.pi / 180, 1], q_deg), "per degree")
    assert_names(check_jacobian(PS05_ARM.jacobian(x, pose=True), q_deg), "pose Jacobian")
    assert check_jacobian(J.T, q_deg).slips[0] == "transpose"
    assert check_jacobian(-J, q_deg).slips == ("sign",)


def test_jacobian_single_sign_and_missing_term():
    r = check_jacobian([[-18, 8, 0], [0, 0, 1]])
    assert_names(r, "∂x/∂α2", "sign is flipped", "−l2·sin(α1+α2)")
    J = PS05_ARM.jacobian(q((30, 45, 7)))
    no_l1 = J.copy()
    no_l1[:, 0] = J[:, 1]
    assert_names(check_jacobian(no_l1, (30, 45, 7)), "10·sin α1", "fixed link")


def test_pinv_slips():
    J = PS05_ARM.jacobian(sheet.q0())
    P = pinv.right(J)
    r = check_pinv(J.T @ J)
    assert_names(r, "JᵀJ", "singular", "JJᵀ")
    assert r.slips[0] == "JtJ"
    assert_names(check_pinv(J @ J.T), "JJᵀ", "Gram")
    assert_names(check_pinv(np.linalg.inv(J @ J.T)), "(JJᵀ)⁻¹", "Jᵀ from the left")
    assert_names(check_pinv(P.T), "(J⁺)ᵀ", "3×2")
    assert_names(check_pinv(J.T), "Jᵀ", "not the pseudo-inverse")
    assert_names(check_pinv(J), "J itself")
    assert_names(check_pinv(-P), "sign")
    assert_names(check_pinv(P @ J), "projector")


def test_pinv_sheet_slip_is_recognised():
    r = check_pinv(sheet.PRINTED["J_pinv_right"].value)
    assert_names(r, "worked solution", "−18/388 = −0.046392")
    assert r.slips == ("sheet",)


def test_pinv_from_a_singular_inverse_is_explained():
    J = PS05_ARM.jacobian(q((30, 45, 7)))
    garbage = np.linalg.inv(J.T @ J) @ J.T           # JᵀJ is singular: the "inverse" is round-off noise
    r = check_pinv(garbage, (30, 45, 7))
    assert_names(r, "J·(your J⁺)", "identity")
    assert_names(check_pinv(1e9 * pinv.right(PS05_ARM.jacobian(sheet.q0()))), "huge", "singular", "JJᵀ")


def test_newton_slips():
    r = check_newton_step(sheet.PRINTED["newton_q1"].value)
    assert_names(r, "worked solution", "359.409", "7.2")
    assert r.slips == ("sheet",)
    assert_names(check_newton_step([88.671, 359.409, 8.8]), "wrong sign", "7.2")
    q0_deg = np.array(sheet.Q0_DEG)
    q0 = sheet.q0()
    J = PS05_ARM.jacobian(q0)
    dq = pinv.right(J) @ (np.array(sheet.TARGET) - PS05_ARM.position(q0))
    r = check_newton_step(q0_deg + 0.1 * dq)
    assert_names(r, "radians", "degrees", "180/π")
    assert r.slips == ("radians_into_degrees",)
    assert_names(check_newton_step(PS05_ARM.to_degrees(q0 - 0.1 * dq)), "t − K(q)")
    assert_names(check_newton_step(PS05_ARM.to_degrees(q0 + 0.1 * J.T @ (np.array(sheet.TARGET)
                                                                         - PS05_ARM.position(q0)))),
                 "gradient-descent")


def test_gradient_slips():
    g = ik.gradient(PS05_ARM, sheet.TARGET, sheet.q0())
    r = check_gradient(-g)
    assert_names(r, "−∇E", "sign", "uphill")
    assert r.slips == ("sign",)
    assert_names(check_gradient(2 * g), "½")
    assert_names(check_gradient([5, -8]), "error", "one entry per joint")
    assert_names(check_gradient(44.5), "E(q) itself")
    x = np.array([30.0, 45.0, 7.0])
    assert_names(check_gradient(ik.gradient(PS05_ARM, sheet.TARGET, x), tuple(x)), "degrees", "radians")


def test_gradient_step_slips():
    q0_deg = np.array(sheet.Q0_DEG)
    g = -ik.gradient(PS05_ARM, sheet.TARGET, sheet.q0())
    r = check_gradient_step(q0_deg + 0.01 * g)
    assert_names(r, "radians", "degrees")
    assert r.slips == ("radians_into_degrees",)
    assert_names(check_gradient_step(PS05_ARM.to_degrees(sheet.q0() - 0.01 * g)), "uphill")
    assert_names(check_gradient_step(PS05_ARM.to_degrees(sheet.q0() + g)), "full step")


def test_pose_jacobian_slips_and_determinant():
    Jp = PS05_ARM.jacobian(sheet.q0(), pose=True)
    wrong = Jp.copy()
    wrong[2, 2] = 1
    assert_names(check_pose_jacobian(wrong), "prismatic", "∂θ/∂l2 = 0")
    assert_names(check_pose_jacobian(Jp[:2]), "position Jacobian", "(1, 1, 0)")
    assert "det = 10·cos α2 = 10" in str(check_pose_jacobian(Jp))
    singular = check_pose_jacobian(PS05_ARM.jacobian(q((10, 90, 6)), pose=True), (10, 90, 6))
    assert singular.ok and "singular" in str(singular)
    x = q((30, 45, 7))
    assert_names(check_pose_jacobian(PS05_ARM.jacobian(x, pose=True).T, (30, 45, 7)), "transpose")


# ---- malformed answers give a message, not an exception ----------------------------------------

SELF_REFERENCE = []
SELF_REFERENCE.append(SELF_REFERENCE)
CHECKS = [check_position, check_jacobian, check_pinv, check_gradient, check_pose_jacobian]
STEPS = [check_newton_step, check_gradient_step]


@pytest.mark.parametrize("check", CHECKS + STEPS, ids=lambda f: f.__name__)
@pytest.mark.parametrize("answer, words", [
    (None, ["no answer"]),
    ("eighteen", ["could not read"]),
    ([[1, 2], [3]], ["different lengths"]),
    (np.full(7, np.nan), ["NaN"]),
    ([1.0, 2.0, 3.0, 4.0, 5.0], ["shape"]),
    (sp.Matrix([[sp.Symbol("x"), 1]]), ["symbols"]),
    ({"x": 1}, ["could not read"]),
    (np.array([0 + 5j, 18 - 3j, 1j]), ["complex"]),         # numpy would drop the imaginary parts
    (SELF_REFERENCE, ["could not read", "recursion"]),
])
def test_malformed_answers_are_explained(check, answer, words):
    r = check(answer)
    assert isinstance(r, CheckResult)
    assert_names(r, *words)


@pytest.mark.parametrize("check", CHECKS, ids=lambda f: f.__name__)
def test_nan_in_the_right_shape_names_the_entry(check):
    good = check(None).expected.copy()
    good.flat[0] = np.inf
    r = check(good)
    assert_names(r, "inf")
    assert r.slips == ("nan",)


def test_a_wrong_shape_with_the_right_numbers_says_so():
    assert_names(check_jacobian([-18, -8, 0, 0, 0, 1]), "shape (6,)", "numbers are right")
    assert_names(check_jacobian(np.zeros((4, 4))), "shape (4, 4)", "2×3")


def test_bad_configurations_raise_clearly():
    with pytest.raises(ValueError, match="l2 = 12 is outside its limits"):
        check_jacobian([[0, 0, 0], [0, 0, 0]], (0, 0, 12))
    with pytest.raises(ValueError, match="shape"):
        check_position([0, 18], (90, 0))


# ---- the result reads well ------------------------------------------------------------------------

def test_result_text_and_html():
    right, wrong = check_jacobian([[-18, -8, 0], [0, 0, 1]]), check_jacobian([[-18, 8, 0], [0, 0, 1]])
    assert str(right).startswith("✔ Right: J(q) at q = (90°, 0°, 8)")
    assert str(wrong).startswith("✘ Not yet")
    assert repr(wrong) == str(wrong)
    html = wrong._repr_html_()
    assert "Not yet" in html and "<li>" in html and "∂x/∂α2" in html
    script = check_position("<script>")
    assert "<script" not in script.message or "&lt;script" in script._repr_html_()


# ---- whole messages, word for word ----------------------------------------------------------------
# What a student reads is the behaviour: these texts were produced before selfcheck was rewritten
# as problems-as-data with one judge, and a refactoring must leave them unchanged. Changed on purpose
# since: right values shown to three decimals more than asked for (6 significant digits invited
# rounding twice), and a Newton q(1) for the sheet's α = 0.1 named as such when another α is asked.

P0 = pinv.right(PS05_ARM.jacobian(sheet.q0()))
MESSAGES = [
    (check_jacobian, [[-18, 8, 0], [0, 0, 1]], {},
     "✘ Not yet: J(q) at q = (90°, 0°, 8)\n"
     "  • ∂x/∂α2: you have 8, the right value is -8 = −l2·sin(α1+α2) "
     "(the sign is flipped; d/dα cos α = −sin α)."),
    (check_position, [0, 18, 1], {},
     "✘ Not yet: K(q) at q = (90°, 0°, 8)\n"
     "  • that is the homogeneous vector (x, y, 1): K(q) is its first two entries.\n"
     "  • expected shape (2,): K(q) = (x_e, y_e), two numbers"),
    (check_pinv, [[-0.05, 0], [-0.02, 0], [0, 1]], {},
     "✘ Not yet: J⁺(q) at q = (90°, 0°, 8)\n"
     "  • rounded correctly, but too coarsely: give at least 4 decimals (the right value is "
     "[[-0.0463918, 0], [-0.0206186, 0], [0, 1]])."),
    (check_pinv, 1e9 * P0, {},
     "✘ Not yet: J⁺(q) at q = (90°, 0°, 8)\n"
     "  • some entries are huge (up to 1e+09): that is what inverting a (nearly) singular matrix gives. "
     "For this wide J, JᵀJ (3×3) is singular; the Gram matrix to invert is JJᵀ (2×2).\n"
     "  • [α1, e_x]: you have -4.63918e+07, the right value is -0.0463918.\n"
     "  • [α1, e_y]: you have 2.84068e-09, the right value is 0.\n"
     "  • [α2, e_x]: you have -2.06186e+07, the right value is -0.0206186.\n"
     "  • [α2, e_y]: you have 1.26252e-09, the right value is 0.\n"
     "  • [l2, e_x]: you have 6.12323e-08, the right value is 0.\n"
     "  • [l2, e_y]: you have 1e+09, the right value is 1.\n"
     "  • a test you can run yourself: J·(your J⁺) = [[1e+09, 0], [0, 1e+09]]; for the right J⁺ it is "
     "the 2×2 identity (JJ⁺ = I, the right inverse's defining property)."),
    (check_pose_jacobian, PS05_ARM.jacobian(q((10, 90, 6)), pose=True), {"q_deg": (10, 90, 6)},
     "✔ Right: pose Jacobian at q = (10°, 90°, 6)\n"
     "  • it agrees with the exact value [[-7.645328, -5.908847, -0.173648], [8.806188, -1.041889, 0.984808], "
     "[1, 1, 0]] at the precision you wrote; det = 10·cos α2 = 0: singular here (α2 = ±90°), so J⁻¹ does "
     "not exist."),
    (check_newton_step, [88.67, -0.59, 0.0], {"alpha": 1.0},
     "✘ Not yet: Newton's q(1) with α = 1\n"
     "  • α1 (°): you have 88.67, the right value is 76.70974 (α = 0.1 used).\n"
     "  • α2 (°): you have -0.59, the right value is -5.90678 (α = 0.1 used)."),
    (check_newton_step, [76.71, 354.093, 5], {"alpha": 1.0},
     "✔ Right: Newton's q(1) with α = 1\n"
     "  • it agrees with the exact value [76.70974, 354.09322, 5] at the precision you wrote; clipped into "
     "the limits l2 ∈ [5, 10], as the package's solver does (unclipped: [76.70974, -5.90678, 0])."),
    (check_gradient, [90, 40, np.nan], {},
     "✘ Not yet: ∇E(q) at q = (90°, 0°, 8), t = (5, 10)\n"
     "  • the answer contains NaN at ∂E/∂l2. NaN comes from 0/0 or from an undefined value (e.g. np.nan, "
     "or arccos of a number outside [−1, 1]); inf from dividing by zero, e.g. inverting a singular matrix. "
     "Every entry of the right answer is a finite number."),
    (check_gradient_step, "eighteen", {},
     "✘ Not yet: gradient descent's q(1) with α = 0.01\n"
     "  • could not read the answer as numbers: it is a str (could not convert string to float: 'eighteen')\n"
     "  • expected shape (3,): q(1) = (α1 in degrees, α2 in degrees, l2), three numbers"),
]


@pytest.mark.parametrize("check, answer, kwargs, message", MESSAGES,
                         ids=[f"{c.__name__}-{i}" for i, (c, *_) in enumerate(MESSAGES)])
def test_messages_read_word_for_word(check, answer, kwargs, message):
    assert check(answer, **kwargs).message == message


def test_html_escapes_and_colours():
    html = check_newton_step([76.71, -5.907, 5], alpha=1.0)._repr_html_()
    assert html == ('<div style="border-left: 4px solid #2e7d32; padding: 4px 10px; margin: 4px 0">'
                    '<b style="color: #2e7d32">✔ Right: Newton&#x27;s q(1) with α = 1</b>'
                    '<ul style="margin: 4px 0"><li>it agrees with the exact value [76.70974, -5.90678, 5] '
                    'at the precision you wrote; clipped into the limits l2 ∈ [5, 10], as the '
                    'package&#x27;s solver does (unclipped: [76.70974, -5.90678, 0]).</li></ul></div>')


# ---- answers as students hand them in, found by a student's probing ----------------------------------
def test_a_sympy_or_float32_answer_counts_with_the_digits_it_shows():
    """sp.N(x, 3) shows −0.0464 but holds −0.0463943…; float32 holds −0.04639999…: both were 'wrong'."""
    assert check_pinv(sp.N(sp.Matrix(P0), 3)).ok
    assert check_pinv(np.float32([[-0.0464, 0], [-0.0206, 0], [0, 1]])).ok
    K = sp.Matrix(PS05_ARM.position(q((30, 45, 7))))
    assert check_position(K.applyfunc(lambda v: round(v, 3)), (30, 45, 7)).ok
    assert check_pinv(np.float32([[-0.04644, 0], [-0.02064, 0], [0, 1]])).slips == ("sheet",)
    assert not check_position(sp.N(K, 2), (30, 45, 7)).ok          # 10, 12: two significant digits


def test_a_jacobian_computed_in_float32_is_right():
    # cos 90° in float32 is −4.4e-8 (and 8 cos 90° + 10 cos 90° is −7.9e-7): float32's round-off, not a
    # slip; the answer was judged 'nearly right … did you round an intermediate result?'
    a1, a2, l2 = np.radians(np.float32(90)), np.float32(0), np.float32(8)
    J = np.array([[-l2 * np.sin(a1 + a2) - 10 * np.sin(a1), -l2 * np.sin(a1 + a2), np.cos(a1 + a2)],
                  [l2 * np.cos(a1 + a2) + 10 * np.cos(a1), l2 * np.cos(a1 + a2), np.sin(a1 + a2)]], np.float32)
    assert J[1, 0] != 0 and check_jacobian(J).ok and check_pinv(J.T @ np.linalg.inv(J @ J.T)).ok
    assert not check_jacobian(J + np.float32([[0, 0, 1e-3], [0, 0, 0]])).ok        # a real 1e-3 still counts


def test_the_right_value_is_shown_precisely_enough_to_round_from():
    r = check_position([10.472, 11.762], (30, 45, 7))             # y = 11.761481…; 11.7615 rounds to 11.762
    assert "the right value is 11.761481" in r.message


def test_a_wildly_wrong_angle_is_told_the_right_value_not_one_shifted_by_turns():
    r = check_gradient_step([-5066.62, -2291.831, 0])            # α forgotten
    assert "the right value is 38.4338." in r.message and "-5001" not in r.message
    near = check_newton_step([88.671, 359.3, 7.2])                 # off by 0.1°, written modulo 360
    assert "the right value is 359.40932" in near.message           # −0.59068° on the answer's turn


def test_more_slips_recognised():
    assert check_pinv([[-0.04640, 0], [-0.02061, 0], [0, 1]]).slips == ("sheet_svd",)
    assert "sheet_svd" not in check_pinv([[-0.04640, 0], [-0.02061, 0], [0, 1]], (30, 45, 7)).slips
    assert check_newton_step([1.5476, -0.0103, 7.2]).slips == ("radians",)
    assert check_gradient_step([0.6708, -0.4, 7.92]).slips == ("radians",)
    assert check_pose_jacobian([[0, 0, 1], [-18, -8, 0], [1, 1, 0]]).slips == ("rows_swapped",)
    assert check_pose_jacobian([[1, 1, 0], [-18, -8, 0], [0, 0, 1]]).slips == ("rows_order",)       # θ first
    r = check_gradient_step([38.43, 337.08, 8.08])                                    # Δl2 = +0.08
    assert r.slips == ("step_sign",)
    assert_names(r, "Δl2 = (third column of J)·e = [0, 1]·[5, -8] = -8, so l2 shrinks to 8 − 0.08 = 7.92.")
    assert check_newton_step([-1.329, -0.591, -0.8]).slips == ("step_only",)              # α·Δq, not q(1)
    assert check_newton_step([-13.29, -5.907, -8]).slips == ("step_only",)                # Δq
    assert "sheet" not in check_newton_step(sheet.PRINTED["newton_q1"].value, alpha=1.0).slips
    assert check_newton_step(ik.newton(PS05_ARM, sheet.TARGET, sheet.q0(), alpha=0.1, max_iter=1).qs[1]
                             * [180 / np.pi, 180 / np.pi, 1], alpha=0.5).slips == ("sheet_alpha",)
    one_sign = check_pinv([[0.0464, 0], [-0.0206, 0], [0, 1]]).message
    assert "(the sign is flipped)." in one_sign and "; sign)" not in one_sign


@pytest.mark.parametrize("check, at_q0, q_deg", [
    (check_position, [0, 18], (30, 45, 7)),
    (check_jacobian, [[-18, -8, 0], [0, 0, 1]], (30, 45, 7)),
    (check_pose_jacobian, [[-18, -8, 0], [0, 0, 1], [1, 1, 0]], (30, 90, 7)),
    (check_pinv, [[-0.0464, 0], [-0.0206, 0], [0, 1]], (30, 45, 7)),
    (check_gradient, [90, 40, 8], (30, 45, 7)),
])
def test_the_sheets_value_at_q0_given_for_another_q_is_named(check, at_q0, q_deg):
    """The notebooks ask for K, J and J⁺ at (30°, 45°, 7) too: the sheet's q0 answer copied there."""
    r = check(at_q0, q_deg=q_deg)
    assert r.slips == ("at_start",)
    assert "at the sheet's start q0 = (90°, 0°, 8): it depends on q" in r.message
    assert f"work it out anew at q = ({q_deg[0]}°, {q_deg[1]}°, {q_deg[2]})." in r.message
    assert check(at_q0).ok and "sheet's start" not in check(at_q0).message     # at q0 itself: right


def test_a_number_too_large_for_a_float_is_reported_not_raised():
    r = check_position([10**400, 18])
    assert not r.ok and r.slips == ("unreadable",) and "too large for a float" in r.message


# ---- found by property testing against the formulas ---------------------------------------------
def test_a_numpy_array_of_sympy_numbers_counts_with_the_digits_it_shows():
    """np.array(sp.N(M, 3)) holds the same sympy Floats as the Matrix and shows −0.0464 too; it was
    read at full precision (−0.0463943…) and judged 'nearly right'."""
    assert check_pinv(np.array(sp.N(sp.Matrix(P0), 3))).ok
    assert check_pinv(np.array(sp.N(sp.Matrix(P0), 3)).ravel().reshape(3, 2)).ok


def test_a_clipped_q1_is_told_which_entry_is_off_from_it():
    # l2 = 5 is the accepted clipped value: the message named it as off from the unclipped 0
    r = check_newton_step([77.01, 354.093, 5], alpha=1.0)
    assert_names(r, "α1 (°): you have 77.01, the right value is 76.70974")
    assert "l2:" not in r.message
    r = check_newton_step([76.71, 354.093, 5.3], alpha=1.0)
    assert_names(r, "l2: you have 5.3, the right value is 5.")


def test_a_zero_entry_is_read_as_zero_not_as_a_coarse_rounding_or_a_slip():
    # a 0 where J has 0.259 (∂x/∂l2, which is 0 at q0) read as "rounded too coarsely"; a 0 where it has
    # 1.81 matched the per-degree 1.81·π/180 = 0.032 within the tolerance of a written 0
    J = PS05_ARM.jacobian(np.radians([30, 45, 0]) + [0, 0, 7]).round(4)
    for i, reason in [((0, 2), "∂x/∂l2: you have 0, the right value is 0.258819 = cos(α1+α2)."),
                      ((1, 1), "∂y/∂α2: you have 0, the right value is 1.811733 = l2·cos(α1+α2).")]:
        a = J.copy()
        a[i] = 0
        r = check_jacobian(a, (30, 45, 7))
        assert r.slips == () and r.reasons == (reason,), r.message


@pytest.mark.parametrize("check, answer, label", [
    # one entry wrong; the slip's other entries differ from the answer's right ones, which rules it out
    (check_pose_jacobian, [[-18, 0, 0], [0, 0, 1], [1, 1, 0]], "transposed"),
    (check_newton_step, [88.671, 0.591, 7.2], "wrong sign of e"),
    (check_gradient_step, [38.43, 22.92, 7.92], "uphill"),
])
def test_an_entry_is_not_labelled_with_a_whole_answer_slip_that_the_right_entries_rule_out(check, answer, label):
    r = check(answer)
    assert not r.ok and r.slips == () and len(r.reasons) == 1 and "the right value is" in r.reasons[0]
    assert label not in r.message, r.message


def test_a_slip_that_leaves_the_wrong_entry_as_it_is_does_not_explain_it():
    # 1 mistyped as 0.9999: the SVD route's digits are 1 there too, so they explain nothing
    r = check_pinv([[-0.0464, 0], [-0.0206, 0], [0, 0.9999]])
    assert r.slips == ("rounding",) and "SVD" not in r.message, r.message      # (1 − 10⁻⁴ reads as rounded)


def test_right_numbers_in_another_grid_are_called_right_numbers():
    r = check_jacobian(np.array([[-18, -8, 0], [0, 0, 1]]).reshape(3, 2))
    assert r.slips == ("shape",) and r.reasons[0] == (
        "the answer has shape (3, 2), not (2, 3) — the numbers are right, arrange them as rows and columns.")


def test_a_q_deg_outside_the_limits_is_named():
    with pytest.raises(ValueError, match=r"^q_deg = \(90, 0, 11\): l2 = 11 is outside its limits \[5, 10\]$"):
        check_position([0, 18], (90, 0, 11))


def test_a_wrong_sign_of_the_l2_step_says_where_the_solver_clips_it():
    r = check_newton_step([76.71, -5.907, 16], 1.0)
    assert r.slips == ("step_sign",)
    assert_names(r, "so l2 shrinks to 8 − 8 = 0, which the limits clip to 5.", "l2: you have 16, the right value is 5.")


def test_more_entries_off_in_good_english():
    r = check_pose_jacobian([[-18, -8, 7], [7, 7, 7], [7, 7, 7]])         # 7 entries off, 6 shown
    assert r.reasons[-1] == "… and 1 more entry is off.", r.message


def test_a_slip_is_explained_with_the_numbers_of_the_alpha_asked_for():
    # the hints quoted the sheet's α = 0.1 (Newton) and α = 0.01 (gradient descent) whatever α was asked
    wrong_l2 = newton_q1(0.3)
    wrong_l2[2] = 8 + 0.3 * 8
    r = check_newton_step(wrong_l2, alpha=0.3)
    assert r.slips == ("step_sign",)
    assert_names(r, "Δl2 = (third row of J⁺)·e = [0, 1]·[5, -8] = -8, so l2 shrinks to 8 − 2.4 = 5.6.")
    assert sheet.as_printed()                       # the givens are the worked solution's: its slips apply
    g = -ik.gradient(PS05_ARM, sheet.TARGET, sheet.q0())
    r = check_gradient_step(np.array(sheet.Q0_DEG) + 0.05 * g, alpha=0.05)
    assert r.slips == ("radians_into_degrees",)
    assert_names(r, "(−4.5 rad = −257.83°)")


def test_a_clipped_l2_is_judged_at_the_precision_written():
    # the relative floor was taken from the unclipped l2 = −72, so 5.0014 passed for the clipped 5
    right = np.round(newton_q1(10.0), 4)
    right[2] = 5
    assert check_newton_step(right, alpha=10.0).ok
    right[2] = 5.0014
    assert_names(check_newton_step(right, alpha=10.0), "l2: you have 5.0014, the right value is 5.")


@pytest.mark.parametrize("a1", [1e20, 1e300])
def test_a_huge_angle_is_shown_the_right_value_not_a_float_of_its_own_turn(a1):
    """The right value is shown on the answer's turn only where a float still holds it there: at
    α1 = 1e300 that 'turn' was a 301-digit number (10000000000000002000…), not 88.67097 + 360k."""
    assert check_newton_step([a1, -0.591, 7.2]).reasons[0] == (
        f"α1 (°): you have {a1:g}, the right value is 88.67097.")
