import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from planar_arm import PS05_ARM, Arm, closed_form, deg, link, prismatic, revolute
from planar_arm.numdiff import central_differences
from planar_arm.transforms import rot, trans

from conftest import random_q

ARM = PS05_ARM
Q0 = deg(90, 0, 8)


def test_sheet_start_points_straight_up():
    assert_allclose(ARM.position(deg(90, 0, 8)), [0, 18], atol=1e-12)
    assert_allclose(ARM.pose(deg(90, 0, 8)), [0, 18, np.pi / 2], atol=1e-12)


def test_position_equals_the_transform_product_and_the_closed_form(rng):
    q = random_q(rng, 200)
    a1, a2, l2 = q.T
    product = rot(a1) @ trans(10.0) @ rot(a2) @ trans(l2) @ np.array([0, 0, 1.0])
    assert_allclose(ARM.position(q), product[:, :2], atol=1e-12)
    assert_allclose(ARM.position(q), closed_form.position(q), atol=1e-12)
    assert_allclose(ARM.frames(q)[:, -1, :2, 2], closed_form.position(q), atol=1e-12)


def test_frames_are_the_cumulative_product_of_the_elementary_transforms(rng):
    q = random_q(rng, 5)
    A, F = ARM.elementary(q), ARM.frames(q)
    assert A.shape == (5, 4, 3, 3) and F.shape == (5, 5, 3, 3)
    assert_allclose(F[:, 0], np.broadcast_to(np.eye(3), (5, 3, 3)))
    for k in range(4):
        assert_allclose(F[:, k + 1], F[:, k] @ A[:, k], atol=1e-12)
    assert_allclose(ARM.points(q), F[:, :, :2, 2], atol=1e-12)
    # The end frame turns by α1 + α2: prismatic joints and links do not rotate.
    theta = np.arctan2(F[:, -1, 1, 0], F[:, -1, 0, 0])
    assert_allclose(np.cos(theta - q[:, 0] - q[:, 1]), 1.0)


def test_jacobian_matches_central_differences_and_the_sheet(rng):
    q = random_q(rng, 100)
    assert_allclose(ARM.jacobian(q), central_differences(ARM.position, q), atol=1e-6)
    assert_allclose(ARM.jacobian(q, pose=True), central_differences(ARM.pose, q), atol=1e-6)
    assert_allclose(ARM.jacobian(q), closed_form.jacobian(q), atol=1e-12)


def test_jacobian_at_the_sheet_start():
    assert_allclose(ARM.jacobian(deg(90, 0, 8)), [[-18, -8, 0], [0, 0, 1]], atol=1e-12)
    assert_allclose(ARM.jacobian(deg(90, 0, 8), pose=True), [[-18, -8, 0], [0, 0, 1], [1, 1, 0]],
                    atol=1e-12)


def test_kinematics_is_position_and_jacobian_in_one_call(rng):
    q = random_q(rng, 50).reshape(5, 10, 3)
    for pose, K in ((False, ARM.position), (True, ARM.pose)):
        x, J = ARM.kinematics(q, pose=pose)
        assert_allclose(x, K(q), atol=1e-12)
        assert_allclose(J, ARM.jacobian(q, pose=pose), atol=1e-12)
        x1, J1 = ARM.kinematics(q[2, 3], pose=pose, validate=False)      # a checked q: no checks again
        assert_allclose(x1, x[2, 3], atol=1e-12)
        assert_allclose(J1, J[2, 3], atol=1e-12)
    with pytest.raises(ValueError, match="l2 = 12 is outside its limits"):
        ARM.kinematics([0.0, 0.0, 12.0])
    assert_allclose(ARM.kinematics([0.0, 0.0, 12.0], check_limits=False)[0], [22, 0], atol=1e-12)


