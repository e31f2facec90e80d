import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from planar_arm import PS05_ARM, closed_form, deg, ik, pinv, sheet
from planar_arm.arm import Arm, link, prismatic, revolute
from planar_arm.numdiff import central_differences

from conftest import random_q

ARM = PS05_ARM
Q0 = deg(90, 0, 8)
T = np.array([5.0, 10.0])


def test_newton_reaches_the_sheet_target_within_the_limits():
    r = ik.newton(ARM, T, Q0)
    assert r.success and r.status == "converged"
    assert_allclose(ARM.position(r.q), T, atol=1e-6)
    assert 5 <= r.q[2] <= 10
    assert np.all((r.qs[:, 2] >= 5) & (r.qs[:, 2] <= 10))
    assert r.error < 1e-6 and r.message.startswith(f"converged in {r.nit} iterations")


def test_plain_newton_ignoring_limits_converges_to_l2_1_18():
    r = ik.newton(ARM, T, Q0, limits="ignore")
    assert r.success
    assert round(float(r.q[2]), 2) == 1.18          # a valid arm needs l2 ≥ 5
    assert_allclose(ARM.to_degrees(r.q)[:2], [63.896393, -4.363704], atol=1e-6)
    assert_allclose(ARM.position(r.q, check_limits=False), T, atol=1e-6)


def test_history_holds_every_iterate():
    r = ik.newton(ARM, T, Q0, alpha=0.1)
    n = r.nit
    assert r.qs.shape == (n + 1, 3) and r.positions.shape == (n + 1, 2)
    assert r.errors.shape == (n + 1,) and r.dqs.shape == (n + 1, 3)
    assert_allclose(r.qs[0], Q0)
    assert_allclose(r.positions, ARM.position(r.qs), atol=1e-12)
    assert_allclose(r.errors, np.linalg.norm(T - r.positions, axis=1), atol=1e-12)
    assert np.all(np.isnan(r.dqs[-1])) and np.all(np.isfinite(r.dqs[:-1]))
    # the first step is the sheet's Δq, computed correctly
    assert_allclose(r.dqs[0], [-90 / 388, -40 / 388, -8], atol=1e-12)
    assert_allclose(r.dqs[0], [-0.231959, -0.103093, -8], atol=5e-7)
    assert_allclose(ARM.to_degrees(r.qs[1]), [88.67097, -0.590678, 7.2], atol=1e-5)
    # α = 0.1 shrinks the error by about 1 − α per step
    rate = r.errors[-1] / r.errors[-2]
    assert 0.85 < rate < 0.95


def test_gradient_descent_first_step_matches_the_sheet():
    r = ik.gradient_descent(ARM, T, Q0, alpha=sheet.ALPHA_GRADIENT)
    assert_allclose(r.dqs[0], [-90, -40, -8], atol=1e-12)
    assert_allclose(ARM.to_degrees(r.qs[1]) % [360, 360, np.inf], [38.4338, 337.08169, 7.92], atol=1e-4)
    assert r.success
    assert_allclose(ARM.position(r.q), T, atol=1e-6)


def test_gradient_is_minus_j_transpose_e_and_matches_finite_differences(rng):
    q = random_q(rng, 50)
    for target in (T, np.array([5.0, 10.0, 0.7])):
        fd = central_differences(lambda x: ik.error_function(ARM, target, x), q)
        assert_allclose(ik.gradient(ARM, target, q), fd, atol=1e-5)
    assert_allclose(ik.gradient(ARM, T, Q0), [90, 40, 8], atol=1e-12)
    assert_allclose(ik.error_function(ARM, T, Q0), 44.5)


def test_too_large_a_step_size_does_not_converge():
    r = ik.gradient_descent(ARM, T, Q0, alpha=0.05)
    assert not r.success and r.status in ("max_iter", "diverged")


def test_divergence_is_a_result_without_warnings():
    r = ik.gradient_descent(ARM, T, Q0, alpha=5.0, limits="ignore")
    assert not r.success and r.status == "diverged"
    assert "diverged" in r.message and "smaller step size" in r.message
    assert r.nit < 500


def test_unreachable_target_ends_at_the_closest_point():
    r = ik.newton(ARM, [25.0, 0.0], Q0)
    assert not r.success and r.status == "out_of_reach"
    assert "out of reach" in r.message
    assert_allclose(ARM.position(r.q), [20, 0], atol=1e-6)
    assert_allclose(r.error, 5.0, atol=1e-6)


