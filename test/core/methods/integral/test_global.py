"""The global, integral-cost method: rest to rest, optimal, converged, within limits.

J is always compared under the same weights on the same output grid (trapezoid), computed
here from each plan's own wrench. Expected ranges (the gain over ``fixed``) are the issue's
measurements, asserted as ranges, not as our outputs.
"""

from __future__ import annotations

import inspect
import re

import numpy as np
import pytest

from base_reaction_planner import parameters
from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import FORCE, MOMENT, WRENCH_COSTS, Objective
from base_reaction_planner.core.errors import InvalidStartState, JointLimitViolation, PlanningError
from base_reaction_planner.core.methods.integral import refinement as global_planner
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.problem import PlanningProblem
from helpers.planning_fixtures import (
    REPORT_START,
    cost_of,
    report_plan,
    report_problem,
    seven_plan,
    seven_problem,
    tracking_error,
    with_joint,
    wrench_mismatch,
)

BASELINES = ("fixed", "pinv", "local")


def _weights(case):
    return {"force": FORCE, "moment": MOMENT, "combined": report_plan("global", "combined").weights}[case]


def _history(plan) -> list[tuple[int, float]]:
    text = " ".join(plan.notes)
    return [(int(k), float(v)) for k, v in re.findall(r"(\d+) intervals: J = ([-+0-9.eE]+)", text)]


def _respects_limits(plan) -> bool:
    chain = plan.problem.chain
    return bool(np.all(plan.positions >= chain.lower_limits) and np.all(plan.positions <= chain.upper_limits)
                and np.all(np.abs(plan.velocities) <= chain.velocity_limits))


@pytest.fixture(scope="module")
def local_under_global_combined_weights():
    return planner.plan(report_problem(), "local", "combined", weights=_weights("combined"))


def test_global_is_the_default_method():
    assert planner.DEFAULT_METHOD == "global"
    assert inspect.signature(planner.plan).parameters["method"].default == "global"
    assert inspect.signature(planner.plan_cases).parameters["method"].default == "global"
    assert parameters.defaults()["method"] == "global"


@pytest.mark.parametrize("case", WRENCH_COSTS)
def test_global_is_at_rest_at_both_ends(case):
    plan = report_plan("global", case)
    assert np.max(np.abs(plan.velocities[0])) <= 1e-12
    assert np.max(np.abs(plan.velocities[-1])) <= 1e-12
    assert plan.executable and plan.jumps == ()


@pytest.mark.parametrize("case", WRENCH_COSTS)
def test_global_tracks_the_line_and_its_wrench_is_the_rnea(case):
    plan = report_plan("global", case)
    assert tracking_error(plan) <= 1e-9
    assert wrench_mismatch(plan) <= 1e-12


@pytest.mark.parametrize("baseline", BASELINES)
@pytest.mark.parametrize("case", WRENCH_COSTS)
def test_global_is_no_worse_than_the_baselines(case, baseline, local_under_global_combined_weights):
    weights = _weights(case)
    glob = report_plan("global", case)
    if baseline == "local" and case == "combined":
        other = local_under_global_combined_weights  # same weights as the global combined plan
    else:
        other = report_plan(baseline, case)
    j_global, j_other = cost_of(glob, weights), cost_of(other, weights)
    assert glob.summary.cost_integral == pytest.approx(j_global, rel=1e-12)
    assert j_global <= j_other * (1 + 1e-9), (j_global, j_other)


@pytest.mark.parametrize("case", WRENCH_COSTS)
def test_refinement_converged(case):
    plan = report_plan("global", case)
    history = _history(plan)
    assert len(history) >= 2
    intervals = [k for k, _ in history]
    assert intervals[0] == plan.problem.settings.global_intervals
    assert all(b == 2 * a for a, b in zip(intervals, intervals[1:]))
    (_, previous), (_, last) = history[-2], history[-1]
    assert abs(last - previous) <= 1e-4 * abs(last)
    assert not any("not converged" in note for note in plan.notes)
    # the quadrature J of the last level and the plan's J on the output grid describe the same motion
    assert plan.summary.cost_integral == pytest.approx(last, rel=1e-3)


