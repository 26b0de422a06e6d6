"""Tests that catch wrong results: each kills a hand-made mutant of the core that the suite once let live.

* ``checks.check_limits`` ignoring a bound: every bound, both sides, is tested;
* ``local``'s braking cubic replaced by a linear ramp: ``local`` must end with q̈ = 0 and no wrench;
* ``report``'s final stop not recorded: its jump list is one jump per step start plus the stop at T;
* Hooke–Jeeves shrinking by 0.25 instead of the report's 0.5: the exploration steps are checked;
* the J̇ q̇ term dropped from the acceleration resolution: J q̈ + J̇ q̇ = v̇ at every sample of every plan.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest
from planning_fixtures import REPORT_DURATION, report_plan, with_joint

from base_reaction_planner.core import planner
from base_reaction_planner.core import checks
from base_reaction_planner.core.errors import JointLimitViolation
from base_reaction_planner.core.methods.stepwise.hooke_jeeves import hooke_jeeves
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from base_reaction_planner.core.cost import COST_CASES

METHODS = ("fixed", "pinv", "local", "report", "global")


# --- check_limits: every bound ------------------------------------------------------------------


def _with_limits(plan, joint, **limits):
    problem = dataclasses.replace(plan.problem, chain=with_joint(plan.problem.chain, joint, **limits))
    return dataclasses.replace(plan, problem=problem)


def test_check_limits_passes_a_plan_within_every_limit():
    plan = report_plan("fixed", "force")
    inside = _with_limits(plan, "joint_4", lower=2.1, upper=2.5, velocity=0.4)
    assert checks.check_limits(inside) is inside


@pytest.mark.parametrize("joint, limits, quantity, outside", [
    ("joint_4", dict(lower=2.1597), "position", lambda x: x < 2.1597),  # the mutant: lower bounds ignored
    ("joint_2", dict(upper=0.6), "position", lambda x: x > 0.6),
    ("joint_3", dict(velocity=1.0), "velocity", lambda x: x > 1.0),  # +side: q̇₃ reaches +1.49 rad/s
])
def test_check_limits_refuses_each_bound(joint, limits, quantity, outside):
    plan = _with_limits(report_plan("fixed", "force"), joint, **limits)
    with pytest.raises(JointLimitViolation, match=f"takes {joint} to {quantity} ") as info:
        checks.check_limits(plan)
    assert outside(float(re.search(rf"to {quantity} ([-0-9.e+]+) \S+ at", str(info.value)).group(1)))


def test_check_limits_refuses_the_negative_side_of_a_velocity_limit():
    plan = report_plan("fixed", "force")
    reversed_ = dataclasses.replace(plan, velocities=-plan.velocities)  # q̇₄ now in [−0.376, 0.152] rad/s
    assert checks.check_limits(_with_limits(reversed_, "joint_4", velocity=0.4))
    with pytest.raises(JointLimitViolation, match=r"joint_4 to velocity -0\.3\d* rad/s at .* outside \[-0\.3, 0\.3\]"):
        checks.check_limits(_with_limits(reversed_, "joint_4", velocity=0.3))


def test_a_plan_below_a_lower_limit_is_never_returned():
    """The issue's case end to end: fixed takes joint_4 to 2.1097 rad, below 2.1597."""
    plan = report_plan("fixed", "force")
    problem = dataclasses.replace(plan.problem, chain=with_joint(plan.problem.chain, "joint_4", lower=2.1597))
    with pytest.raises(JointLimitViolation):
        planner.plan(problem, "fixed", "force")


# --- local ends at rest, without a wrench --------------------------------------------------------


@pytest.mark.parametrize("case", COST_CASES)
def test_local_ends_with_zero_acceleration_and_no_base_wrench(case):
    plan = report_plan("local", case)
    assert np.max(np.abs(plan.accelerations[-1])) <= 1e-12
    assert np.linalg.norm(plan.base_force[-1]) <= 1e-10 and np.linalg.norm(plan.base_moment[-1]) <= 1e-10


def test_local_brakes_with_the_cubic():
    """q̇_r(t) = q̇_r(t_b)(1 − 3s² + 2s³), s = (t − t_b)/(T − t_b), over the braking phase."""
    plan = report_plan("local", "force")
    t_b = REPORT_DURATION - 0.5
    k_b = int(np.argmin(np.abs(plan.time - t_b)))
    s = (plan.time[k_b:] - t_b) / (REPORT_DURATION - t_b)
    np.testing.assert_allclose(plan.velocities[k_b:, 0], plan.velocities[k_b, 0] * (1 - 3 * s**2 + 2 * s**3),
                               rtol=0, atol=1e-12)
    assert abs(plan.velocities[k_b, 0]) > 1e-3


# --- local's acceleration steps --------------------------------------------------------------------


