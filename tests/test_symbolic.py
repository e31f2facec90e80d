"""The sheet's derivations by sympy agree with the package's numbers."""

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose

from planar_arm import PS05_ARM, closed_form, ik, pinv
from planar_arm import symbolic as S
from planar_arm.numdiff import central_differences

from conftest import random_q


@pytest.fixture
def qs(rng):
    """40 random configurations within the limits, seeded."""
    return random_q(rng, 40)


def test_chain_product_is_the_packages_end_frame(qs):
    F = S.numeric(S.chain_product())(qs)
    assert_allclose(F, PS05_ARM.frames(qs)[:, -1], atol=1e-12)


def test_the_factors_are_the_packages_elementary_transforms(qs):
    factors = [S.numeric(A)(qs) for A in S.chain()]
    assert_allclose(np.stack(factors, axis=1), PS05_ARM.elementary(qs), atol=1e-12)


def test_K_is_simplified_to_angle_sums():
    x, y = S.K()
    assert x == S.L2 * sp.cos(S.A1 + S.A2) + 10 * sp.cos(S.A1)
    assert y == S.L2 * sp.sin(S.A1 + S.A2) + 10 * sp.sin(S.A1)


def test_K_multiplied_out_is_the_sheets_form_and_equals_the_simplified_one(qs):
    raw = S.K(simplify=False)
    assert sp.cos(S.A1) * sp.cos(S.A2) * S.L2 in raw[0].args        # cα1·cα2·l2, term by term
    assert S.trig_simplify(raw - S.K()) == sp.zeros(2, 1)
    assert_allclose(S.numeric(raw)(qs), closed_form.position(qs), atol=1e-12)


def test_position_and_pose_equal_the_package(qs):
    assert_allclose(S.position(qs), PS05_ARM.position(qs), atol=1e-12)
    assert_allclose(S.pose(qs), PS05_ARM.pose(qs), atol=1e-12)
    assert S.pose_K()[2] == S.A1 + S.A2


def test_general_l1_reduces_to_the_sheets_arm():
    assert S.K(S.L1_SYMBOL).subs(S.L1_SYMBOL, 10) == S.K()
    assert S.pose_J_det(S.L1_SYMBOL) == S.L1_SYMBOL * sp.cos(S.A2)


def test_jacobian_equals_the_package_and_the_hand_formula(qs):
    assert_allclose(S.jacobian(qs), PS05_ARM.jacobian(qs), atol=1e-12)
    assert_allclose(S.jacobian(qs), closed_form.jacobian(qs), atol=1e-12)
    assert_allclose(S.pose_jacobian(qs), PS05_ARM.jacobian(qs, pose=True), atol=1e-12)


def test_jacobian_is_DK():
    assert S.J() == S.K().jacobian(S.Q)


def test_jacobian_matches_central_differences(qs):
    fd = central_differences(lambda q: PS05_ARM.position(q, check_limits=False), qs)
    assert_allclose(S.jacobian(qs), fd, atol=1e-7)


def test_the_minor_of_columns_2_and_3_is_minus_l2(qs):
    assert S.J_minor() == -S.L2
    J = PS05_ARM.jacobian(qs)
    assert_allclose(np.linalg.det(J[:, :, 1:]), -qs[:, 2], atol=1e-10)


def test_pose_jacobian_determinant_is_10_cos_a2(qs):
    assert S.pose_J_det() == 10 * sp.cos(S.A2)
    assert_allclose(np.linalg.det(PS05_ARM.jacobian(qs, pose=True)), 10 * np.cos(qs[:, 1]), atol=1e-10)


def test_symbolic_right_pinv_equals_the_numeric_ones(qs):
    J = PS05_ARM.jacobian(qs)
    assert_allclose(S.pinv_right(qs), pinv.right(J), atol=1e-12)
    assert_allclose(S.pinv_right(qs), pinv.svd(J).pinv, atol=1e-12)


def test_symbolic_right_pinv_is_heavy_and_simplification_helps():
    r = S.right_pinv()
    assert r.matrix.shape == (3, 2)
    assert 50 < r.ops < r.ops_raw
    assert S.size(S.J()) < 40 < r.ops