def test_iteration_cap_is_honoured():
    r = ik.newton(ARM, T, Q0, alpha=0.1, max_iter=3)
    assert not r.success and r.status == "max_iter" and r.nit == 3 and len(r.qs) == 4


def test_a_capped_run_says_whether_a_smaller_or_a_larger_step_size_helps():
    """At α = 0.02 gradient descent overshoots: ‖e‖ falls to 1.74 at k = 6, then bounces around 6."""
    r = ik.gradient_descent(ARM, T, Q0, alpha=0.02)
    assert r.status == "max_iter" and np.argmin(r.errors) == 6 and r.errors[-1] > 1.5 * r.errors[6]
    assert r.message.endswith("is still above tol 1e-06; the error is not falling (it was down to 1.74 at "
                              "k = 6): the steps overshoot, so a smaller step size α helps more than a larger cap")
    slow = ik.gradient_descent(ARM, T, Q0, alpha=1e-4)         # still falling at the cap: a larger α helps
    assert slow.status == "max_iter" and np.all(np.diff(slow.errors) < 0)
    assert slow.message == ("iteration cap reached: 500 iterations, ‖e‖ = 5.91 is still above tol 1e-06; the "
                            "error is still falling, but slowly: at this rate tol is about 31,000 more "
                            "iterations away, so a larger cap is the slow way there; a larger step size α "
                            "(while the steps stay stable) or Newton's method gets there sooner")
    near = ik.newton(ARM, T, Q0, alpha=0.1, max_iter=120)       # 33 steps short of the sheet's 153
    assert near.message.endswith("the error is still falling: at this rate about 32 more iterations reach tol, "
                                 "so a larger cap gets there (a larger step size α may get there sooner)")
    assert ik.newton(ARM, T, Q0, alpha=0.1).nit == 153
    # A pose whose gradient descent crawls: 0.0509 at 500 iterations, 0.0493 at 5000, no larger α settles
    crawl = ik.gradient_descent(ARM, [5, 10, np.radians(5)], Q0, alpha=0.01)
    assert "but slowly: at this rate tol is about 1,600,000 more iterations away" in crawl.message
    assert ik.gradient_descent(ARM, [5, 10, np.radians(5)], Q0, alpha=0.01, max_iter=5000).error > 0.049
    assert ik.newton(ARM, [5, 10, np.radians(5)], Q0).success
    swinging = ik.gradient_descent(ARM, T, Q0, alpha=0.014)     # falling, slowly: each step undoes the last
    steps = np.diff(swinging.qs[-11:], axis=0)
    assert swinging.status == "max_iter" and np.all(np.sum(steps[1:] * steps[:-1], axis=1) < 0)
    assert swinging.message.endswith("the steps swing back and forth: a smaller step size α may get there sooner")
    assert ik.gradient_descent(ARM, T, Q0, alpha=0.012).nit == 48          # (it does)
    rose = ik.gradient_descent(ARM, (11.02, 3.964), [1.352, 0.923, 7.156], alpha=0.02, max_iter=1)
    assert rose.errors[1] > rose.errors[0] and rose.status == "max_iter"    # 17.6 → 25.9: no advice
    assert rose.message == "iteration cap reached: 1 iteration, ‖e‖ = 25.9 is still above tol 1e-06"
    none = ik.newton(ARM, T, Q0, max_iter=0)                                # no step at all: nothing to say
    assert none.message == "iteration cap reached: 0 iterations, ‖e‖ = 9.43 is still above tol 1e-06"


def test_a_stalled_run_says_its_step_stopped_moving_not_that_the_error_did():
    """With tol below what the steps resolve, gradient descent stalls while ‖e‖ still shrinks."""
    r = ik.gradient_descent(ARM, T, Q0, tol=1e-12, max_iter=5000)
    assert r.status == "stalled" and r.errors[-1] < r.errors[-2] < r.errors[-3]
    assert "the step no longer moves the joints" in r.message and "stopped decreasing" not in r.message
    assert r.damping is None


def test_full_pose_newton_matches_the_closed_form():
    target = ARM.pose(deg(30, 60, 8))
    r = ik.newton(ARM, target, deg(80, 10, 6))
    assert r.success and r.inverse == "inv"
    assert_allclose(ARM.pose(r.q)[:2], target[:2], atol=1e-6)
    assert_allclose(np.cos(ARM.pose(r.q)[2] - target[2]), 1, atol=1e-12)
    from planar_arm import closed_form
    sols = closed_form.pose_solutions(target)
    assert np.min(np.abs(sols[:, 2] - r.q[2])) < 1e-6


