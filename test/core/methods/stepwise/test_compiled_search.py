"""The compiled per-step optimisers (``stepwise.compiled_search``) equal the NumPy ones they replace.

From the step states of a ``local`` plan (report's arm and the 7-joint test chain), one step is optimised
both ways (BASE_REACTION_PLANNER_NUMBA=0 and 1), by Newton (with and without the limits' bounds, c₀ held or
free) and by Hooke–Jeeves: the same coefficients, the same evaluation count, and afterwards the same answer
for the chosen C from the step's memory. Where an evaluation cannot be finished in the kernel the NumPy
optimiser plans the step and raises the same error. Whole plans of the report's arm are the same both ways.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import FORCE, MOMENT, CostWeights
from base_reaction_planner.core.errors import SingularPath
from base_reaction_planner.core.methods.stepwise import scheme
from base_reaction_planner.core.methods.stepwise.step_limits import acceleration_bounds
from base_reaction_planner.core.model import compiled
from helpers.planning_fixtures import report_problem, seven_problem

pytestmark = pytest.mark.skipif(not compiled.enabled(), reason="Numba is not installed: only the NumPy path exists")

PROBLEMS = {"report": report_problem, "seven": seven_problem}
WEIGHTS = {"force": FORCE, "moment": MOMENT, "both": CostWeights(1.0 / 77.0, 1.0 / 109.0)}


def _states(name, count=4):
    """(problem, [(t₀, q(t₀), q̇_r(t₀⁻))]) at some step starts of a ``local`` plan."""
    problem = PROBLEMS[name]()
    plan = planner.plan(problem, "local", "force")
    red = list(problem.resolver().split.redundant)
    dt = problem.settings.time_step
    out = []
    for t0 in np.linspace(0.0, problem.duration - 0.6, count):
        t0 = round(float(np.round(t0 / dt) * dt), 12)
        i = int(np.argmin(np.abs(plan.time - t0)))
        out.append((t0, plan.positions[i], plan.velocities[i, red]))
    return problem, out


def _optimise(monkeypatch, env, problem, weights, t0, q0, qdr0, solver, continuous, bounded):
    monkeypatch.setenv(compiled.ENV, env)
    resolver = problem.resolver()
    red = list(resolver.split.redundant)
    dt = problem.settings.time_step
    step = scheme.StepProblem(problem, problem.path(), resolver, weights, t0, t0 + dt, q0, 1)
    build = scheme.StepCoefficients(len(red), 1, qdr0 if continuous else None)
    x0 = build.free(np.zeros((len(red), 2)))
    bounds = None
    if bounded:
        chain = problem.chain
        bounds = acceleration_bounds(q0[red], qdr0, dt, problem.duration - 0.5 - t0 - dt, 0.5, chain.lower_limits[red],
                                     chain.upper_limits[red], chain.velocity_limits[red] * 0.3,
                                     chain.acceleration_limits[red])
    x = scheme.minimise_step(step, build, x0, solver, problem.settings.hooke_jeeves, bounds)
    counted = step.evaluations
    answer = step.residuals(build(np.asarray(x)[None]))
    return x, counted, step.evaluations, answer


CASES = [(True, True), (True, False), (False, False)]
CASE_IDS = ["local", "local-unbounded", "report"]


def _cost(answer) -> float:
    return float(answer[0][0] @ answer[0][0])


@pytest.mark.parametrize("weights", sorted(WEIGHTS))
@pytest.mark.parametrize("continuous, bounded", CASES, ids=CASE_IDS)
def test_newton_step_is_the_same_both_ways(weights, continuous, bounded, monkeypatch):
    """The report's arm: one or two free coefficients, three or six residuals, a unique minimum."""
    problem, states = _states("report")
    for t0, q0, qdr0 in states:
        reference, fast = (_optimise(monkeypatch, env, problem, WEIGHTS[weights], t0, q0, qdr0, "newton", continuous,
                                     bounded) for env in ("0", "1"))
        np.testing.assert_allclose(fast[0], reference[0], rtol=1e-8, atol=1e-12)
        assert fast[1:3] == reference[1:3]  # the same count, and the chosen C answered the same way
        assert _cost(fast[3]) == pytest.approx(_cost(reference[3]), rel=1e-9, abs=1e-20)