@pytest.mark.parametrize("case", WRENCH_COSTS)
def test_more_starts_find_nothing_better(case):
    """The default run (zero start = ``fixed``) already found the optimum: starting also from the
    ``pinv`` and ``local`` motions gives no J lower by more than 1e-4 relative."""
    problem = report_problem()
    weights = _weights(case)
    starts = {m: (report_plan(m, case).time, report_plan(m, case).positions) for m in ("pinv", "local")}
    more = global_planner.plan_global(problem, Objective(case, weights), starts=starts)
    default = report_plan("global", case)
    assert cost_of(more, weights) >= cost_of(default, weights) * (1 - 1e-4)
    assert np.max(np.abs(more.velocities[[0, -1]])) <= 1e-12
    assert tracking_error(more) <= 1e-9


def test_gain_over_fixed_with_the_report_s_root():
    """for the force case, the rest-to-rest optimum is only slightly below ``fixed`` (≈ 1 %)."""
    gain = 1.0 - cost_of(report_plan("global", "force"), FORCE) / cost_of(report_plan("fixed", "force"), FORCE)
    assert 0.001 <= gain <= 0.05, gain


def test_gain_over_fixed_with_the_lower_root():
    """with the other cycloid root the gain is larger (≈ 13 %)."""
    problem = report_problem(cycloid_root="lower")
    glob = planner.plan(problem, "global", "force")
    fixed = planner.plan(problem, "fixed", "force")
    assert abs(problem.path().timing.c + 0.24) < 0.01
    assert np.max(np.abs(glob.velocities[[0, -1]])) <= 1e-12
    assert tracking_error(glob) <= 1e-9
    gain = 1.0 - cost_of(glob, FORCE) / cost_of(fixed, FORCE)
    upper_gain = 1.0 - cost_of(report_plan("global", "force"), FORCE) / cost_of(report_plan("fixed", "force"), FORCE)
    assert 0.05 <= gain <= 0.30, gain
    assert gain > upper_gain


# --- zero end accelerations ---------------------------------------------------------------


@pytest.fixture(scope="module")
def zero_end_acceleration_plan():
    return planner.plan(report_problem(global_zero_end_acceleration=True), "global", "force")


def test_zero_end_acceleration_zeroes_the_reaction_at_both_ends(zero_end_acceleration_plan):
    plan = zero_end_acceleration_plan
    for k in (0, -1):
        assert np.max(np.abs(plan.velocities[k])) <= 1e-12
        assert np.max(np.abs(plan.accelerations[k])) <= 1e-9
        assert np.linalg.norm(plan.base_force[k]) <= 1e-8
        assert np.linalg.norm(plan.base_moment[k]) <= 1e-8
    assert tracking_error(plan) <= 1e-9
    assert wrench_mismatch(plan) <= 1e-12
    assert cost_of(plan, FORCE) <= cost_of(report_plan("fixed", "force"), FORCE)
    assert not any("not converged" in note for note in plan.notes)


def test_without_the_option_the_reaction_need_not_start_at_zero():
    """The default leaves q̈_r(0) free (only q̇ = 0 is imposed): the option above is what zeroes it."""
    plan = report_plan("global", "force")
    assert np.max(np.abs(plan.accelerations[0, 0])) > 1e-3
    assert np.linalg.norm(plan.base_force[0]) > 1e-3


# --- joint limits -------------------------------------------------------------------------


def _limited_problem(name="joint_1", **limits) -> PlanningProblem:
    return report_problem(chain=with_joint(ref.nasa_4dof(), name, **limits))


