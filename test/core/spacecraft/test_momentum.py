"""The momentum budget: the arm's linear and angular momentum about the base origin (base held), per sample.

Checked against Pinocchio (its centroidal momentum, moved to the base origin) and against the held base's
identities P(t) − P(0) = −∫F₀ dt and L(t) − L(0) = −∫N₀ dt (zero gravity).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson

from base_reaction_planner.core import planner
from helpers.pinocchio_oracle import PinocchioArm, assert_rel_close
from helpers.planning_fixtures import report_plan
from helpers.space_arm import CHAIN, problem
from helpers.urdf_cases import CASES


@pytest.fixture(scope="module")
def fine_plan():
    """The space arm's global plan on a 1 ms grid, so that the identities can be checked by quadrature."""
    return planner.plan(problem(sample_period=0.001), "global", "force")


@pytest.mark.parametrize("method", ["fixed", "pinv", "global"])
def test_momentum_equals_pinocchio_s_at_every_sample(method):
    plan = planner.plan(problem(), method, "force")
    arm = PinocchioArm(CHAIN, CASES["space_arm_7dof"])
    for k in range(0, plan.time.size, 5):
        linear, angular = arm.momentum(plan.positions[k], plan.velocities[k])
        assert_rel_close(plan.linear_momentum[k], linear, 1e-9, "P")
        assert_rel_close(plan.angular_momentum[k], angular, 1e-9, "L")


def test_the_held_base_identities(fine_plan):
    """The momentum is the integral of minus the wrench: it is computed from the kinematics, so this checks both."""
    t = fine_plan.time
    for momentum, wrench, what in ((fine_plan.linear_momentum, fine_plan.base_force, "P"),
                                   (fine_plan.angular_momentum, fine_plan.base_moment, "L")):
        change = momentum - momentum[0]
        integral = -cumulative_simpson(wrench, x=t, axis=0, initial=0.0)
        scale = np.max(np.abs(momentum))
        assert np.max(np.abs(change - integral)) <= 1e-6 * scale, what
        assert np.max(np.abs(momentum[[0, -1]])) <= 1e-9 * scale  # at rest at both ends


def test_the_summary_carries_the_peaks_and_global_lowers_them_on_the_space_arm():
    fixed, best = (planner.plan(problem(), m, "force") for m in ("fixed", "global"))
    for plan in (fixed, best):
        s = plan.summary
        assert s.peak_linear_momentum == pytest.approx(np.max(np.linalg.norm(plan.linear_momentum, axis=1)), rel=0)
        assert s.peak_angular_momentum == pytest.approx(np.max(np.linalg.norm(plan.angular_momentum, axis=1)), rel=0)
    assert best.summary.peak_angular_momentum < 0.8 * fixed.summary.peak_angular_momentum


def test_a_jump_s_impulse_is_the_momentum_step():
    """``report``'s velocity jumps: each listed impulse is −ΔP, −ΔL of the momentum the plan reports around it."""
    plan = report_plan("report", "force")
    jump = plan.jumps[len(plan.jumps) // 2]
    k = int(np.argmin(np.abs(plan.time - jump.time)))
    assert abs(plan.time[k] - jump.time) < 1e-9
    before = dataclasses.replace(plan, velocities=np.array([jump.velocity_before]), positions=plan.positions[k:k + 1])
    assert before.positions.shape == (1, plan.positions.shape[1])
    from base_reaction_planner.core.model.newton_euler import momentum

    p0, l0 = momentum(plan.problem.chain, plan.positions[k], jump.velocity_before)
    p1, l1 = momentum(plan.problem.chain, plan.positions[k], jump.velocity_after)
    np.testing.assert_allclose(jump.impulse_force, -(p1 - p0)[0], atol=1e-12)
    np.testing.assert_allclose(jump.impulse_moment, -(l1 - l0)[0], atol=1e-12)
    np.testing.assert_allclose(plan.angular_momentum[k], l1[0], atol=1e-9)  # the sample carries the after side