def test_gram_determinant_is_the_sum_of_squared_minors():
    """Cauchy–Binet: det(JJᵀ) = Σ (2×2 minors)² ≥ l2² > 0, so JJᵀ is always invertible."""
    minors = [S.J_minor(c) for c in ((0, 1), (0, 2), (1, 2))]
    assert S.trig_simplify(S.right_pinv().gram_det - sum(m**2 for m in minors)) == 0


def test_right_pinv_of_another_matrix():
    a = sp.Symbol("a", positive=True)
    r = S.right_pinv(sp.Matrix([[a, 0, 0], [0, 0, 2]]))
    assert r.matrix == sp.Matrix([[1 / a, 0], [0, 0], [0, sp.Rational(1, 2)]])


def test_error_function_equals_the_package(qs):
    for t in [(5, 10), (-3, 12.5)]:
        assert_allclose(S.error_function(qs, t), ik.error_function(PS05_ARM, t, qs), rtol=1e-12)


def test_gradient_equals_the_chain_rule_form_and_the_package(qs):
    assert S.trig_simplify(S.grad_E() - S.grad_E_chain_rule()) == sp.zeros(3, 1)
    assert_allclose(S.gradient(qs), ik.gradient(PS05_ARM, (5, 10), qs), atol=1e-10)
    assert_allclose(S.numeric(S.grad_E_chain_rule())(qs), S.gradient(qs), atol=1e-10)


@pytest.mark.parametrize("t", [(5, 10), (0, -7.5)])
def test_gradient_matches_finite_differences_of_E(qs, t):
    fd = central_differences(S.numeric(S.E(t)), qs)
    assert_allclose(S.gradient(qs, t), fd, rtol=1e-6, atol=1e-5)


def test_general_target_symbols():
    grad = S.grad_E(None)
    assert {S.TX, S.TY} <= grad.free_symbols
    assert grad.subs({S.TX: 5, S.TY: 10}).applyfunc(sp.expand) == S.grad_E().applyfunc(sp.expand)


def test_a_target_may_be_a_list_or_an_array():
    """The derivations are cached; a list or an array is read as the tuple it holds."""
    assert S.E([5, 10]) is S.E((5, 10)) is S.E(np.array([5, 10]))
    assert S.E([5, 10]) == S.E()
    assert S.grad_E(t=[1, 2]) == S.grad_E((1, 2))
    assert S.K(l1=np.array(10)) is S.K(l1=10)


@pytest.mark.parametrize("call, message", [
    (lambda: S.E({}), r"t must be a number, a symbol or a tuple of them, got \{\}"),
    (lambda: S.E([[5, 10]]), r"t must be .*, got \[\[5, 10\]\]"),
    (lambda: S.J(l1={}), "l1 must be"),
    (lambda: S.K([10]), "l1 must be a number or a sympy expression"),
    (lambda: S.K(simplify="False"), "simplify must be True or False, got 'False'"),
])
def test_a_bad_argument_is_a_value_error_naming_it(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_sheet_values_at_q0():
    q0 = PS05_ARM.from_degrees([90, 0, 8])
    assert_allclose(S.position(q0), [0, 18], atol=1e-12)
    assert_allclose(S.jacobian(q0), [[-18, -8, 0], [0, 0, 1]], atol=1e-12)
    assert_allclose(S.pinv_right(q0), [[-18 / 388, 0], [-8 / 388, 0], [0, 1]], atol=1e-12)
    assert_allclose(S.gradient(q0), [90, 40, 8], atol=1e-12)


def test_numeric_broadcasts_constant_entries():
    f = S.numeric(S.pose_J())
    out = f(np.zeros((4, 5, 3)) + [0, 0, 8])
    assert out.shape == (4, 5, 3, 3)
    assert_allclose(out[..., 2, :], np.broadcast_to([1.0, 1.0, 0.0], (4, 5, 3)))
    assert np.ndim(S.numeric(S.E())([0, 0, 8])) == 0


def test_numeric_refuses_other_symbols_and_bad_shapes():
    with pytest.raises(ValueError, match="t_x"):
        S.numeric(S.E(None))
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\), got \(2,\)"):
        S.position([1.0, 2.0])