@pytest.mark.parametrize("weights", sorted(WEIGHTS))
@pytest.mark.parametrize("continuous, bounded", CASES, ids=CASE_IDS)
def test_newton_step_reaches_the_same_cost_both_ways_on_seven_joints(weights, continuous, bounded, monkeypatch):
    """Four redundant joints: with force or moment alone fewer residuals than free coefficients, a valley of
    minima. Newton's last iterations there are at rounding level (it has no absolute stop), so the two ways
    take different numbers of them and stop at different points of the valley, at the same cost."""
    problem, states = _states("seven")
    for t0, q0, qdr0 in states:
        reference, fast = (_optimise(monkeypatch, env, problem, WEIGHTS[weights], t0, q0, qdr0, "newton", continuous,
                                     bounded) for env in ("0", "1"))
        scale = max(_cost(reference[3]), 1e-12 * float(np.sum(reference[3][1] ** 2) + np.sum(reference[3][2] ** 2)))
        assert abs(_cost(fast[3]) - _cost(reference[3])) <= 1e-6 * scale + 1e-18


@pytest.mark.parametrize("continuous, bounded", [(False, False), (True, True)], ids=["report", "local-bounded"])
def test_hooke_jeeves_step_is_the_same_both_ways(continuous, bounded, monkeypatch):
    problem, states = _states("report", count=3)
    for t0, q0, qdr0 in states:
        reference, fast = (_optimise(monkeypatch, env, problem, FORCE, t0, q0, qdr0, "hooke_jeeves", continuous,
                                     bounded) for env in ("0", "1"))
        tolerance = problem.settings.hooke_jeeves.tolerance
        np.testing.assert_allclose(fast[0], reference[0], rtol=0, atol=4 * tolerance)
        assert abs(fast[2] - reference[2]) <= 0.02 * reference[2]  # a tie at rounding may send it another way
        assert fast[2] == fast[1]  # the compiled search counts the best point's record evaluation itself
        assert _cost(fast[3]) == pytest.approx(_cost(reference[3]), rel=1e-9, abs=1e-20)


def test_a_step_the_kernel_cannot_evaluate_fails_as_in_numpy(monkeypatch):
    """cond(J_n) above max_condition at every candidate: the kernel gives up on the step, the NumPy optimiser
    plans it and raises SingularPath, with the same message as without Numba."""
    problem, states = _states("report", count=1)
    tight = dataclasses.replace(problem, settings=dataclasses.replace(problem.settings, max_condition=1.0))
    t0, q0, qdr0 = states[0]
    messages = []
    for env in ("0", "1"):
        for solver in ("newton", "hooke_jeeves"):
            with pytest.raises(SingularPath) as info:
                _optimise(monkeypatch, env, tight, FORCE, t0, q0, qdr0, solver, True, False)
            messages.append(str(info.value))
    assert len(set(messages)) == 1


@pytest.mark.parametrize("method, cost", [("local", "force"), ("local", "moment"), ("report", "force")])
def test_stepwise_plans_of_the_report_arm_are_the_same_both_ways(method, cost, monkeypatch):
    plans = []
    for env in ("0", "1"):
        monkeypatch.setenv(compiled.ENV, env)
        plans.append(planner.plan(report_problem(time_step=0.2), method, cost))
    reference, fast = plans
    np.testing.assert_allclose(fast.positions, reference.positions, rtol=0, atol=1e-7)
    np.testing.assert_allclose(fast.base_force, reference.base_force, rtol=0,
                               atol=1e-6 * np.max(np.abs(reference.base_force)))
    assert fast.summary.cost_integral == pytest.approx(reference.summary.cost_integral, rel=1e-7)