def test_pose_angle_error_is_wrapped():
    e = ik.error([0, 0, np.radians(179)], [0, 0, np.radians(-179)])
    assert_allclose(e[2], np.radians(-2))


def test_singular_pose_jacobian_is_a_result():
    target = ARM.pose(deg(30, 60, 8))
    r = ik.newton(ARM, target, deg(0, 90, 8))
    assert not r.success and r.status == "singular" and "svd" in r.message
    r = ik.newton(ARM, target, deg(0, 90, 8), inverse="damped", damping=0.5)
    assert r.status != "singular"


def test_unreachable_pose_reports_the_limit():
    r = ik.newton(ARM, [5.0, 10.0, np.radians(45)], Q0)
    assert not r.success and r.status in ("limit", "stalled", "max_iter")


@pytest.mark.parametrize("inverse", ["right", "svd", "damped"])
def test_every_inverse_converges_on_the_sheet(inverse):
    r = ik.newton(ARM, T, Q0, inverse=inverse, damping=0.01)
    assert r.success
    assert_allclose(ARM.position(r.q), T, atol=1e-6)


def test_batched_solver_equals_single_solves(rng):
    starts = random_q(rng, 40)
    for method in ("newton", "gradient"):
        b = ik.solve_batch(ARM, T, starts, method=method)
        for i in range(0, 40, 7):
            s = ik.solve(ARM, T, starts[i], method=method)
            assert b.status[i] == s.status and b.nit[i] == s.nit
            assert_allclose(b.q[i], s.q, atol=1e-9)
        ok = b.success
        assert_allclose(ARM.position(b.q[ok]), np.broadcast_to(T, (ok.sum(), 2)), atol=1e-6)


def test_batched_history_keeps_the_shape_of_the_starts(rng):
    starts = random_q(rng, 6).reshape(2, 3, 3)
    b = ik.solve_batch(ARM, T, starts, history=True, max_iter=20)
    assert b.q.shape == (2, 3, 3) and b.status.shape == (2, 3)
    assert b.qs.shape[:2] == (2, 3) and b.qs.shape[-1] == 3
    assert_allclose(b.qs[..., 0, :], starts)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.5, 19.5), st.floats(-np.pi, np.pi))
def test_newton_solutions_satisfy_forward_kinematics_and_the_limits(r, phi):
    target = [r * np.cos(phi), r * np.sin(phi)]
    res = ik.newton(ARM, target, Q0)
    assert 5 - 1e-9 <= res.q[2] <= 10 + 1e-9
    if res.success:
        assert_allclose(ARM.position(res.q), target, atol=1e-6)
    else:
        assert res.status in ik.STATUSES and res.message


@pytest.mark.parametrize("kwargs, message", [
    ({"alpha": 0.0}, "alpha must be a single number > 0"),
    ({"alpha": -1.0}, "alpha must be a single number > 0"),
    ({"alpha": np.nan}, "alpha must be finite"),
    ({"tol": 0.0}, "tol must"),
    ({"max_iter": -1}, "max_iter must be an integer"),
    ({"max_iter": 2.5}, "max_iter must be an integer"),
    ({"method": "bfgs"}, "method must be one of"),
    ({"limits": "wrap"}, "limits must be one of"),
    ({"inverse": "inv"}, r"inverse='inv' needs a square Jacobian, but J is 2×3 \(a 2×3 matrix has no inverse J⁻¹\): "
                         r"use 'right' \(Jᵀ\(JJᵀ\)⁻¹\), 'svd' or 'damped'"),
    ({"inverse": "qr"}, "inverse must be one of"),
    ({"target": [5.0]}, r"target must be \(x, y\) or \(x, y, θ\)"),
    ({"target": [5.0, np.nan]}, "target must be finite"),
    ({"q0": [np.pi / 2, 0, 12]}, r"l2 = 12 is outside its limits \[5, 10\]"),
    ({"q0": [1.0, 2.0]}, r"q0 must have shape \(\.\.\., 3\)"),
])
def test_bad_input_names_the_argument(kwargs, message):
    args = {"arm": ARM, "target": T, "q0": Q0, **kwargs}
    with pytest.raises(ValueError, match=message):
        ik.solve(**args)