def test_limits_that_do_not_bind_change_nothing():
    unconstrained = report_plan("global", "force")
    q1, qd1 = unconstrained.positions[:, 0], unconstrained.velocities[:, 0]
    plan = planner.plan(_limited_problem(lower=q1.min() - 0.01, upper=q1.max() + 0.01,
                                         velocity=np.abs(qd1).max() + 0.01), "global", "force")
    assert _respects_limits(plan)
    assert cost_of(plan, FORCE) == pytest.approx(cost_of(unconstrained, FORCE), rel=1e-9)


def test_a_tight_position_limit_on_the_redundant_joint_is_respected():
    """q₁ may move only ±0.02 rad around its start (the unconstrained optimum goes to ≈ −0.038)."""
    plan = planner.plan(_limited_problem(lower=REPORT_START[0] - 0.02, upper=REPORT_START[0] + 0.02),
                        "global", "force")
    assert _respects_limits(plan)
    assert plan.positions[:, 0].min() <= REPORT_START[0] - 0.02 + 1e-3  # the limit binds
    assert np.max(np.abs(plan.velocities[[0, -1]])) <= 1e-12
    assert tracking_error(plan) <= 1e-9
    assert wrench_mismatch(plan) <= 1e-12
    j = cost_of(plan, FORCE)
    assert cost_of(report_plan("global", "force"), FORCE) <= j <= cost_of(report_plan("fixed", "force"), FORCE)


def test_a_velocity_limit_on_the_redundant_joint_is_respected():
    """|q̇₁| ≤ 0.03 rad/s (the unconstrained optimum peaks at ≈ 0.034 rad/s)."""
    plan = planner.plan(_limited_problem(velocity=0.03), "global", "force")
    assert _respects_limits(plan)
    assert np.max(np.abs(plan.velocities[:, 0])) >= 0.03 - 1e-3  # the limit binds
    assert np.max(np.abs(plan.velocities[[0, -1]])) <= 1e-12
    assert tracking_error(plan) <= 1e-9
    assert cost_of(plan, FORCE) <= cost_of(report_plan("fixed", "force"), FORCE)


def test_start_outside_the_limits_is_an_invalid_start_state():
    with pytest.raises(InvalidStartState, match="joint_1"):
        _limited_problem(lower=0.1, upper=0.2)


def test_an_unmeetable_velocity_limit_is_an_error_not_a_violating_plan():
    """joint_2 is not redundant; the line needs ≈ 0.43 rad/s of it with q₁ fixed, and moving q₁ cannot
    bring that below 0.05 rad/s."""
    problem = _limited_problem("joint_2", velocity=0.05)
    with pytest.raises(JointLimitViolation):
        planner.plan(problem, "global", "force")
    with pytest.raises(PlanningError):
        planner.plan(problem, "fixed", "force")


def _effort_window(joint: int) -> tuple[float, float]:
    """(lower, upper): an effort limit on ``joint`` between the unconstrained global force optimum's most negative
    effort and everything else of it and of fixed's (which then meets the limit with margin)."""
    free, fixed = report_plan("global", "force"), report_plan("fixed", "force")
    negative = -float(free.joint_efforts[:, joint].min())
    others = max(float(free.joint_efforts[:, joint].max()), float(np.abs(fixed.joint_efforts[:, joint]).max()))
    return others, negative


