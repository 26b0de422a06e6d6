"""The stepwise schemes as a whole: ``local`` brakes to rest with the cubic and declares its acceleration
steps; ``report`` jumps at every step start and at the stop."""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import WRENCH_COSTS
from base_reaction_planner.core.model import newton_euler as ne
from helpers.planning_fixtures import REPORT_DURATION, report_plan


@pytest.mark.parametrize("case", WRENCH_COSTS)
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


def test_local_counts_an_acceleration_step_at_every_step_boundary():
    """... and the one from rest at t = 0, where the first step's q̈_r = C ḟ is not zero."""
    plan = report_plan("local", "force")
    steps = plan.acceleration_steps
    np.testing.assert_allclose([s.time for s in steps], np.arange(0, 16) * 0.1, atol=1e-12)  # incl. brake start 1.5
    assert np.all(steps[0].acceleration_before == 0.0)
    np.testing.assert_array_equal(steps[0].acceleration_after, plan.accelerations[0])
    assert np.max(np.abs(plan.accelerations[-1])) <= 1e-9  # the cubic brake ends at q̈ = 0: no step at T
    s = plan.summary
    assert s.acceleration_step_count == 16
    assert s.max_acceleration_step == max(np.max(np.abs(a.acceleration_after - a.acceleration_before)) for a in steps)
    assert s.max_force_step == pytest.approx(max(np.linalg.norm(a.force_after - a.force_before) for a in steps))
    assert s.max_acceleration_step > 0.1 and s.max_force_step > 0.5
    note = [n for n in plan.notes if "accelerations step at 15 step boundaries" in n]
    assert note and f"{s.max_force_step:.4g} N" in note[0]
    chain = plan.problem.chain
    for step in steps[1:]:  # the step boundaries (the one from rest at t = 0 is checked above)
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


@pytest.mark.parametrize("case", WRENCH_COSTS)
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


def test_local_without_a_braking_phase_plans_and_ends_moving():
    """The report's example with ``local_brake_time: 0``: velocity-continuous to T, still moving there."""
    from helpers.planning_fixtures import report_problem

    plan = planner.plan(report_problem(local_brake_time=0.0), "local", "force")
    assert np.all(np.isfinite(plan.positions))
    assert plan.summary.end_speed > 0.1  # no braking: q̇_r is still large at T
    assert plan.summary.cost_integral < report_plan("local", "force").summary.cost_integral  # braking costs


@pytest.mark.parametrize("time_step", [5.0, 2.0, 1.9])
@pytest.mark.parametrize("method", ["local", "report"])
def test_a_time_step_as_long_as_the_motion_plans_one_step(method, time_step):
    """T = 2 s: a step of 1.9 s or more leaves ``local`` no step before its braking phase (0.5 s), and ``report``
    one step. Both plan the line (it used to be GOAL_UNREACHABLE: eq. 26 predicted the step end across the whole
    line from q₀). ``local`` then holds the redundant joint still: the fixed motion, and it says so."""
    from helpers.planning_fixtures import report_problem, tracking_error

    plan = planner.plan(report_problem(time_step=time_step), method, "force")
    assert tracking_error(plan) <= 1e-9
    if method == "local":
        fixed = report_plan("fixed", "force")
        np.testing.assert_allclose(plan.positions, fixed.positions, rtol=0, atol=1e-9)
        assert any("leaves no optimisation step" in n for n in plan.notes), plan.notes