def test_refusals_for_a_tall_jacobian_offer_only_what_applies():
    # a tall J (more outputs than joints) has no right inverse either: the advice must not offer it
    with pytest.raises(ValueError, match=r"J is 3×2 \(a 3×2 matrix has no inverse J⁻¹\): use 'svd' or 'damped'$"):
        ik.newton_step(np.ones((3, 2)), np.ones(3), "inv")
    two_link = Arm(revolute("a1"), link(4), revolute("a2"), link(3))       # a pose: J is 3×2
    with pytest.raises(ValueError, match=r"needs a wide Jacobian, but J is 3×2: use 'svd' or 'damped'$"):
        ik.solve(two_link, (5.0, 1.0, 0.3), [0.1, 0.2], inverse="right")


@pytest.mark.parametrize("options", [
    dict(method="newton", alpha=0.5),
    dict(method="newton", alpha=0.1, max_iter=60),
    dict(method="newton", inverse="svd", alpha=0.7),
    dict(method="newton", inverse="damped", alpha=0.5),
    dict(method="newton", limits="ignore", alpha=0.5),
    dict(method="gradient", alpha=0.005, max_iter=80),
    dict(method="gradient", alpha=0.01, limits="ignore"),
    dict(method="newton", target=(6.0, 8.0, 0.3)),
    dict(method="newton", target=(6.0, 8.0, 0.3), inverse="svd", alpha=0.5),
])
def test_the_fast_path_ends_every_start_as_solve_does(rng, options):
    """solve_batch (many starts at once, the fast path) against solve, start by start: the same
    status, iteration count and iterates."""
    options = dict(options)
    target = np.array(options.pop("target", T))
    starts = random_q(rng, 12)
    b = ik.solve_batch(ARM, target, starts, history=True, **options)
    for i, q0 in enumerate(starts):
        s = ik.solve(ARM, target, q0, **options)
        assert (s.status, s.nit) == (b.status[i], b.nit[i])
        assert_allclose(s.q, b.q[i], atol=1e-9)
        k = s.nit + 1
        assert_allclose(s.qs, b.qs[i, :k], atol=1e-8)
        assert_allclose(s.positions, b.positions[i, :k], atol=1e-8)
        assert_allclose(s.errors, b.errors[i, :k], atol=1e-8)
        assert_allclose(s.dqs, b.dqs[i, :k], atol=1e-8)
        # runs that stopped early repeat their last iterate, with no step
        assert_allclose(b.qs[i, k:], np.broadcast_to(s.q, b.qs[i, k:].shape), atol=1e-8)
        assert np.isnan(b.dqs[i, k:]).all()


def test_the_fast_path_ends_out_of_reach_runs_at_the_same_closest_point(rng):
    """Beyond the reach the runs end where their steps stall, at the stretched arm with l2 on its
    limit and J restricted to the two angles nearly singular: there the step at which they
    fall below the stall threshold is set by rounding, so the status and where they end are compared."""
    target = np.array([30.0, 5.0])
    starts = random_q(rng, 12)
    b = ik.solve_batch(ARM, target, starts, alpha=0.5)
    closest = 20 * target / np.linalg.norm(target)
    for i, q0 in enumerate(starts):
        s = ik.solve(ARM, target, q0, alpha=0.5)
        assert s.status == b.status[i] == "out_of_reach"
        assert_allclose(ARM.position(s.q), closest, atol=1e-6)
        assert_allclose(ARM.position(b.q[i]), closest, atol=1e-6)


def test_respect_limits_keeps_the_step_that_lands_nearer():
    q, t = deg(0, -90, 5), np.array([-5.0, 12.0])    # l2 on its lower limit; Newton would shorten it
    x, J = ARM.kinematics(q)
    dq = ik.newton_step(J, t - x)
    assert dq[2] < 0
    chosen = ik.respect_limits(ARM, t, q, J, t - x, dq, alpha=1.0)
    frozen = np.append(np.linalg.pinv(J[:, :2]) @ (t - x), 0.0)    # l2 frozen: the two angles alone
    assert_allclose(chosen, frozen, atol=1e-12)
    distance = [np.linalg.norm(t - ARM.position(ARM.clip(q + d))) for d in (frozen, dq)]
    assert distance[0] < distance[1]
    # where the clipped step lands nearer, it is kept
    q, t = deg(0, -90, 5), np.array([5.0, 10.0])
    x, J = ARM.kinematics(q)
    dq = ik.newton_step(J, t - x)
    assert ARM.limit_side(q)[2] * dq[2] > 0
    assert_allclose(ik.respect_limits(ARM, t, q, J, t - x, dq, alpha=1.0), dq)


