"""The timing lever: speed laws optimised for the base, and the fastest motion within limits.

What these tests prove:

* the path coefficients are right: a(s) s̈ + b(s) ṡ² + c(s) equals Pinocchio's
  base wrench (and efforts) with q′, q″ from differences of the IK positions,
  on the report's arm, with gravity, and on a 7-joint chain;
* a phase-plane law is exact: s, ṡ, s̈ consistent with each other, through its
  nodes, rest to rest, the duration it says; its end ramps start at s̈ = 0;
* the issue's targets, on the 0.01 s output grid by Pinocchio's RNEA of the
  plan's samples (and for the peak laws also on a 10 times finer grid of the
  same law, sampled by the planner's own ``fixed`` method);
* time-optimal T is within 1e-3 of the continuous optimum computed by an
  independent method (Bobrow-style integration, ``timing_oracle``), converges
  to it under mesh refinement, and never beats it; the min-peak law's peak
  lies between the continuous optimum and target;
* the optimal law is a minimum: feasible perturbations of it cost more;
* limits and failures: joint limits inside the timing problems, refusals with
  the numbers, gravity that no speed can meet, a solver failure that falls
  back, requests the cycloid refuses but an optimised law can plan.
"""

from __future__ import annotations

import dataclasses
import functools
import re

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import FORCE
from base_reaction_planner.core.errors import (
    GoalUnreachable,
    InfeasibleTiming,
    InvalidRequest,
    JointLimitViolation,
)
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.timing import barrier
from base_reaction_planner.core.timing import optimised_laws as laws
from base_reaction_planner.core.timing.coefficients import (
    HeldRedundant,
    SplineRedundant,
    path_coefficients,
)
from base_reaction_planner.core.timing.phase_plane_law import PhasePlaneLaw
from helpers.pinocchio_oracle import pin_base_reaction, pinocchio_model
from helpers.plan_oracle import undeclared_end_acceleration
from helpers.planning_fixtures import (
    REPORT_DURATION,
    REPORT_GOAL,
    REPORT_MAX_ACCELERATION,
    REPORT_START,
    SEVEN_REDUNDANT,
    report_problem,
    seven_problem,
    with_joint,
)
from helpers.timing_oracle import PathOracle

DISTANCE = float(np.linalg.norm(REPORT_GOAL - report_problem().start_point))  # ≈ 1.0863 m
FINE_PERIOD = 0.001  # s: 10 samples per output interval


def timed(timing: str, chain=None, **settings):
    return report_problem(chain=chain, timing=timing, **settings)


@functools.cache
def timed_plan(timing: str, method: str = "fixed", cost: str = "force", **settings):
    return planner.plan(timed(timing, **settings), method, cost)


def pin_wrench(plan, name: str = "nasa_4dof"):
    """(F₀, N₀) of the plan's samples from Pinocchio's RNEA, (N, 3) each."""
    model, _ = pinocchio_model(name, plan.problem.chain.gravity)
    data = model.createData()
    out = [pin_base_reaction(model, data, q, qd, qdd)[:2]
           for q, qd, qdd in zip(plan.positions, plan.velocities, plan.accelerations)]
    return np.array([f for f, _ in out]), np.array([n for _, n in out])


def trapezoid(t, y) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def fine_plan(plan):
    """The same law sampled 10 times finer by the planner's ``fixed`` method (not the timing code's sampler)."""
    problem = plan.problem
    fine = dataclasses.replace(problem, settings=dataclasses.replace(problem.settings, sample_period=FINE_PERIOD,
                                                                     timing="cycloid"))
    assert fine.timing_law is plan.problem.timing_law is not None
    return planner.plan(fine, "fixed", "force")


