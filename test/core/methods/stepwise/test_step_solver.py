"""The fast per-step solver (Newton) against the report's Hooke–Jeeves, from identical states."""

import numpy as np
import pytest

from base_reaction_planner.core.cost import FORCE, MOMENT, CostWeights
from base_reaction_planner.core.methods.stepwise import scheme as stepwise
from base_reaction_planner.core.model.reference_arm import (
    DURATION,
    GOAL_POINT,
    MAX_ACCELERATION,
    START_POSITIONS,
    nasa_4dof,
)
from base_reaction_planner.core.planner import plan
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import PlannerSettings


def _problem(**settings) -> PlanningProblem:
    return PlanningProblem(nasa_4dof(), START_POSITIONS, GOAL_POINT, DURATION, MAX_ACCELERATION,
                           settings=PlannerSettings(**settings))


def _step_states(problem, method):
    """(t₀, q(t₀), q̇_r(t₀⁻)) at the optimised step starts of a plan."""
    reference = plan(problem, method, "force")
    dt = problem.settings.time_step
    out = []
    for t1 in reference.steps.time:
        t0 = round(t1 - dt, 12)
        i = int(np.argmin(np.abs(reference.time - t0)))
        assert abs(reference.time[i] - t0) < 1e-9
        out.append((t0, reference.positions[i], reference.velocities[i, [0]]))
    return out


def _step_cost(step, build, x):
    res = step.residuals(build(np.asarray(x)[None]))[0][0]
    return float(res @ res)


@pytest.mark.parametrize("weights", [FORCE, MOMENT, CostWeights(1.0 / 77.0, 1.0 / 109.0)], ids=["force", "moment", "w"])
def test_newton_reaches_no_higher_cost_than_hooke_jeeves_at_every_local_step(weights):
    problem = _problem()
    path, resolver = problem.path(), problem.resolver()
    hj = problem.settings.hooke_jeeves
    newton_evals = []
    for t0, q0, qdr0 in _step_states(problem, "local"):
        build = stepwise.StepCoefficients(1, 1, qdr0)
        costs = {}
        for solver in ("newton", "hooke_jeeves"):
            step = stepwise.StepProblem(problem, path, resolver, weights, t0, t0 + 0.1, q0, 1)
            x = stepwise.minimise_step(step, build, np.zeros(1), solver, hj)
            costs[solver] = _step_cost(step, build, x)
            if solver == "newton":
                newton_evals.append(step.evaluations)
        assert costs["newton"] <= costs["hooke_jeeves"] * (1 + 1e-9), (t0, costs)
    assert np.mean(newton_evals) <= 10.0


def test_newton_option_of_report_matches_hooke_jeeves_per_step():
    """Both free coefficients (the report's scheme): Newton no worse than Hooke–Jeeves from the same state."""
    problem = _problem(time_step=0.25)
    path, resolver = problem.path(), problem.resolver()
    for t0, q0, _ in _step_states(_problem(time_step=0.25, report_step_solver="newton"), "report")[:4]:
        build = stepwise.StepCoefficients(1, 1)
        costs = {}
        for solver in ("newton", "hooke_jeeves"):
            step = stepwise.StepProblem(problem, path, resolver, FORCE, t0, t0 + 0.25, q0, 1)
            x = stepwise.minimise_step(step, build, np.zeros(2), solver, problem.settings.hooke_jeeves)
            costs[solver] = _step_cost(step, build, x)
        assert costs["newton"] <= costs["hooke_jeeves"] * (1 + 1e-9) + 1e-12, (t0, costs)


def test_local_plans_agree_between_solvers():
    """Same method, either solver: the same plan to within the Hooke–Jeeves tolerance."""
    fast = plan(_problem(), "local", "force")
    slow = plan(_problem(step_solver="hooke_jeeves"), "local", "force")
    assert fast.summary.evaluations < slow.summary.evaluations / 4
    assert np.max(np.abs(fast.positions - slow.positions)) < 1e-5
    assert abs(fast.summary.cost_integral - slow.summary.cost_integral) < 1e-6 * slow.summary.cost_integral