def test_respect_limits_leaves_free_joints_and_inward_steps_alone(rng):
    q = random_q(rng, 30)
    q[:, 2] = np.where(np.arange(30) % 2, 5.0, 10.0)                     # every l2 on a limit
    x, J = ARM.kinematics(q)
    dq = ik.newton_step(J, T - x)
    inward = np.where(q[:, 2] == 5.0, 1.0, -1.0) * np.abs(dq[:, 2])
    dq_in = np.column_stack([dq[:, :2], inward])
    assert_allclose(ik.respect_limits(ARM, T, q, J, T - x, dq_in, 0.5), dq_in)
    q_mid = q.copy()
    q_mid[:, 2] = 7.0
    assert_allclose(ik.respect_limits(ARM, T, q_mid, J, T - x, dq, 0.5), dq)


def test_history_rows_are_the_tables_rows_in_degrees():
    r = ik.newton(ARM, T, Q0, alpha=0.1)
    rows = ik.history_rows(r)
    assert [row.k for row in rows] == list(range(r.nit + 1))
    assert_allclose(rows[1].q, ARM.to_degrees(r.qs[1]))
    assert_allclose(rows[0].dq, [np.degrees(-90 / 388), np.degrees(-40 / 388), -8], atol=1e-12)
    assert rows[-1].dq is None and rows[-1].error == r.error
    assert_allclose(rows[7].x, r.positions[7])
    pose = ik.newton(ARM, [5.0, 10.0, np.radians(170)], deg(120, 90, 8))
    assert ik.history_rows(pose, [0])[0].x[2] == pytest.approx(-150)     # θ0 = 210°, wrapped
    with pytest.raises(ValueError, match="single-start run with its history"):
        ik.history_rows(ik.solve_batch(ARM, T, Q0[None]))


def test_newton_step_is_nan_where_the_inverse_does_not_exist():
    J = np.array([[[-18.0, -8.0, 0.0], [0.0, 0.0, 1.0]], [[1.0, 2.0, 0.0], [2.0, 4.0, 0.0]]])
    e = np.array([5.0, -8.0])
    dq = ik.newton_step(J, e)
    assert_allclose(dq[0], [-5 * 18 / 388, -5 * 8 / 388, -8.0])
    assert np.isnan(dq[1]).all()
    assert np.isfinite(ik.newton_step(J, e, "svd")).all()
    assert_allclose(ik.newton_step(J[1], e, "svd"), np.linalg.pinv(J[1]) @ e, atol=1e-12)


def test_a_damped_batch_ends_as_the_single_solves_even_with_a_tiny_damping():
    """λ² = 1e-20 vanishes beside JJᵀ: the fast path damps through the SVD, like pinv.damped."""
    arm2 = Arm(revolute("a1"), link(1.0), revolute("a2"), link(1.0))
    starts = np.column_stack([np.linspace(-3, 3, 13), np.zeros(13)])
    batch = ik.solve_batch(arm2, [1.2, 0.9], starts, inverse="damped", damping=1e-10)
    singles = [ik.solve(arm2, [1.2, 0.9], q, inverse="damped", damping=1e-10) for q in starts]
    assert list(batch.status) == [r.status for r in singles]
    assert_allclose(batch.q, [r.q for r in singles], atol=1e-9)


def test_a_tall_jacobian_defaults_to_the_svd():
    """Two joints and a pose target (x, y, θ): J is 3×2, so neither J⁻¹ nor the right formula exists."""
    arm2 = Arm(revolute("a1"), link(4.0), revolute("a2"), link(3.0))
    target = arm2.pose(np.array([0.3, 0.5]))
    r = ik.newton(arm2, target, np.array([0.2, 0.7]))
    assert r.inverse == "svd" and r.success
    assert_allclose(arm2.pose(r.q), target, atol=1e-6)