def assert_on_the_line_at_rest(plan, duration):
    problem = plan.problem
    law = problem.timing_law
    assert plan.time[0] == 0.0 and plan.time[-1] == pytest.approx(duration, abs=1e-12)
    assert law.duration == plan.time[-1] and law.distance == pytest.approx(DISTANCE, rel=1e-12)
    assert plan.summary.max_tracking_error < 1e-9
    assert np.max(np.abs(plan.velocities[[0, -1]])) < 1e-7
    np.testing.assert_allclose(plan.positions[0], problem.start_positions, atol=1e-9)
    t = np.linspace(0.0, law.duration, 20001)
    s, sd, sdd = law.evaluate(t)
    assert np.all(np.diff(s) >= -1e-15) and np.all(sd >= 0.0)  # forward along the line
    assert np.max(np.abs(sdd)) <= problem.max_acceleration * (1 + 1e-9)


# ------------------------------------------------------------------------------ coefficients


def _finite_difference_path(problem, s, h=1e-4):
    """q, q′, q″ at s from IK positions at s − h, s, s + h (central differences, not eqs. 19–20)."""
    resolver = problem.resolver()
    red = list(resolver.split.redundant)
    start, goal = problem.start_point, problem.goal
    u = (goal - start) / np.linalg.norm(goal - start)
    wanted = np.concatenate([s - h, s, s + h])
    x = np.union1d(np.linspace(0.0, s.max(), 60), wanted)  # one continuation from the start
    q = resolver.track(x, start + np.outer(x, u), np.tile(problem.start_positions[red], (x.size, 1)),
                       problem.start_positions)
    minus, mid, plus = (q[np.searchsorted(x, v)] for v in (s - h, s, s + h))
    return mid, (plus - minus) / (2 * h), (plus - 2 * mid + minus) / (h * h)


@pytest.mark.parametrize("gravity", [(0.0, 0.0, 0.0), (1.3, -2.1, -9.81)], ids=["zero_g", "tilted_g"])
def test_path_coefficients_give_pinocchios_wrench(gravity):
    problem = report_problem(chain=ref.nasa_4dof(gravity=gravity))
    s = np.array([0.05, 0.2, 0.45, 0.7, 0.95, 1.05]) * DISTANCE
    coef = path_coefficients(problem, s)
    q, dq, ddq = _finite_difference_path(problem, s)
    np.testing.assert_allclose(coef.q, q, atol=1e-9)
    np.testing.assert_allclose(coef.dq, dq, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(coef.ddq, ddq, rtol=1e-4, atol=1e-4)
    model, _ = pinocchio_model("nasa_4dof", gravity)
    data = model.createData()
    rng = np.random.default_rng(11)
    for k in range(s.size):
        u, beta = rng.uniform(-2, 2), rng.uniform(0.0, 1.0)
        force, moment, tau = pin_base_reaction(model, data, coef.q[k], coef.dq[k] * np.sqrt(beta),
                                               coef.dq[k] * u + coef.ddq[k] * beta)
        ours = coef.wrench_a[k] * u + coef.wrench_b[k] * beta + coef.wrench_c[k]
        np.testing.assert_allclose(ours, np.concatenate([force, moment]), rtol=1e-9, atol=1e-9)
        effort = coef.effort_a[k] * u + coef.effort_b[k] * beta + coef.effort_c[k]
        np.testing.assert_allclose(effort, tau, rtol=1e-9, atol=1e-9)


def test_path_coefficients_on_a_seven_joint_chain_with_redundant_joints_moving():
    problem = seven_problem()
    distance = float(np.linalg.norm(problem.goal - problem.start_point))
    s = np.linspace(0.1, 0.9, 5) * distance
    # the redundant joints follow a made-up path q_r(s): q_r′, q_r″ enter q′, q″
    knots = np.linspace(0.0, distance, 30)
    path = SplineRedundant.fit(knots, problem.start_positions[[1, 4, 5, 6]] + np.outer(np.sin(3 * knots),
                                                                                         [0.1, -0.2, 0.05, 0.1]),
                               distance, intervals=6)
    coef = path_coefficients(problem, s, path)
    qr, dqr, ddqr = path.evaluate(s)
    np.testing.assert_allclose(coef.dq[:, [1, 4, 5, 6]], dqr, atol=1e-12)
    model, _ = pinocchio_model("seven_dof")
    data = model.createData()
    for k in range(s.size):
        u, beta = 0.7, 0.3
        force, moment, tau = pin_base_reaction(model, data, coef.q[k], coef.dq[k] * np.sqrt(beta),
                                               coef.dq[k] * u + coef.ddq[k] * beta)
        ours = coef.wrench_a[k] * u + coef.wrench_b[k] * beta + coef.wrench_c[k]
        np.testing.assert_allclose(ours, np.concatenate([force, moment]), rtol=1e-9, atol=1e-9)
    # q′ is the derivative of the IK path: g(q(s)) = r(s) to first order
    h = 1e-5
    ahead = path_coefficients(problem, s + h, path)
    np.testing.assert_allclose((ahead.q - coef.q) / h, coef.dq + 0.5 * h * coef.ddq, rtol=1e-4, atol=1e-5)


# ------------------------------------------------------------------------------ the law object


def _random_law(jerk_ends: bool, seed: int = 5):
    rng = np.random.default_rng(seed)
    s = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 1.0, 18)), [1.0]])
    beta = np.concatenate([[0.0], rng.uniform(0.05, 0.8, 18), [0.0]])
    return PhasePlaneLaw(s, beta, jerk_ends)