def test_limit_side_says_which_limit_a_joint_is_on():
    q = np.array([[0.0, 3.0, 5.0], [1e9, -1e9, 10.0], [0.0, 0.0, 7.5], [0.0, 0.0, 5.0 + 1e-12]])
    assert ARM.limit_side(q).tolist() == [[0, 0, -1], [0, 0, 1], [0, 0, 0], [0, 0, -1]]
    assert ARM.at_limit(q).tolist() == [[False, False, True], [False, False, True],
                                        [False, False, False], [False, False, True]]


def test_position_jacobian_always_has_rank_two(rng):
    q = random_q(rng, 500)
    J = ARM.jacobian(q)
    # the minor of columns 2–3 is −l2
    assert_allclose(np.linalg.det(J[:, :, 1:]), -q[:, 2], atol=1e-9)


def test_pose_jacobian_determinant_is_ten_cos_a2(rng):
    q = random_q(rng, 200)
    assert_allclose(np.linalg.det(ARM.jacobian(q, pose=True)), 10 * np.cos(q[:, 1]), atol=1e-9)
    assert_allclose(closed_form.pose_jacobian_det(q), 10 * np.cos(q[:, 1]))


def test_batched_over_any_leading_shape(rng):
    q = random_q(rng, 24).reshape(2, 3, 4, 3)
    assert ARM.position(q).shape == (2, 3, 4, 2)
    assert ARM.jacobian(q, pose=True).shape == (2, 3, 4, 3, 3)
    assert ARM.frames(q).shape == (2, 3, 4, 5, 3, 3)
    assert_allclose(ARM.position(q).reshape(-1, 2), ARM.position(q.reshape(-1, 3)))


def test_a_grid_of_40000_configurations_is_one_call():
    a = np.linspace(-np.pi, np.pi, 200)
    g = np.stack([*np.meshgrid(a, a, indexing="ij"), np.full((200, 200), 8.0)], axis=-1)
    p = ARM.position(g)
    assert p.shape == (200, 200, 2)
    assert np.all(np.linalg.norm(p, axis=-1) <= 18 + 1e-9)


@settings(max_examples=200, deadline=None)
@given(st.floats(-10, 10), st.floats(-10, 10), st.floats(5, 10))
def test_reach_is_bounded_by_the_annulus(a1, a2, l2):
    r = np.linalg.norm(ARM.position([a1, a2, l2]))
    assert abs(10 - l2) - 1e-9 <= r <= 10 + l2 + 1e-9


def test_degrees_round_trip():
    q = ARM.from_degrees([[90, 0, 8], [-45, 30, 5]])
    assert_allclose(ARM.to_degrees(q), [[90, 0, 8], [-45, 30, 5]])


def test_another_arm_in_one_line(rng):
    arm = Arm(revolute("a1"), link(4), revolute("a2"), link(3), revolute("a3"), link(2))
    assert arm.n == 3 and arm.reach == 9
    q = rng.uniform(-3, 3, (50, 3))
    assert_allclose(arm.jacobian(q), central_differences(arm.position, q), atol=1e-6)
    assert_allclose(arm.position([0, 0, 0]), [9, 0])
    assert "T(4)" in repr(arm)


@pytest.mark.parametrize("q, message", [
    ([1.0, 2.0], r"q must have shape \(\.\.\., 3\), got \(2,\)"),
    ([0.0, 0.0, 12.0], r"l2 = 12 is outside its limits \[5, 10\]"),
    ([0.0, 0.0, 4.0], r"l2 = 4 is outside its limits \[5, 10\]"),
    ([np.nan, 0.0, 8.0], r"q must be finite"),
    ("abc", r"q must be a number"),
])
def test_bad_q_gives_a_clear_error(q, message):
    for f in (ARM.position, ARM.pose, ARM.jacobian, ARM.frames):
        with pytest.raises(ValueError, match=message):
            f(q)


def test_limits_can_be_ignored_for_drawing_plain_newton():
    assert_allclose(ARM.position([np.pi / 2, 0, 1.18], check_limits=False), [0, 11.18], atol=1e-12)