def test_an_out_of_reach_message_keeps_how_the_run_ended():
    """Out of reach is the reason; the cap, or a joint on its limit, is how it ended: both are said."""
    q0 = deg(90, 0, 8)
    slow = ik.newton(PS05_ARM, [25, 5], q0, alpha=0.000275, max_iter=50)
    assert slow.status == "out_of_reach" and slow.message.endswith("after the whole cap of 50 iterations")
    stretched = ik.newton(PS05_ARM, [25, 5], q0)
    assert stretched.status == "out_of_reach" and stretched.nit < 50
    assert stretched.message.endswith(f"after {stretched.nit} iterations, when its steps stopped moving the arm, "
                                      "with l2 = 10 on its limit")       # (why before the cap: it said nothing)
    # gradient descent at the sheet's α bounces about out there: 14.83 at k = 47, 41.47 at the cap
    bouncing = ik.gradient_descent(PS05_ARM, [-22, -22], q0, alpha=0.01)
    assert bouncing.status == "out_of_reach" and bouncing.message.endswith(
        "the run ended at ‖e‖ = 41.47 after the whole cap of 500 iterations, with l2 = 5 on its limit; its steps "
        "overshoot (‖e‖ was down to 14.83 at k = 47), so a smaller step size α gets nearer")
    nearer = ik.gradient_descent(PS05_ARM, [-22, -22], q0, alpha=0.002)
    assert nearer.status == "out_of_reach" and nearer.error == pytest.approx(np.hypot(22, 22) - 20, abs=1e-3)


@pytest.mark.parametrize("method, alpha", [("newton", 1.0), ("newton", 0.1), ("gradient", None)])
def test_a_pose_no_configuration_takes_is_out_of_reach(method, alpha):
    """(−8.5, 10) with θ = 5° has no solution (closed_form: the quadratic in l2 has no real root), so
    a run that hits the cap is out of reach; it was told that "a smaller step size α helps"."""
    t = [-8.5, 10, np.radians(5)]
    assert closed_form.pose_solutions(t).size == 0
    r = ik.solve(PS05_ARM, t, Q0, method, alpha)
    assert r.status == "out_of_reach" and "step size" not in r.message.replace("no step size α helps", "")
    assert r.message.startswith("target pose out of reach: no configuration with l2 in [5, 10] puts the tip "
                                "at (-8.5, 10) with heading θ = 5°")
    # the fast path renames its runs too (a run that bounces about for 500 steps need not end as
    # solve's does: at α = 1 two of these stall on l2's limit after 191 and 292 steps)
    batch = ik.solve_batch(PS05_ARM, t, [Q0, deg(30, 60, 8), deg(-120, 45, 6)], method, alpha).status
    assert batch[0] == "out_of_reach" and set(batch) <= {"out_of_reach", "limit"}


def test_a_reachable_pose_and_a_pose_stuck_on_a_limit_keep_their_status():
    """The pose check renames only runs that hit the cap or stall off the limits: (5, 10, 45°) needs l2
    outside [5, 10] and stays "limit" (notebook 06 says so); a pose that exists still converges."""
    assert ik.newton(PS05_ARM, [5, 10, np.radians(45)], Q0).status == "limit"
    assert ik.newton(PS05_ARM, PS05_ARM.pose(deg(30, 60, 8)), Q0).success


@pytest.mark.parametrize("target, says", [
    ([0.0, 0.0], "another start may still reach the target"),      # reachable: l2 = 10, α2 = 180°
    ([5, 10, np.radians(123)], "another start may still reach the target"),    # a pose with a solution
    ([5, 10, np.radians(45)], "no configuration within the limits puts the tip at (5, 10) with heading θ = 45° "
                              "(closed_form.pose_solutions finds none)"),
])
def test_a_run_stuck_on_a_limit_says_whether_the_target_is_there_to_reach(target, says):
    """"Stuck at a joint limit" is where this start led; the base (0, 0) read as unreachable."""
    r = ik.newton(PS05_ARM, target, Q0)
    assert r.status == "limit" and r.message.startswith("stuck at a joint limit") and says in r.message


@pytest.mark.parametrize("method", ["newton", "gradient"])
def test_a_pose_whose_heading_was_written_in_degrees_is_told_radians(method):
    """θ = 45 is 45 rad, 2578°: the run fails, and its message says how to write 45°. A heading
    within a full turn gets no such hint."""
    r = ik.solve(PS05_ARM, [5, 10, 45], Q0, method)
    assert not r.success and r.status in ("limit", "out_of_reach")
    assert "heading θ = 45 rad = 2578° (closed_form.pose_solutions finds none; θ is in radians here: for 45° " \
           "write np.radians(45))" in r.message
    assert "radians" not in ik.solve(PS05_ARM, [5, 10, -np.pi / 4], Q0, method).message