def test_local_counts_an_acceleration_step_at_every_step_boundary():
    plan = report_plan("local", "force")
    steps = plan.acceleration_steps
    np.testing.assert_allclose([s.time for s in steps], np.arange(1, 16) * 0.1, atol=1e-12)  # incl. brake start 1.5
    s = plan.summary
    assert s.acceleration_step_count == 15
    assert s.max_acceleration_step == max(np.max(np.abs(a.acceleration_after - a.acceleration_before)) for a in steps)
    assert s.max_force_step == pytest.approx(max(np.linalg.norm(a.force_after - a.force_before) for a in steps))
    assert s.max_acceleration_step > 0.1 and s.max_force_step > 0.5
    note = [n for n in plan.notes if "accelerations step at 15 step boundaries" in n]
    assert note and f"{s.max_force_step:.4g} N" in note[0]
    chain = plan.problem.chain
    for step in steps:
        k = int(np.argmin(np.abs(plan.time - step.time)))
        assert abs(plan.time[k] - step.time) <= 1e-12
        # the sample carries the after side, for q̈ and the wrench alike
        np.testing.assert_allclose(plan.accelerations[k], step.acceleration_after, atol=1e-8)
        np.testing.assert_allclose(plan.base_force[k], step.force_after, atol=1e-7)
        # and both sides are the RNEA of the same state with either acceleration
        for qdd, force, moment in ((step.acceleration_before, step.force_before, step.moment_before),
                                   (step.acceleration_after, step.force_after, step.moment_after)):
            dyn = ne.inverse_dynamics(chain, plan.positions[k], plan.velocities[k], qdd)
            np.testing.assert_allclose(dyn.base_force[0], force, atol=1e-7)
            np.testing.assert_allclose(dyn.base_moment[0], moment, atol=1e-7)
        # the before side is what the samples approach from the left
        left = 2 * plan.accelerations[k - 1] - plan.accelerations[k - 2]
        assert np.max(np.abs(left - step.acceleration_before)) < 0.3 * step.size + 1e-3


@pytest.mark.parametrize("method", ["fixed", "pinv", "global", "report"])
def test_other_methods_declare_no_acceleration_steps(method):
    plan = report_plan(method, "force")
    assert plan.acceleration_steps == () and plan.summary.acceleration_step_count == 0


# --- report's jumps ----------------------------------------------------------------------------------


@pytest.mark.parametrize("case", COST_CASES)
def test_report_jumps_once_per_step_start_and_once_at_the_stop(case):
    plan = report_plan("report", case)
    np.testing.assert_allclose([j.time for j in plan.jumps], np.arange(21) * 0.1, atol=1e-12)
    assert plan.summary.impulse_count == 21
    last = plan.jumps[-1]
    assert np.all(last.velocity_after == 0.0)
    np.testing.assert_allclose(last.velocity_before, plan.velocities[-1], atol=1e-12)
    p, l0 = ne.momentum(plan.problem.chain, plan.positions[-1], plan.velocities[-1])
    np.testing.assert_allclose(last.impulse_force, p[0], rtol=1e-12, atol=1e-12)  # −ΔP = P before the stop
    np.testing.assert_allclose(last.impulse_moment, l0[0], rtol=1e-12, atol=1e-12)


# --- Hooke–Jeeves halves its step --------------------------------------------------------------------


def test_hooke_jeeves_halves_its_step_when_nothing_improves():
    """From the minimum itself no move improves: the explored offsets are 0.1, 0.05, 0.025, … down to the tolerance."""
    seen = []

    def f(x):
        seen.append(float(x[0]))
        return float(x[0] ** 2)

    result = hooke_jeeves(f, [0.0], initial_step=0.1, tolerance=1e-3)
    offsets = sorted({abs(x) for x in seen if x != 0.0}, reverse=True)
    assert offsets == pytest.approx([0.1 * 0.5**k for k in range(7)], rel=1e-12)  # 0.1 … 0.0015625 ≥ 1e-3
    assert result.x[0] == 0.0 and result.evaluations == 1 + 2 * 7


def test_hooke_jeeves_explores_a_step_equal_to_the_tolerance():
    """The search goes on while step ≥ tolerance: 0.1/8 is exactly the fourth step (powers of two are exact)."""
    seen = []
    hooke_jeeves(lambda x: seen.append(float(x[0])) or float(x[0] ** 2), [0.0], initial_step=0.1,
                 tolerance=0.1 / 8)
    assert sorted({abs(x) for x in seen if x != 0.0}, reverse=True) == [0.1, 0.05, 0.025, 0.0125]


def test_hooke_jeeves_pattern_moves_double_the_last_move():
    """f = (x − 10)² from 0, step 1. By the method's definition: explore to 1; pattern point 1 + (1 − 0) = 2, explore
    to 3; pattern 3 + (3 − 1) = 5, explore to 6; 6 + 3 = 9, explore to 10; 10 + 4 = 14 explores to 13, no better
    than 10: the pattern stops, the step shrinks and nothing improves any more. The improving points:"""
    improved, best = [], [np.inf]

    def f(x):
        value = float((x[0] - 10.0) ** 2)
        if value < best[0]:
            best[0] = value
            improved.append(float(x[0]))
        return value

    result = hooke_jeeves(f, [0.0], initial_step=1.0, tolerance=0.5)
    assert improved == [0.0, 1.0, 2.0, 3.0, 5.0, 6.0, 9.0, 10.0]  # the start, then the improvements
    assert result.x[0] == 10.0 and result.value == 0.0


# --- J q̈ + J̇ q̇ = v̇ at every sample ----------------------------------------------------------------


@pytest.mark.parametrize("case", COST_CASES)
@pytest.mark.parametrize("method", METHODS)
def test_the_end_effector_acceleration_is_the_path_s_at_every_sample(method, case):
    plan = report_plan(method, case)
    chain = plan.problem.chain
    _, v, vdot = plan.problem.path().evaluate(plan.time)
    jac = kin.jacobian(chain, plan.positions)
    acc = np.einsum("nij,nj->ni", jac, plan.accelerations) + kin.bias_acceleration(chain, plan.positions,
                                                                                   plan.velocities)
    np.testing.assert_allclose(acc, vdot, rtol=0, atol=1e-9 * np.max(np.abs(vdot)))
    np.testing.assert_allclose(np.einsum("nij,nj->ni", jac, plan.velocities), v, rtol=0,
                               atol=1e-9 * np.max(np.abs(v)))