@pytest.mark.parametrize("jerk_ends", [False, True])
def test_phase_plane_law_is_exact_and_consistent(jerk_ends):
    law = _random_law(jerk_ends)
    # through its nodes with the given speeds
    s, sd, _ = law.evaluate(law.starts)
    np.testing.assert_allclose(s, law.nodes, atol=1e-14)
    np.testing.assert_allclose(sd**2, law.speeds_squared, atol=1e-12)
    assert law.duration == pytest.approx(np.sum(law.segment_times()), rel=1e-15)
    # ṡ and s̈ are the derivatives of s (central differences inside the segments)
    t = np.linspace(0.0, law.duration, 4001)[1:-1]
    h = 1e-7
    inside = np.abs(t[:, None] - law.starts[None, :]).min(axis=1) > 2 * h
    t = t[inside]
    s0, sd0, sdd0 = law.evaluate(t)
    sp, sdp, _ = law.evaluate(t + h)
    sm, sdm, _ = law.evaluate(t - h)
    np.testing.assert_allclose((sp - sm) / (2 * h), sd0, atol=1e-7)
    np.testing.assert_allclose((sdp - sdm) / (2 * h), sdd0, atol=1e-5)
    # rest to rest, and t(s) inverts s(t)
    end = law.evaluate([0.0, law.duration])
    np.testing.assert_allclose(end[0], [0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(end[1], [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(law.time_at(s0), t, atol=1e-10)
    knots = law.knot_times(16)
    assert knots[0] == 0.0 and knots[-1] == law.duration and np.all(np.diff(knots) > 0)
    if jerk_ends:  # the ramps: s̈ = 0 at both ends, and s̈ reaches 2β₁/(3Δs₀) at the first node
        np.testing.assert_allclose(end[2], [0.0, 0.0], atol=1e-15)
        ramp_end = law.evaluate(law.starts[1] - 1e-12)[2]
        assert ramp_end == pytest.approx(2 * law.speeds_squared[1] / (3 * law.nodes[1]), rel=1e-6)
    else:
        assert end[2][0] == pytest.approx(law.speeds_squared[1] / (2 * law.nodes[1]), rel=1e-12)


def test_law_with_duration_lasts_exactly_that_long():
    law = PhasePlaneLaw.with_duration(_random_law(False).nodes, _random_law(False).speeds_squared, 2.0)
    assert law.duration == 2.0 and law.evaluate(2.0)[0][0] == pytest.approx(1.0, abs=1e-14)
    assert law.evaluate(2.0)[1][0] == pytest.approx(0.0, abs=1e-12)


def test_law_rejects_bad_nodes():
    with pytest.raises(ValueError):
        PhasePlaneLaw(np.array([0.0, 0.5, 0.4, 1.0]), np.array([0.0, 1.0, 1.0, 0.0]))
    with pytest.raises(ValueError):
        PhasePlaneLaw(np.array([0.0, 0.5, 1.0]), np.array([0.0, 0.0, 0.0]))


# ------------------------------------------------------------------------------ targets: optimal


def test_fixed_optimal_force_meets_the_targets():
    plan = timed_plan("optimal")
    assert_on_the_line_at_rest(plan, REPORT_DURATION)
    force, _ = pin_wrench(plan)
    j = trapezoid(plan.time, np.sum(force**2, axis=1))
    assert j <= 131.5, j
    assert j == pytest.approx(plan.summary.cost_integral, rel=1e-9)
    assert np.max(np.linalg.norm(force, axis=1)) <= 14.5
    cycloid = planner.plan(report_problem(), "fixed", "force")
    assert j < 0.86 * cycloid.summary.cost_integral  # the issue's −15 %


def test_fixed_optimal_moment_meets_the_target():
    plan = timed_plan("optimal", cost="moment")
    assert_on_the_line_at_rest(plan, REPORT_DURATION)
    _, moment = pin_wrench(plan)
    assert trapezoid(plan.time, np.sum(moment**2, axis=1)) <= 185.0


def test_zero_end_accelerations_start_and_end_the_reaction_at_zero():
    plan = timed_plan("optimal", timing_zero_end_acceleration=True)
    assert_on_the_line_at_rest(plan, REPORT_DURATION)
    force, moment = pin_wrench(plan)
    assert np.max(np.abs(np.vstack([force[[0, -1]], moment[[0, -1]]]))) < 1e-9
    # the continuous cost of the law (20 times finer) and the output grid's both meet the target
    fine = fine_plan(plan)
    assert trapezoid(fine.time, np.sum(pin_wrench(fine)[0] ** 2, axis=1)) <= 133.5
    assert trapezoid(plan.time, np.sum(force**2, axis=1)) <= 133.5
    assert plan.problem.timing_law.evaluate([0.0, REPORT_DURATION])[2] == pytest.approx([0.0, 0.0], abs=1e-15)


def test_optimal_law_is_a_minimum_feasible_perturbations_cost_more():
    """Convex problem: no feasible law near the optimum (same grid, duration and bounds) has a lower J."""
    problem = timed("optimal")
    solution = laws.solve_optimal(problem, FORCE)
    law = solution.law
    rng = np.random.default_rng(7)
    s = law.nodes
    settings = dataclasses.replace(problem.settings, sample_period=0.002, timing="cycloid")

    def cost(candidate):
        return planner.plan(dataclasses.replace(problem, timing_law=candidate, settings=settings), "fixed",
                            "force").summary.cost_integral

    best = cost(law)
    tried = 0
    while tried < 4:
        bump = np.exp(0.03 * np.sin(rng.uniform(1, 6) * np.pi * s / s[-1] + rng.uniform(0, 6)))
        trial = PhasePlaneLaw.with_duration(s, law.speeds_squared * bump, REPORT_DURATION)
        if np.max(np.abs(trial.accelerations)) > problem.max_acceleration:
            continue
        tried += 1
        assert cost(trial) > best
    assert solution.gap < 1e-6 * solution.value


def test_global_optimal_force_meets_the_target():
    plan = timed_plan("optimal", "global")
    assert_on_the_line_at_rest(plan, REPORT_DURATION)
    force, _ = pin_wrench(plan)
    j = trapezoid(plan.time, np.sum(force**2, axis=1))
    assert j <= 130.0, j
    assert j < timed_plan("optimal").summary.cost_integral  # redundancy adds to the speed law
    assert any("alternating with global" in note for note in plan.notes)


# ------------------------------------------------------------------------------ targets: peaks


@pytest.fixture(scope="module")
def force_oracle():
    return PathOracle(report_problem(), slice(0, 3), nodes=1501)


@pytest.mark.parametrize("cost, columns, target", [("force", slice(0, 3), 8.96), ("moment", slice(3, 6), 10.62)])
def test_min_peak_meets_the_target_on_the_grid_and_between_samples(cost, columns, target):
    plan = timed_plan("min_peak", cost=cost)
    assert_on_the_line_at_rest(plan, REPORT_DURATION)
    peak = np.max(np.linalg.norm(np.hstack(pin_wrench(plan))[:, columns], axis=1))
    fine = fine_plan(plan)
    fine_peak = np.max(np.linalg.norm(np.hstack(pin_wrench(fine))[:, columns], axis=1))
    assert peak <= target and fine_peak <= target, (peak, fine_peak)
    cycloid = planner.plan(report_problem(), "fixed", cost)
    assert peak < 0.4 * (cycloid.summary.peak_force if cost == "force" else cycloid.summary.peak_moment)


def test_min_peak_lies_just_above_the_continuous_optimum(force_oracle):
    optimum = force_oracle.min_peak(REPORT_DURATION, REPORT_MAX_ACCELERATION, (8.0, 10.0))
    fine = fine_plan(timed_plan("min_peak"))
    fine_peak = np.max(np.linalg.norm(fine.base_force, axis=1))
    assert optimum * (1 - 1e-6) <= fine_peak <= optimum * (1 + 1.5e-3), (optimum, fine_peak)


# ------------------------------------------------------------------------------ targets: time optimal


def test_time_optimal_is_within_1e3_of_the_continuous_optimum_and_touches_the_limit(force_oracle):
    exact = force_oracle.time_optimal(10.0, REPORT_MAX_ACCELERATION)
    plan = timed_plan("time_optimal", max_base_force=10.0)
    duration = plan.time[-1]
    assert_on_the_line_at_rest(plan, duration)
    assert exact * (1 - 1e-6) <= duration <= exact * (1 + 1e-3), (duration, exact)
    peak = np.max(np.linalg.norm(pin_wrench(plan)[0], axis=1))
    assert 0.999 * 10.0 <= peak <= 1.001 * 10.0
    fine = fine_plan(plan)
    assert np.max(np.linalg.norm(pin_wrench(fine)[0], axis=1)) <= 1.0001 * 10.0


def test_time_optimal_with_a_moment_limit_holds_it_between_samples():
    """Here |N₀| rises along some segments: the limit must hold at both ends of each, not only where s̈ starts."""
    plan = timed_plan("time_optimal", max_base_moment=12.0)
    fine = fine_plan(plan)
    peak = np.max(np.linalg.norm(pin_wrench(fine)[1], axis=1))
    assert 0.999 * 12.0 <= peak <= 1.0001 * 12.0, peak
    assert plan.time[-1] < timed_plan("time_optimal", max_base_moment=11.0).time[-1]


def test_time_optimal_converges_under_mesh_refinement(force_oracle):
    exact = force_oracle.time_optimal(10.0, REPORT_MAX_ACCELERATION)
    problem = timed("time_optimal", max_base_force=10.0)
    errors = [laws.solve_time_optimal(problem, segments=n).law.duration - exact for n in (100, 200, 400, 800)]
    assert all(e > 0 for e in errors), errors  # limits at both segment ends: conservative
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 1.6) & (ratios < 2.6)), ratios  # first order
    assert errors[-1] < 1e-3 * exact


def test_time_optimal_without_wrench_limits_is_bang_bang():
    plan = timed_plan("time_optimal")
    exact = 2.0 * np.sqrt(DISTANCE / REPORT_MAX_ACCELERATION)  # |s̈| = A, then −A
    assert plan.time[-1] == pytest.approx(exact, rel=1e-6)


def test_time_optimal_is_cost_free_and_plans_every_case():
    cases = planner.plan_cases(timed("time_optimal", max_base_force=10.0), "fixed")
    np.testing.assert_array_equal(cases["force"].positions, cases["moment"].positions)
    np.testing.assert_array_equal(cases["force"].positions, cases["combined"].positions)


# ------------------------------------------------------------------------------ limits and refusals


def test_cycloid_above_a_force_limit_is_refused_with_peak_and_shortest_duration():
    with pytest.raises(InfeasibleTiming) as err:
        planner.plan(report_problem(max_base_force=10.0), "fixed", "force")
    text = str(err.value)
    assert "22.73" in text and "max_base_force 10 N" in text and "1.9004" in text and "time_optimal" in text


def test_a_refusal_never_proposes_a_duration_shorter_than_the_request():
    """The cycloid of 2 s reaches 22.7 N; the fastest motion within 10 N takes 1.9 s, so 2 s is no fix to ask for:
    the message names the law that keeps 10 N in 2 s instead. Within 4 N the shortest motion is longer than 2 s:
    that duration is the fix."""
    with pytest.raises(InfeasibleTiming) as err:
        planner.plan(report_problem(max_base_force=10.0), "fixed", "force")
    text = str(err.value)
    assert "can be timed within the limits in 2 s" in text and "min_peak" in text and "at least" not in text
    shortest = float(re.search(r"time_optimal, takes ([\d.]+) s", text).group(1))
    assert shortest < REPORT_DURATION
    plan = planner.plan(timed("min_peak", max_base_force=10.0), "fixed", "force")  # what the message says
    assert np.max(np.linalg.norm(pin_wrench(plan)[0], axis=1)) <= 10.0 * 1.001
    with pytest.raises(InfeasibleTiming) as err:
        planner.plan(report_problem(max_base_force=4.0), "fixed", "force")
    longer = float(re.search(r"takes ([\d.]+) s \(timing: time_optimal\): ask for a duration of at least",
                             str(err.value)).group(1))
    assert longer > REPORT_DURATION


@functools.cache
def global_optimal_within(force: float):
    return planner.plan(timed("optimal", max_base_force=force), "global", "force")


def test_global_with_the_optimal_timing_keeps_a_base_force_limit_fixed_keeps():
    """global + optimal + max_base_force 10 N on the report's arm: the limit is a constraint of global's own
    optimisation too (|F0|² ≤ 10² at its nodes), so it plans where it answered INFEASIBLE_TIMING (11.3 N at the
    end of the motion), and at or below fixed's J under the optimal law within the same limit."""
    fixed = timed_plan("optimal", max_base_force=10.0)
    plan = global_optimal_within(10.0)
    force = np.linalg.norm(pin_wrench(plan)[0], axis=1)
    assert np.max(force) <= 10.0 * (1 + 1e-3)  # the planner's own check allows 1e-3 (its grids' accuracy)
    assert np.max(force) >= 10.0 * (1 - 1e-3)  # and it binds
    assert any("max_base_force |F0| (upper)" in n for n in plan.notes), plan.notes
    assert not any("failed a check" in n for n in plan.notes)  # global's own plan, not a fallback
    assert plan.summary.cost_integral <= fixed.summary.cost_integral * (1 + 1e-9)
    assert_on_the_line_at_rest(plan, REPORT_DURATION)
    assert undeclared_end_acceleration(plan) <= 1e-9


def test_global_keeps_a_base_moment_limit_under_the_cycloid():
    """The base-wrench rows hold under the cycloid as well: a moment limit a little below the free optimum's peak
    binds (one redundant joint can lower the peak at t = 0.05 s by a few 1e-3 only), and fixed, whose peak is above
    the limit, is refused."""
    free = timed_plan("cycloid", "global", "moment")
    peak = float(np.max(np.linalg.norm(free.base_moment, axis=1)))
    limit = round(0.999 * peak, 3)
    plan = planner.plan(report_problem(max_base_moment=limit), "global", "moment")
    moment = np.linalg.norm(pin_wrench(plan)[1], axis=1)
    assert limit * (1 - 1e-3) <= np.max(moment) <= limit * (1 + 1e-3)
    assert plan.summary.cost_integral >= free.summary.cost_integral * (1 - 1e-6)
    with pytest.raises(InfeasibleTiming):
        planner.plan(report_problem(max_base_moment=limit), "fixed", "moment")


def test_min_peak_below_the_lowest_peak_is_refused_with_the_shortest_duration():
    with pytest.raises(InfeasibleTiming) as err:
        planner.plan(timed("min_peak", max_base_force=8.0), "fixed", "force")
    text = str(err.value)
    assert "duration 2 s" in text and "max_base_force 8 N" in text and "shortest motion within them" in text


def test_optimal_keeps_a_base_limit_it_can_meet():
    plan = timed_plan("optimal", max_base_force=12.0)
    assert np.max(np.linalg.norm(pin_wrench(plan)[0], axis=1)) <= 12.0 * 1.001
    assert plan.summary.cost_integral > timed_plan("optimal").summary.cost_integral


def test_gravity_that_no_speed_can_meet_is_a_clear_error():
    ground = ref.nasa_4dof(gravity=(0.0, 0.0, -9.81))  # 20 kg: the base carries about 196 N at rest
    with pytest.raises(InfeasibleTiming) as err:
        planner.plan(timed("time_optimal", chain=ground, max_base_force=100.0), "fixed", "force")
    assert "at any speed" in str(err.value) and "gravity" in str(err.value)


def test_a_request_the_cycloid_refuses_can_be_timed_optimally():
    slow = dataclasses.replace(timed("optimal"), max_acceleration=1.2)  # cycloid needs ≥ 1.55 m/s²
    with pytest.raises(InfeasibleTiming):
        planner.plan(dataclasses.replace(slow, settings=dataclasses.replace(slow.settings, timing="cycloid")),
                     "fixed", "force")
    plan = planner.plan(slow, "fixed", "force")
    assert_on_the_line_at_rest(plan, REPORT_DURATION)
    with pytest.raises(InfeasibleTiming) as err:  # below 4D/T² no speed law covers the distance
        planner.plan(dataclasses.replace(slow, max_acceleration=1.0), "fixed", "force")
    assert f"{4 * DISTANCE / REPORT_DURATION**2:.6g}" in str(err.value)


@pytest.mark.parametrize("method, timing", [("local", "optimal"), ("pinv", "optimal"), ("report", "optimal"),
                                            ("global", "min_peak"), ("global", "time_optimal"),
                                            ("local", "time_optimal")])
def test_unsupported_method_and_timing_is_a_bad_request(method, timing):
    with pytest.raises(InvalidRequest) as err:
        planner.plan(timed(timing), method, "force")
    assert timing in str(err.value) and method in str(err.value)


def test_joint_speed_limit_binds_inside_optimal_and_time_optimal():
    free = timed_plan("optimal")
    limit = 0.8 * float(np.max(np.abs(free.velocities[:, 1])))
    chain = with_joint(ref.nasa_4dof(), "joint_2", velocity=limit)
    plan = planner.plan(timed("optimal", chain=chain), "fixed", "force")
    assert np.max(np.abs(plan.velocities[:, 1])) <= limit * (1 + 1e-6)
    assert plan.summary.cost_integral > free.summary.cost_integral
    fast = planner.plan(timed("time_optimal", chain=chain), "fixed", "force")
    assert np.max(np.abs(fast.velocities[:, 1])) == pytest.approx(limit, rel=2e-3)
    assert fast.time[-1] > timed_plan("time_optimal").time[-1]


def test_joint_effort_and_acceleration_limits_bind_inside_time_optimal():
    free = timed_plan("time_optimal")
    effort = 0.7 * float(np.max(np.abs(free.joint_efforts[:, 1])))
    accel = 0.7 * float(np.max(np.abs(free.accelerations[:, 3])))
    chain = with_joint(with_joint(ref.nasa_4dof(), "joint_2", effort=effort), "joint_4", acceleration=accel)
    plan = planner.plan(timed("time_optimal", chain=chain), "fixed", "force")
    assert np.max(np.abs(plan.joint_efforts[:, 1])) <= effort * 1.002
    assert np.max(np.abs(plan.accelerations[:, 3])) <= accel * 1.002
    assert plan.time[-1] > free.time[-1]


def test_joint_limits_no_timing_of_the_duration_can_meet_are_a_joint_limit_error():
    chain = with_joint(ref.nasa_4dof(), "joint_2", velocity=0.05)
    with pytest.raises(JointLimitViolation) as err:
        planner.plan(timed("optimal", chain=chain), "fixed", "force")
    assert "joint_2" in str(err.value) and "shortest motion within them takes" in str(err.value)


def test_a_failing_timing_solver_falls_back_to_the_cycloid_or_says_what_happened(monkeypatch):
    def broken(*args, **kwargs):
        raise barrier.SolverFailure("the Newton system is not positive definite")

    monkeypatch.setattr(laws, "solve_barrier", broken)
    plan = planner.plan(timed("optimal"), "fixed", "force")
    assert any("timing solver failed" in n and "cycloid" in n for n in plan.notes)
    assert plan.summary.cost_integral == pytest.approx(planner.plan(report_problem(), "fixed", "force")
                                                       .summary.cost_integral, rel=1e-12)
    with pytest.raises(laws.TimingSolverError) as err:
        planner.plan(timed("time_optimal", max_base_force=10.0), "fixed", "force")
    assert err.value.code == "internal_error" and "timing solver failed" in str(err.value)


def test_a_motion_of_zero_length_stays_put():
    problem = timed("optimal")
    still = dataclasses.replace(problem, goal=problem.start_point)
    plan = planner.plan(still, "fixed", "force")
    assert np.max(np.abs(plan.positions - REPORT_START)) < 1e-9 and plan.summary.peak_force < 1e-9


def test_min_peak_combined_uses_the_weights_of_its_own_force_and_moment_plans():
    cases = planner.plan_cases(timed("min_peak"), "fixed")
    w = cases["combined"].weights
    assert w.force == pytest.approx(1.0 / np.mean(np.sum(cases["force"].base_force ** 2, axis=1)), rel=2e-2)
    assert not np.array_equal(cases["force"].positions, cases["moment"].positions)


def test_redundant_path_fit_reproduces_a_smooth_path():
    s = np.linspace(0.0, 1.0, 200)
    path = SplineRedundant.fit(s, np.column_stack([np.sin(2 * s), s**2]), 1.0)
    q, dq, ddq = path.evaluate(s[10:-10])
    np.testing.assert_allclose(q, np.column_stack([np.sin(2 * s[10:-10]), s[10:-10] ** 2]), atol=1e-6)
    np.testing.assert_allclose(dq[:, 1], 2 * s[10:-10], atol=1e-4)
    held = HeldRedundant(np.array([0.3]))
    assert np.all(held.evaluate(s)[0] == 0.3) and not np.any(held.evaluate(s)[1])


def test_seven_joint_chain_plans_under_every_optimised_timing():
    for timing in ("optimal", "min_peak", "time_optimal"):
        problem = dataclasses.replace(seven_problem(), settings=dataclasses.replace(seven_problem().settings,
                                                                                   timing=timing))
        plan = planner.plan(problem, "fixed", "force")
        assert plan.summary.max_tracking_error < 1e-9
        assert np.max(np.abs(plan.velocities[[0, -1]])) < 1e-7
        redundant = [problem.chain.joint_names.index(n) for n in SEVEN_REDUNDANT]
        np.testing.assert_allclose(plan.positions[:, redundant], np.tile(problem.start_positions[redundant],
                                                                        (plan.time.size, 1)), atol=1e-12)


@pytest.mark.parametrize("timing", ["cycloid", "optimal", "min_peak"])
def test_reach_comes_before_timing_and_timing_before_the_path(timing):
    """Error precedence (the service's): GOAL_UNREACHABLE (a reach bound, no IK) before INFEASIBLE_TIMING before
    GOAL_UNREACHABLE / SINGULAR_PATH found along the path."""
    far = dataclasses.replace(timed(timing), goal=np.array([5.0, 0.0, 0.0]), max_acceleration=0.1)
    with pytest.raises(GoalUnreachable, match="out of reach"):
        planner.plan(far, "fixed", "force")
    with pytest.raises(InfeasibleTiming):
        planner.plan(dataclasses.replace(timed(timing), max_acceleration=0.1), "fixed", "force")