# ---- from a mutation run: behaviours no test pinned (each test failed on its mutant) ----


# ik.py:519 — _why_stopped's reach test read t[1] (mutant: hypot(t[0], t[0]))
def test_a_target_out_of_reach_along_y_is_out_of_reach():
    r = ik.newton(ARM, [0.0, 25.0], Q0)
    assert r.status == "out_of_reach" and "out of reach" in r.message
    assert_allclose(ARM.position(r.q), [0, 20], atol=1e-6)
    b = ik.solve_batch(ARM, [0.0, 25.0], [Q0, deg(0, 30, 6)])
    assert b.status.tolist() == ["out_of_reach", "out_of_reach"]


# ik.py:521 — with limits="clip" a run that stalls on a joint limit is status "limit" (mutant: "stalled")
def test_a_run_pinned_on_l2s_lower_limit_reports_limit():
    # from straight up with l2 = 5, (0, 3) needs l2 < 5: Newton's step points out of the limit at once
    r = ik.newton(ARM, [0.0, 3.0], deg(90, 0, 5))
    assert r.status == "limit" and r.nit == 0 and "l2 = 5" in r.message
    b = ik.solve_batch(ARM, [0.0, 3.0], [deg(90, 0, 5)])
    assert b.status.tolist() == ["limit"]
    assert ik.newton(ARM, [0.0, 3.0], deg(90, 0, 5), limits="ignore").status == "converged"


# ik.py:317-318 — solve's defaults: gradient descent's α is the sheet's 0.01, the cap 500
def test_solve_defaults_are_the_sheets():
    r = ik.solve(ARM, T, Q0, method="gradient", max_iter=1)
    assert r.alpha == 0.01
    assert_allclose(r.qs[1], Q0 + 0.01 * ik.gradient_step(ARM.jacobian(Q0), T - ARM.position(Q0)))
    assert ik.solve(ARM, T, Q0, method="newton").alpha == 1.0
    r = ik.solve(ARM, [5.0, 10.0], Q0, method="gradient", alpha=1e-4)
    assert r.status == "max_iter" and r.nit == 500


# ik.py:635 — a batch start that already solves a pose target at a singular J is converged, as solve says
def test_a_batch_start_on_a_singular_solution_is_converged():
    q = deg(0, 90, 8)                                   # det of the pose Jacobian = 10 cos α2 = 0
    target = ARM.pose(q)
    assert ik.newton(ARM, target, q).status == "converged"
    b = ik.solve_batch(ARM, target, [q, q])
    assert b.status.tolist() == ["converged", "converged"] and b.nit.tolist() == [0, 0]


# ik.py:685 — the fast path's rank test is pinv.pseudo_inverse's: NaN at the same near-singular J
def test_fast_newton_steps_are_nan_exactly_where_newton_step_is():
    d = np.array([5e-11, 1e-9])                        # σ_min/σ_max of J: below / above RANK_TOL
    J = np.stack([np.array([[10.0, 0, 0], [0, 10.0 * x, 0]]) for x in d])
    e = np.ones((len(d), 2))
    with np.errstate(all="ignore"):
        fast, slow = ik._newton_steps(J, e, "right"), ik.newton_step(J, e, "right")
    assert np.isnan(slow[0]).all() and np.isfinite(slow[1]).all()
    assert_allclose(fast, slow)                        # (NaN where NaN)


# ik.py:142 — the gradient, like E, is defined outside the limits (the sheet's plain Newton goes there)
def test_gradient_outside_the_limits_matches_central_differences_of_E():
    q = deg(40, -30, 1.18)
    g = ik.gradient(ARM, T, q)
    assert_allclose(g, central_differences(lambda v: ik.error_function(ARM, T, v), q), atol=1e-6)


# ik.py:65 — newton_step's default λ is 0.1, as solve's
def test_newton_steps_default_damping_is_a_tenth():
    J, e = ARM.jacobian(Q0), T - ARM.position(Q0)
    assert_allclose(ik.newton_step(J, e, "damped"), pinv.damped(J, 0.1) @ e)


# ik.py:436 — only revolute joints with NO limits are wrapped to (−π, π]; a one-sided limit is kept
def test_a_revolute_joint_with_a_one_sided_limit_is_not_wrapped():
    arm = Arm(revolute("a", (0.0, np.inf)), link(1.0))
    r = ik.newton(arm, [np.cos(4.0), np.sin(4.0)], [3.0])
    assert r.success and abs(r.q[0] - 4.0) < 1e-6