@pytest.mark.parametrize("make, message", [
    (lambda: prismatic("l", (10, 5)), "lower < upper"),
    (lambda: prismatic("l", (-1, 5)), ">= 0"),
    (lambda: prismatic("l", (np.nan, 10)), r"limits of l must be numbers \(±inf for none\), got \(nan, 10.0\)"),
    (lambda: revolute("a", (-np.inf, np.nan)), "limits of a must be numbers"),
    (lambda: link(-2), "length must be > 0"),
    (lambda: Arm(revolute("a"), revolute("a")), "distinct"),
    (lambda: Arm(link(3)), "at least one joint"),
    (lambda: Arm(), "at least one Element"),
])
def test_bad_arms_are_refused(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_infinite_limits_mean_none():
    assert revolute("a").limits == (-np.inf, np.inf)
    assert revolute("a", (-np.inf, 1.5)).limits == (-np.inf, 1.5)


def test_at_limit_only_for_finite_limits():
    assert ARM.at_limit(np.array([0.0, 0.0, 5.0])).tolist() == [False, False, True]
    assert ARM.at_limit(np.array([1e9, -1e9, 7.0])).tolist() == [False, False, False]


# ---- from a mutation run: behaviours no test pinned (each test failed on its mutant) ----


# arm.py:251 — the walk's initial heading (c, s) = (1, 0) is used by an arm that starts with a link
# or a prismatic joint (mutant: s = 1); arm.py:82 — a prismatic joint may start at 0
def test_an_arm_that_starts_with_a_prismatic_joint_matches_the_transform_product():
    gantry = Arm(prismatic("d", (0, 5)), revolute("a"), link(3))
    rng = np.random.default_rng(1)
    q = np.column_stack([rng.uniform(0, 5, 20), rng.uniform(-np.pi, np.pi, 20)])
    F = gantry.frames(q)
    assert_allclose(gantry.position(q), F[:, -1, :2, 2], atol=1e-12)
    assert_allclose(gantry.points(q), F[:, :, :2, 2], atol=1e-12)
    assert_allclose(gantry.position([2.0, 0.3]), [2 + 3 * np.cos(0.3), 3 * np.sin(0.3)], atol=1e-12)
    assert_allclose(gantry.jacobian(q), central_differences(lambda v: gantry.position(v, check_limits=False), q),
                    atol=1e-7)


# arm.py:312 — points of ONE q has shape (m + 1, 2) (mutant: q.shape[:1] gives (n, m + 1, 2))
def test_points_of_one_configuration_are_the_frame_origins():
    p = ARM.points(Q0)
    assert p.shape == (5, 2)
    assert_allclose(p, ARM.frames(Q0)[:, :2, 2], atol=1e-12)
    assert_allclose(p[-1], [0, 18], atol=1e-12)


# arm.py:66, 90 — building an arm: the limits' checks (82's `or` and `not` are killed already)
@pytest.mark.parametrize("make", [
    lambda: revolute("a", limits=(1.0, 1.0)),        # lower == upper   (mutant <=: accepted)
    lambda: link(0.0),                               # zero length      (mutant <: accepted)
])
def test_degenerate_limits_and_lengths_are_refused(make):
    with pytest.raises(ValueError):
        make()


def test_a_prismatic_joint_may_start_at_zero():
    assert prismatic("d", (0.0, 5.0)).limits == (0.0, 5.0)       # arm.py:82 (mutant lo <= 0: refused)


# arm.py:309 — points refuses a q outside the limits by default, as position does
def test_points_checks_the_limits_unless_told_not_to():
    with pytest.raises(ValueError, match="l2 = 12 is outside its limits"):
        ARM.points([0.0, 0.0, 12.0])
    assert_allclose(ARM.points([0.0, 0.0, 12.0], check_limits=False)[-1], [22, 0])
