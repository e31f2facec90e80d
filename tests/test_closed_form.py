import numpy as np
import pytest
from numpy.testing import assert_allclose

from planar_arm import PS05_ARM, closed_form, deg

from conftest import random_q


@pytest.mark.parametrize("target", [(5.0, 10.0), (3.0, 0.0), (-12.0, 7.0), (0.5, -0.2)])
def test_every_member_of_the_family_reaches_the_target(target):
    fam = closed_form.position_family(target)
    ok = ~np.isnan(fam.q[..., 2])
    assert ok.any()
    assert_allclose(PS05_ARM.position(fam.q[ok]), np.broadcast_to(target, (ok.sum(), 2)), atol=1e-9)
    assert np.all(fam.q[0][ok[0], 1] >= 0) and np.all(fam.q[1][ok[1], 1] <= 0)


def test_which_lengths_reach_a_near_target():
    # r = 3 needs |10 − l2| ≤ 3, i.e. l2 ≥ 7
    fam = closed_form.position_family([3.0, 0.0], l2=[5.0, 6.9, 7.1, 10.0])
    assert_allclose(np.isnan(fam.q[0, :, 0]), [True, True, False, False])


def test_the_sheet_target_is_reached_by_every_length():
    fam = closed_form.position_family([5.0, 10.0])
    assert not np.isnan(fam.q).any()           # |10 − l2| ≤ 5 < ‖t‖ = 11.18 < 10 + l2


@pytest.mark.parametrize("seed", range(5))
def test_pose_solutions_are_the_roots_of_the_quadratic(seed):
    rng = np.random.default_rng(seed)
    q = random_q(rng, 1)[0]
    target = PS05_ARM.pose(q)
    sols = closed_form.pose_solutions(target)
    assert 1 <= len(sols) <= 2
    assert np.min(np.abs(sols[:, 2] - q[2])) < 1e-9
    for s in sols:
        p = PS05_ARM.pose(s)
        assert_allclose(p[:2], target[:2], atol=1e-9)
        assert_allclose(np.cos(p[2] - target[2]), 1.0)


def test_unreachable_pose_has_no_solution():
    assert closed_form.pose_solutions([5.0, 10.0, np.radians(45)]).shape == (0, 3)
    assert closed_form.pose_solutions([30.0, 0.0, 0.0]).shape == (0, 3)


def test_closed_form_jacobian_at_the_start():
    assert_allclose(closed_form.jacobian(deg(90, 0, 8)), [[-18, -8, 0], [0, 0, 1]], atol=1e-12)


@pytest.mark.parametrize("f, bad", [(closed_form.position_family, [1.0, 2.0, 3.0]),
                                    (closed_form.pose_solutions, [1.0, 2.0]),
                                    (closed_form.position_family, [np.nan, 1.0])])
def test_bad_targets(f, bad):
    with pytest.raises(ValueError, match="target"):
        f(bad)


# ---- from a mutation run: behaviours no test pinned (each test failed on its mutant) ----


# closed_form.py:118 — the family's default sampling is 201 lengths over l2's limits, as documented
def test_position_family_default_samples_201_lengths():
    fam = closed_form.position_family([5.0, 10.0])
    assert fam.l2.shape == (201,) and fam.l2[0] == 5 and fam.l2[-1] == 10 and fam.q.shape == (2, 201, 3)


# closed_form.py:175 — a pose whose l2 sits ON a limit has its solution (mutant hi − 1e-12: the root
# l2 = 10, computed as 10 + a few ulp, is dropped and pose_solutions says "no solution")
@pytest.mark.parametrize("q", [deg(30, 60, 10), deg(-20, 45, 10), deg(10, -70, 10), deg(30, 60, 5), deg(100, -30, 5)])
def test_pose_solutions_include_configurations_on_l2s_limits(q):
    sols = closed_form.pose_solutions(PS05_ARM.pose(q))
    assert len(sols) >= 1
    assert np.min(np.abs(sols - q).max(axis=1)) < 1e-9


# A pose at α2 = ±90° (the singular pose Jacobian) is a double root of the quadratic: its discriminant
# is 0, and rounded it came out a few 1e-15 below 0 for about 4 poses in 10, so pose_solutions said
# "no solution" for the pose of a configuration within the limits.
def test_pose_solutions_find_the_double_root_at_a_right_angle_elbow():
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = np.array([rng.uniform(-np.pi, np.pi), rng.choice([np.pi / 2, -np.pi / 2]), rng.uniform(5, 10)])
        sols = closed_form.pose_solutions(PS05_ARM.pose(q))
        assert 1 <= len(sols) <= 2
        assert np.min(np.abs(sols - q).max(axis=1)) < 1e-6
        assert_allclose(PS05_ARM.pose(sols), np.broadcast_to(PS05_ARM.pose(q), sols.shape), atol=1e-9)
