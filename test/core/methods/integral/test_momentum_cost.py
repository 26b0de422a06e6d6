"""The ``momentum`` cost (∫|L|² dt, L the arm's angular momentum about the base origin) and the momentum limit
``max_base_angular_momentum`` inside ``global``'s optimisation.

``global`` minimises it and keeps the limit as node rows |L(t_n)|² ≤ L²max; ``fixed`` and ``pinv`` (cost-free)
answer it with their own motion; the per-step methods and the optimised speed laws refuse it with a message that
names who takes it. Every integral is recomputed here from the plan's samples (newton_euler.momentum).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.checks import check_plan
from base_reaction_planner.core.errors import InvalidRequest
from base_reaction_planner.core.methods.integral.default_bounds import optimiser_bounds
from base_reaction_planner.core.model.newton_euler import momentum
from helpers import corpus, space_arm
from helpers.planning_fixtures import report_problem, trapezoid


def _momentum_integral(plan) -> float:
    """∫|L|² dt on the plan's samples, L recomputed from its (q, q̇)."""
    angular = momentum(plan.problem.chain, plan.positions, plan.velocities)[1]
    return trapezoid(plan.time, np.sum(angular**2, axis=1))


def _peak(plan) -> float:
    return float(np.max(np.linalg.norm(momentum(plan.problem.chain, plan.positions, plan.velocities)[1], axis=1)))


def _fell_back(plan) -> bool:
    return any("the global optimum failed a check" in note for note in plan.notes)


@functools.cache
def space_arm_plan(method: str):
    return planner.plan(space_arm.problem(), method, "momentum")


# --- the shipped 7-joint space arm ------------------------------------------------------------------------------


def test_global_momentum_plan_is_at_or_below_fixed_and_pinv():
    best = space_arm_plan("global")
    assert best.method == "global" and best.cost == "momentum" and not _fell_back(best)
    own = _momentum_integral(best)
    assert best.summary.cost_integral == pytest.approx(own, rel=1e-12)
    assert best.summary.cost_integrals["momentum"] == pytest.approx(own, rel=1e-12)
    for other in ("fixed", "pinv"):
        assert own <= _momentum_integral(space_arm_plan(other)), other


def test_global_momentum_plan_lowers_the_peak_momentum_against_fixed():
    best, held = space_arm_plan("global"), space_arm_plan("fixed")
    assert _peak(best) < 0.8 * _peak(held)
    assert best.summary.peak_angular_momentum == pytest.approx(_peak(best), rel=1e-12)


def test_global_momentum_plan_is_not_the_force_plan():
    """The momentum case is its own optimum: ∫|L|² dt below that of the force optimum, which it does not equal."""
    best, force = space_arm_plan("global"), space_arm.limited_plan("global")
    assert _momentum_integral(best) < _momentum_integral(force)
    assert best.summary.cost_integrals["force"] > force.summary.cost_integrals["force"]


# --- the cost-free methods --------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["fixed", "pinv"])
def test_cost_free_methods_answer_it_with_their_own_motion(method):
    problem = report_problem()
    plan, force = planner.plan(problem, method, "momentum"), planner.plan(problem, method, "force")
    np.testing.assert_array_equal(plan.positions, force.positions)
    assert plan.cost == "momentum" and plan.weights.momentum == 1.0
    assert plan.summary.cost_integral == pytest.approx(_momentum_integral(plan), rel=1e-12)
    assert plan.summary.cost_integral > 0.0


def test_the_baseline_is_fixed_judged_by_the_momentum_cost():
    result = planner.plan_with_baseline(report_problem(), "pinv", "momentum")
    assert result.baseline.method == "fixed" and result.baseline.cost == "momentum"
    assert result.baseline.summary.cost_integral == pytest.approx(_momentum_integral(result.baseline), rel=1e-12)


def test_plan_cases_takes_it_beside_the_report_s_cases():
    plans = planner.plan_cases(report_problem(), "fixed", ("force", "combined", "momentum"))
    assert set(plans) == {"force", "combined", "momentum"}
    assert plans["momentum"].summary.cost_integral == pytest.approx(_momentum_integral(plans["momentum"]), rel=1e-12)
    assert "combined" in plans["momentum"].summary.cost_integrals  # the combined weights are known there


# --- what is not offered ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("method, settings", [("report", {}), ("fixed", {"timing": "optimal"}),
                                              ("global", {"timing": "optimal"}), ("fixed", {"timing": "min_peak"}),
                                              ("local", {"shape_degree": 3})])
def test_methods_and_timings_that_cannot_minimise_it_refuse_it_and_say_who_can(method, settings):
    with pytest.raises(InvalidRequest, match=r"cost 'momentum' is not offered by .*method 'global' with timing "
                                             r"'cycloid' optimises it"):
        planner.plan(report_problem(**settings), method, "momentum")


# --- local: |L|² at each step's end -------------------------------------------------------------------------------


def test_local_step_residuals_carry_the_momentum_at_the_step_end_and_skip_the_compiled_optimisers():
    from base_reaction_planner.core.cost import FORCE, MOMENTUM
    from base_reaction_planner.core.methods.stepwise.scheme import StepProblem

    problem = report_problem()
    path, resolver = problem.path(), problem.resolver()
    args = (problem, path, resolver)
    step = StepProblem(*args, MOMENTUM, 0.0, 0.25, problem.start_positions, 1, compiled=True)
    wrench = StepProblem(*args, FORCE, 0.0, 0.25, problem.start_positions, 1, compiled=True)
    assert not step.compiled and wrench.compiled
    c = np.array([[[0.3, -0.4]]])
    residual = step.residuals(c)[0]
    q, qd, _ = step.end_states(c)
    np.testing.assert_allclose(residual[:, 6:], momentum(problem.chain, q, qd)[1], rtol=1e-12)
    assert np.all(residual[:, :6] == 0.0) and np.max(np.abs(residual[:, 6:])) > 0.0