def test_an_effort_limit_that_binds_on_its_negative_side_is_kept():
    """|τ₁| ≤ e with e between the held motion's largest |τ₁| and the free optimum's −min τ₁: only the lower side
    binds. The plan keeps it at every sample (efforts from Pinocchio's RNEA), rides it, and is still an optimum
    of global's own (not the held motion, not another method's plan): between the free optimum and fixed."""
    from helpers.pinocchio_oracle import pin_base_reaction, pinocchio_model

    others, negative = _effort_window(0)
    assert negative > 1.05 * others  # the unconstrained optimum needs more on its negative side than anything else
    limit = 0.5 * (others + negative)
    plan = planner.plan(_limited_problem(effort=limit), "global", "force")
    model, _ = pinocchio_model("nasa_4dof")
    data = model.createData()
    tau = np.array([pin_base_reaction(model, data, q, qd, qdd)[2]
                    for q, qd, qdd in zip(plan.positions, plan.velocities, plan.accelerations)])[:, 0]
    assert tau.min() >= -limit * (1 + 1e-9) and tau.max() < 0.99 * limit
    assert tau.min() <= -limit * (1 - 1e-3)  # it binds
    notes = " | ".join(plan.notes)
    assert "joint_1 effort (lower)" in notes and "failed a check" not in notes and "holds the redundant" not in notes
    j, j_free, j_fixed = (cost_of(p, FORCE) for p in (plan, report_plan("global", "force"), report_plan("fixed", "force")))
    assert j_free < j < j_fixed - 0.1 * (j_fixed - j_free), (j_free, j, j_fixed)
    assert tracking_error(plan) <= 1e-9 and wrench_mismatch(plan) <= 1e-12


def test_the_output_grid_check_sees_an_effort_below_its_negative_limit():
    """Limits that hold at the nodes are checked again on the output grid, on both sides of each."""
    plan = report_plan("global", "force")
    others, negative = _effort_window(0)
    problem = _limited_problem(effort=0.5 * (others + negative))
    excess, wrench = global_planner._overshoot(problem, plan.positions, plan.velocities, plan.accelerations)
    assert excess[3, 0] == pytest.approx(negative - 0.5 * (others + negative), rel=1e-9)
    assert np.all(excess[[0, 1, 2]] == 0.0) and np.all(excess[3, 1:] == 0.0) and np.all(wrench == 0.0)


# --- the 7-joint chain, 4 redundant joints ---------------------------------------------------


def test_seven_joint_chain_problem_is_well_posed():
    problem = seven_problem()
    assert len(problem.split().redundant) == 4
    profile = problem.path().timing
    assert 0.3 <= profile.distance <= 0.5 and abs(profile.c) < 1


def test_global_on_the_seven_joint_chain():
    plan = seven_plan("global")
    assert np.max(np.abs(plan.velocities[0])) <= 1e-12
    assert np.max(np.abs(plan.velocities[-1])) <= 1e-12
    assert tracking_error(plan) <= 1e-9
    assert wrench_mismatch(plan) <= 1e-12
    assert np.max(np.abs(plan.positions[0] - plan.problem.start_positions)) <= 1e-9
    assert np.max(np.abs(plan.velocities[:, list(plan.problem.split().redundant)])) > 1e-3
    history = _history(plan)
    assert len(history) >= 2 and abs(history[-1][1] - history[-2][1]) <= 1e-4 * abs(history[-1][1])


def test_gain_on_the_seven_joint_chain_is_much_larger():
    j_global = cost_of(seven_plan("global"), FORCE)
    j_fixed = cost_of(seven_plan("fixed"), FORCE)
    j_pinv = cost_of(seven_plan("pinv"), FORCE)
    assert j_global < 0.8 * j_fixed, (j_global, j_fixed)
    assert j_global <= j_pinv
    gain4 = 1.0 - cost_of(report_plan("global", "force"), FORCE) / cost_of(report_plan("fixed", "force"), FORCE)
    assert 1.0 - j_global / j_fixed > 10 * gain4


def test_global_beats_local_on_the_seven_joint_chain():
    local = seven_plan("local")
    assert np.max(np.abs(local.velocities[[0, -1]])) <= 1e-12
    assert cost_of(seven_plan("global"), FORCE) <= cost_of(local, FORCE)


def test_local_moment_case_on_the_seven_joint_chain():
    """Moment-only weights see 3 residuals for 4 free coefficients per step: Newton's Hessian is singular there
    (this raised numpy's LinAlgError before 078976f)."""
    plan = seven_plan("local", "moment")
    assert tracking_error(plan) <= 1e-9
    assert np.max(np.abs(plan.velocities[[0, -1]])) <= 1e-12
