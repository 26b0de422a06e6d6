"""What a plan does to a free-floating base, against Pinocchio with a free-flyer root carrying the base body.

* the whole system's momentum (base body + arm) stays zero at every sample with the predicted base twist;
* the predicted base pose equals an independent integration (Pinocchio's centroidal momentum matrix for the
  twist, scipy's DOP853 for the pose, the joints interpolated by cubic Hermite splines);
* a small base moves, a huge one does not (its drift and turn scale as 1/mass).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline
from scipy.spatial.transform import Rotation

from base_reaction_planner.core import planner
from base_reaction_planner.core.errors import InvalidRequest
from base_reaction_planner.core.model.vectors import skew
from base_reaction_planner.core.spacecraft.base_body import BaseBody
from base_reaction_planner.core.spacecraft.free_floating import predict
from helpers.pinocchio_oracle import FreeFlyingArm
from helpers.space_arm import CHAIN, URDF, problem

SMALL = BaseBody(100.0, [0.1, -0.05, -0.4], [12.0, 0.5, -0.3, 15.0, 0.2, 10.0])
HUGE = BaseBody(1e9, [0.1, -0.05, -0.4], [1.2e8, 0.0, 0.0, 1.5e8, 0.0, 1.0e8])


@pytest.fixture(scope="module")
def plan():
    return planner.plan(problem(), "global", "force")


@pytest.fixture(scope="module")
def small(plan):
    return predict(plan, SMALL)


def test_the_total_momentum_stays_zero(plan, small):
    oracle = FreeFlyingArm(URDF, CHAIN, SMALL)
    scale = max(np.linalg.norm(oracle.total_momentum(np.zeros(3), np.eye(3), np.zeros(6), q, qd))
                for q, qd in zip(plan.positions, plan.velocities))
    assert scale > 1.0  # the arm alone carries momentum
    twists = np.hstack([small.base_velocity, small.base_angular_velocity])
    for k in range(plan.time.size):
        h = oracle.total_momentum(small.base_position[k], small.base_rotation[k], twists[k], plan.positions[k],
                                  plan.velocities[k])
        assert np.linalg.norm(h) <= 1e-9 * scale, (k, h)


def test_the_base_pose_is_an_independent_integration(plan, small):
    oracle = FreeFlyingArm(URDF, CHAIN, SMALL)
    q = CubicHermiteSpline(plan.time, plan.positions, plan.velocities)
    qd = q.derivative()

    def rates(t, y):
        twist = oracle.zero_momentum_twist(q(t), qd(t))
        rot = y[3:].reshape(3, 3)
        return np.concatenate([rot @ twist[:3], (rot @ skew(twist[3:])).ravel()])

    sol = solve_ivp(rates, (0.0, plan.time[-1]), np.concatenate([np.zeros(3), np.eye(3).ravel()]),
                    t_eval=plan.time, method="DOP853", rtol=1e-11, atol=1e-13)
    positions, rotations = sol.y[:3].T, sol.y[3:].T.reshape(-1, 3, 3)
    drift, turn = small.position_drift, small.attitude_change[0]
    assert drift > 0.01 and turn > 0.1  # a 100 kg base under a 102 kg arm moves
    assert np.max(np.linalg.norm(positions - small.base_position, axis=1)) <= 1e-6 * drift
    angle = Rotation.from_matrix(np.swapaxes(rotations, 1, 2) @ small.base_rotation).magnitude()
    assert np.max(angle) <= 1e-6 * turn


def test_the_tool_in_inertial_space(plan, small):
    """The tool point is the base pose applied to FK; its distance from the line and the goal are measured."""
    world = small.base_position + np.einsum("nij,nj->ni", small.base_rotation, plan.ee_position)
    np.testing.assert_allclose(small.tool_position, world, atol=1e-12)
    assert small.goal_miss == pytest.approx(np.linalg.norm(world[-1] - plan.problem.goal), rel=1e-12)
    assert small.max_line_deviation <= small.goal_miss + 1e-12  # the end is off the line by at most its miss
    assert small.line_deviation[0] == pytest.approx(0.0, abs=1e-9)


def test_a_huge_base_stays_put(plan, small):
    """A 1e9 kg base barely moves, and twice as heavy and stiff a base moves half as far (the motion vanishes
    as 1/mass once the base outweighs the arm)."""
    huge = predict(plan, HUGE)
    assert huge.position_drift <= 1e-5 * small.position_drift
    assert huge.attitude_change[0] <= 1e-5 * small.attitude_change[0]
    assert huge.goal_miss <= 1e-5 and huge.max_line_deviation <= 1e-5
    twice = predict(plan, BaseBody(2 * HUGE.mass, HUGE.center_of_mass, 2 * HUGE.inertia))
    assert twice.position_drift / huge.position_drift == pytest.approx(0.5, rel=1e-5)
    assert twice.attitude_change[0] / huge.attitude_change[0] == pytest.approx(0.5, rel=1e-5)


def test_the_fixed_plan_turns_a_small_base_more_than_global(plan, small):
    fixed = predict(planner.plan(problem(), "fixed", "force"), SMALL)
    assert fixed.attitude_change[0] > small.attitude_change[0]


def test_gravity_has_no_free_floating_prediction(plan):
    grounded = dataclasses.replace(plan, problem=problem(chain=dataclasses.replace(CHAIN, gravity=np.array([0, 0, -9.81]))))
    with pytest.raises(InvalidRequest, match="without gravity"):
        predict(grounded, SMALL)


@pytest.mark.parametrize("mass, inertia, words", [
    (0.0, [1, 0, 0, 1, 0, 1], "mass"), (-3.0, [1, 0, 0, 1, 0, 1], "mass"), (10.0, [1, 2, 0, 1, 0, 1], "definite"),
    (10.0, [1, 0, 0, 1, 0, float("nan")], "finite"),
])
def test_a_bad_base_body_is_refused(mass, inertia, words):
    with pytest.raises(InvalidRequest, match=words):
        BaseBody(mass, [0, 0, 0], inertia)