@pytest.mark.parametrize("name", ["report", "seven"])
def test_local_momentum_plan_lowers_the_momentum_integral(name):
    from helpers.planning_fixtures import seven_problem

    problem = report_problem() if name == "report" else seven_problem()
    plan = planner.plan(problem, "local", "momentum")
    check_plan(plan)
    assert plan.summary.cost_integral == pytest.approx(_momentum_integral(plan), rel=1e-12)
    for other in (planner.plan(problem, "fixed", "momentum"), planner.plan(problem, "local", "force")):
        assert _momentum_integral(plan) < _momentum_integral(other), other.method


def test_time_optimal_fixed_answers_it():
    plan = planner.plan(report_problem(timing="time_optimal"), "fixed", "momentum")
    assert plan.summary.cost_integral == pytest.approx(_momentum_integral(plan), rel=1e-12)


# --- well-posedness on an arm without acceleration limits -------------------------------------------------------


def test_on_an_arm_without_acceleration_limits_the_momentum_optimum_passes_every_check():
    """The 7-joint DH chain at 2 rad/s, no acceleration limits: the momentum optimum would jump the redundant
    joints to speed at t = 0+; the default acceleration bounds keep it resolved by the output grid."""
    problem = corpus.problem("seven_dof", global_tolerance=1e-3)  # a shorter refinement: the layer is there at once
    assert np.all(np.isinf(problem.chain.acceleration_limits))
    plan = planner.plan(problem, "global", "momentum")
    assert plan.method == "global" and not _fell_back(plan) and plan.executable
    check_plan(plan)
    bounds = optimiser_bounds(problem)
    red = list(problem.split().redundant)
    assert bounds.defaults and np.max(np.abs(plan.accelerations[:, red]) - bounds.accelerations[red]) <= 1e-6
    assert np.max(np.abs(plan.velocities)) <= corpus.SEVEN_SPEED_LIMIT
    held = planner.plan(problem, "fixed", "momentum")
    assert _momentum_integral(plan) < _momentum_integral(held)


def test_without_speed_limits_either_the_momentum_optimum_is_not_resolved_and_global_says_so():
    """The report's arm has neither speed nor acceleration limits: no default bound applies, the momentum optimum
    steps the redundant joint's speed at t = 0+ (a layer thinner than a sample), and global answers with the
    best fallback plan that passes every check, saying why."""
    plan = planner.plan(report_problem(), "global", "momentum")
    assert plan.method == "global" and _fell_back(plan)
    assert any("unresolved_motion" in note for note in plan.notes)
    check_plan(plan)
    assert plan.summary.cost_integral == pytest.approx(_momentum_integral(plan), rel=1e-12)


# --- the momentum limit inside global ---------------------------------------------------------------------------


def test_global_keeps_a_binding_momentum_limit_inside_its_optimisation():
    """A limit at 0.8 of the force optimum's peak |L| binds: global's plan meets it (no fallback, no refusal by the
    after-check) and rides it."""
    free = planner.plan(report_problem(), "global", "force")
    limit = 0.8 * _peak(free)
    kept = planner.plan(report_problem(max_base_angular_momentum=limit), "global", "force")
    assert kept.method == "global" and not _fell_back(kept)
    assert _peak(kept) <= limit
    assert _peak(kept) >= 0.99 * limit  # active: the force optimum had to give way
    assert any("max_base_angular_momentum |L| (upper)" in note for note in kept.notes)
    assert kept.summary.cost_integral > free.summary.cost_integral


def test_the_output_grid_overshoot_of_the_momentum_limit_is_measured():
    """The |L| rows hold at the nodes; the overshoot on the output grid (what a re-solve moves the limit in by,
    halved) is measured for |L| as for |F₀| and |N₀|."""
    from base_reaction_planner.core.methods.integral import refinement

    free = planner.plan(report_problem(), "global", "force")
    limit = 0.8 * _peak(free)
    problem = report_problem(max_base_angular_momentum=limit)
    excess, wrench = refinement._overshoot(problem, free.positions, free.velocities, free.accelerations)
    assert wrench[2] == pytest.approx(_peak(free) - limit, rel=1e-12) and np.all(wrench[:2] == 0.0)
    unlimited = dataclasses.replace(problem, settings=dataclasses.replace(problem.settings,
                                                                          max_base_angular_momentum=0.0))
    assert refinement._overshoot(unlimited, free.positions, free.velocities, free.accelerations)[1][2] == 0.0


@pytest.mark.parametrize("method", ["global", "local", "fixed"])
def test_a_goal_already_reached_is_the_at_rest_plan_with_no_momentum(method):
    from base_reaction_planner.core.model import kinematics as kin
    from helpers.planning_fixtures import REPORT_START

    problem = report_problem(goal=kin.forward_kinematics(report_problem().chain, REPORT_START))
    plan = planner.plan(problem, method, "momentum")
    assert plan.cost == "momentum" and plan.summary.cost_integral == 0.0 and _peak(plan) == 0.0