# arm.py:213 — a batch with one bad start names the joint, as a single q does (mutant: reshape(1, n) fails)
def test_a_batch_outside_the_limits_names_the_joint():
    with pytest.raises(ValueError, match=r"l2 = 12 is outside its limits \[5, 10\]"):
        ARM.check([[0.0, 0.0, 8.0], [0.0, 0.0, 12.0]])
    with pytest.raises(ValueError, match=r"l2 = 12 is outside its limits"):
        ik.solve_batch(ARM, T, [[0.0, 0.0, 8.0], [0.0, 0.0, 12.0]])


# arm.py:84 — a prismatic joint without a label is labelled by its name (mutant `label and name`: None,
# and then the IK table's header fails with TypeError)
def test_an_unlabelled_prismatic_joint_is_labelled_by_its_name():
    arm = Arm(revolute("a"), link(2.0), prismatic("d", (1.0, 3.0)))
    assert [j.label for j in arm.joints] == ["a", "d"]
    assert "T(d in [1, 3])" in repr(arm)
    assert "d" in ik.newton(arm, [2.0, 2.0], [0.3, 2.0]).table().splitlines()[0]


# solve_batch's fast Newton step took det JJᵀ from JJᵀ rounded, which hides a rank loss (see
# test_pinv): on the stretched arm with l2 frozen on its limit it took a wrong step where solve took
# the SVD's, and the basin map labelled the start (120°, 0°) at l2 = 5 for t = (−12, 3) with the
# other branch.
def test_the_fast_newton_step_sees_the_rank_loss_of_a_frozen_stretched_arm():
    q = deg(120, 0, 5)
    J = PS05_ARM.jacobian(q) * [1.0, 1.0, 0.0]          # l2 frozen: columns 1 and 2 parallel (rank 1)
    e = np.array([-12.0, 3.0]) - PS05_ARM.position(q)
    assert np.isnan(ik._newton_steps(J[None], e[None], "right")).all()
    r = ik.solve(PS05_ARM, [-12, 3], q, alpha=0.3, max_iter=150)
    b = ik.solve_batch(PS05_ARM, [-12, 3], q[None], alpha=0.3, max_iter=150)
    assert (b.status[0], b.nit[0]) == (r.status, r.nit)
    assert_allclose(b.q[0], r.q, atol=1e-9)


# From a read of the package as a student (its docstrings against its behaviour).
def test_deg_refuses_a_list_which_it_would_leave_in_degrees():
    with pytest.raises(ValueError, match=r"deg takes the joint values as separate numbers, deg\(90, 0, 8\)"):
        deg([90, 0, 8])


def test_newton_step_refuses_the_right_inverse_of_a_tall_jacobian():
    with pytest.raises(ValueError, match="inverse='right' needs a wide Jacobian, but J is 3×2: use 'svd' or 'damped'"):
        ik.newton_step(np.ones((3, 2)), [1.0, 2.0, 3.0])


def test_a_batched_result_has_no_table_and_is_told_so():
    batch = ik.solve_batch(PS05_ARM, [5, 10], [Q0, deg(30, 60, 8)])
    with pytest.raises(ValueError, match=r"got a batched IKResult \(q of shape \(2, 3\)\)"):
        batch.table()


def test_a_start_outside_the_limits_is_named():
    with pytest.raises(ValueError, match=r"^q0: l2 = 12 is outside its limits \[5, 10\]"):
        ik.newton(PS05_ARM, [5, 10], deg(90, 0, 12))


def test_error_names_a_target_without_coordinates():
    with pytest.raises(ValueError, match=r"^target must have shape \(\.\.\., m\)"):
        ik.error(5, [1.0, 2.0])


def test_respect_limits_takes_lists():
    q, t = deg(0, -90, 5), np.array([-5.0, 12.0])
    x, J = PS05_ARM.kinematics(q)
    dq = ik.newton_step(J, t - x)
    expected = ik.respect_limits(PS05_ARM, t, q, J, t - x, dq, alpha=1.0)
    as_lists = ik.respect_limits(PS05_ARM, t.tolist(), q.tolist(), J.tolist(), (t - x).tolist(), dq.tolist(), 1.0)
    assert_allclose(as_lists, expected)
