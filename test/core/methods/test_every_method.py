"""Every planning method on the report's §8.1 example: what each plan must hold.

The plans are computed once per process (planning_fixtures caches them) and shared.
Every check recomputes what it compares against from first principles: FK and the
cycloid for tracking, newton_euler for the wrench and the momentum, J⁺ for ``pinv``,
trapezoidal integrals for the summary, eqs. (38)–(39) for the combined weights.
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import WRENCH_COSTS
from base_reaction_planner.core.errors import InvalidRequest
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from helpers.plan_oracle import undeclared_end_acceleration
from helpers.planning_fixtures import (
    REPORT_DURATION,
    REPORT_START,
    SAMPLE_PERIOD,
    cost_of,
    hermite_residuals,
    report_cases,
    report_plan,
    report_problem,
    tracking_error,
    trapezoid,
    wrench_mismatch,
)

METHODS = ("fixed", "pinv", "local", "report", "global")
EXECUTABLE = ("fixed", "pinv", "local", "global")
CASES = WRENCH_COSTS  # the report's cases (plan_cases); the momentum case: test_momentum_cost.py
GRID = np.arange(round(REPORT_DURATION / SAMPLE_PERIOD) + 1) * SAMPLE_PERIOD


def _all_plans():
    return [(m, c) for m in METHODS for c in CASES]


@pytest.fixture(params=_all_plans(), ids=lambda mc: f"{mc[0]}-{mc[1]}")
def any_plan(request):
    method, case = request.param
    return report_cases(method)[case]


def _speeds(plan):
    return np.abs(plan.velocities)


# --- what every plan holds ---------------------------------------------------------------


def test_methods_are_the_five_of_the_issues():
    assert set(planner.METHODS) == set(METHODS)


def test_tracks_the_end_effector_line(any_plan):
    err = tracking_error(any_plan)
    assert err <= 1e-9
    assert any_plan.summary.max_tracking_error <= 1e-9
    assert any_plan.summary.max_tracking_error == pytest.approx(err, abs=1e-12)
    np.testing.assert_allclose(any_plan.ee_position, kin.forward_kinematics(any_plan.problem.chain,
                                                                            any_plan.positions), atol=1e-14)


def test_wrench_is_the_rnea_of_the_samples(any_plan):
    assert wrench_mismatch(any_plan) <= 1e-12


def test_output_grid_is_the_sample_period(any_plan):
    assert any_plan.time.shape == GRID.shape
    np.testing.assert_allclose(any_plan.time, GRID, rtol=0, atol=1e-12)
    n, m = GRID.size, any_plan.problem.chain.dof
    for name in ("positions", "velocities", "accelerations", "joint_efforts"):
        assert getattr(any_plan, name).shape == (n, m)
    for name in ("ee_position", "ee_target", "base_force", "base_moment"):
        assert getattr(any_plan, name).shape == (n, 3)


def test_first_sample_is_the_start(any_plan):
    assert np.max(np.abs(any_plan.positions[0] - REPORT_START)) <= 1e-9


def test_plan_is_labelled(any_plan):
    method, case = any_plan.method, any_plan.cost
    assert method in METHODS and case in CASES
    assert any_plan.joint_names == ["joint_1", "joint_2", "joint_3", "joint_4"]
    assert any_plan.base_frame == "base_link"


def test_summary_agrees_with_the_arrays(any_plan):
    s, t = any_plan.summary, any_plan.time
    f = np.linalg.norm(any_plan.base_force, axis=1)
    n = np.linalg.norm(any_plan.base_moment, axis=1)
    duration = t[-1] - t[0]
    assert s.peak_force == pytest.approx(f.max(), rel=1e-12)
    assert s.peak_moment == pytest.approx(n.max(), rel=1e-12)
    assert s.rms_force == pytest.approx(np.sqrt(trapezoid(t, f**2) / duration), rel=1e-12)
    assert s.rms_moment == pytest.approx(np.sqrt(trapezoid(t, n**2) / duration), rel=1e-12)
    assert s.cost_integrals["force"] == pytest.approx(trapezoid(t, f**2), rel=1e-12)
    assert s.cost_integrals["moment"] == pytest.approx(trapezoid(t, n**2), rel=1e-12)
    angular = ne.momentum(any_plan.problem.chain, any_plan.positions, any_plan.velocities)[1]
    assert s.cost_integrals["momentum"] == pytest.approx(trapezoid(t, np.sum(angular**2, axis=1)), rel=1e-12)
    assert s.cost_integral == pytest.approx(cost_of(any_plan, any_plan.weights), rel=1e-12)
    assert s.start_speed == pytest.approx(np.max(_speeds(any_plan)[0]), abs=1e-15)
    assert s.end_speed == pytest.approx(np.max(_speeds(any_plan)[-1]), abs=1e-15)
    assert s.impulse_count == len(any_plan.jumps)
    jf = [np.linalg.norm(j.impulse_force) for j in any_plan.jumps]
    jm = [np.linalg.norm(j.impulse_moment) for j in any_plan.jumps]
    assert s.total_impulse_force == pytest.approx(sum(jf), rel=1e-12, abs=0)
    assert s.total_impulse_moment == pytest.approx(sum(jm), rel=1e-12, abs=0)
    assert s.max_impulse_force == pytest.approx(max(jf, default=0.0), rel=1e-12, abs=0)
    assert s.max_impulse_moment == pytest.approx(max(jm, default=0.0), rel=1e-12, abs=0)
    assert set(s.as_dict()) >= {"peak_force", "rms_force", "cost_integrals", "impulse_count", "planning_time"}


def test_planning_time_is_the_method_s_wall_time():
    """The method's own time, without the planner's checks around it: most of the call for a plan of 2,001
    samples (with 201, fixed takes a few ms, and a pause in the checks outweighs it)."""
    import time

    planner.plan(report_problem(), "fixed", "force")  # a process's first plan loads the compiled kernels
    started = time.perf_counter()
    plan = planner.plan(report_problem(sample_period=0.001), "fixed", "force")
    wall = time.perf_counter() - started
    assert 0.3 * wall <= plan.summary.planning_time <= wall


@pytest.mark.parametrize("method", METHODS)
def test_plan_cases_carry_all_three_integrals(method):
    plans = report_cases(method)
    assert set(plans) == set(CASES)
    weights = plans["combined"].weights
    for case, plan in plans.items():
        assert plan.cost == case
        assert set(plan.summary.cost_integrals) == {"force", "moment", "combined", "momentum"}
        assert plan.summary.cost_integrals["combined"] == pytest.approx(cost_of(plan, weights), rel=1e-12)


@pytest.mark.parametrize("method", ["fixed", "local", "report", "global"])
def test_combined_weights_follow_eqs_38_39(method):
    """w₁ = 1/F_avg², F_avg² the time average of F₀ᵀF₀ over the force plan; w₂ likewise from the moment plan."""
    plans = report_cases(method)
    force, moment, combined = plans["force"], plans["moment"], plans["combined"]
    f_avg2 = trapezoid(force.time, np.sum(force.base_force**2, axis=1)) / REPORT_DURATION
    n_avg2 = trapezoid(moment.time, np.sum(moment.base_moment**2, axis=1)) / REPORT_DURATION
    assert combined.weights.force == pytest.approx(1.0 / f_avg2, rel=1e-12)
    assert combined.weights.moment == pytest.approx(1.0 / n_avg2, rel=1e-12)


def test_combined_cost_of_a_weight_independent_plan_is_2T():
    """For ``fixed`` the force and moment plans are the same motion, so ∫(F²/F_avg² + N²/N_avg²) dt = T + T."""
    for plan in report_cases("fixed").values():
        assert plan.summary.cost_integrals["combined"] == pytest.approx(2 * REPORT_DURATION, rel=1e-12)


@pytest.mark.parametrize("method", EXECUTABLE)
def test_executable_plans_start_and_end_at_rest_without_jumps(method):
    for plan in report_cases(method).values():
        assert plan.executable
        assert plan.jumps == ()
        assert np.max(_speeds(plan)[0]) <= 1e-12
        assert np.max(_speeds(plan)[-1]) <= 1e-12


@pytest.mark.parametrize("method", EXECUTABLE)
def test_no_plan_commands_an_acceleration_at_its_ends_it_does_not_declare(method):
    """Before the first point and after the last the arm is held at rest: the q̈ those points carry is a step,
    declared (with the wrench on both sides) and counted in the summary, or zero."""
    for plan in report_cases(method).values():
        assert undeclared_end_acceleration(plan) <= 1e-9, (plan.cost, plan.accelerations[[0, -1]])


@pytest.mark.parametrize("method,tolerance", [("fixed", 1e-6), ("pinv", 1e-6), ("global", 1e-6), ("local", 5e-5)])
def test_velocities_and_accelerations_are_the_derivatives_of_the_samples(method, tolerance):
    """q̇ and q̈ are what a controller following q would see (Hermite residual between samples).

    A velocity jump Δ would leave about h Δ / 2 = 5e-3 Δ; ``local``'s accelerations jump at step
    boundaries (only velocity continuity is enforced), hence its looser bound.
    """
    plan = report_plan(method, "force")
    pos, vel = hermite_residuals(plan)
    assert np.max(np.abs(pos)) <= tolerance
    assert np.max(np.abs(vel)) <= 0.02


def test_time_step_does_not_change_the_output_grid():
    for time_step in (0.05, 0.25):
        for method in ("local", "report", "fixed"):
            if method == "report" and time_step < 0.1:
                continue  # Hooke–Jeeves at 40 steps: slow, and tells nothing more
            plan = planner.plan(report_problem(time_step=time_step), method, "force")
            np.testing.assert_allclose(plan.time, GRID, rtol=0, atol=1e-12)
            assert tracking_error(plan) <= 1e-9
            if plan.steps is not None and len(plan.steps.time):
                np.testing.assert_allclose(np.diff(plan.steps.time), time_step, atol=1e-12)


def test_unknown_method_or_cost_is_an_invalid_request():
    with pytest.raises(InvalidRequest):
        planner.plan(report_problem(), "magic", "force")
    with pytest.raises(InvalidRequest):
        planner.plan(report_problem(), "fixed", "torque")
    with pytest.raises(InvalidRequest):
        planner.plan_cases(report_problem(), "fixed", ("force", "torque"))


# --- fixed, pinv ----------------------------------------------------------------------------


def test_fixed_keeps_the_redundant_joint_still():
    plan = report_plan("fixed", "force")
    assert np.all(plan.positions[:, 0] == REPORT_START[0])
    assert np.all(plan.velocities[:, 0] == 0.0)
    assert np.all(plan.accelerations[:, 0] == 0.0)
    assert np.max(np.abs(plan.velocities[:, 1:])) > 0.1  # the others do move


def test_pinv_velocities_are_the_least_norm_solution():
    plan = report_plan("pinv", "force")
    v = plan.problem.path().evaluate(plan.time)[1]
    jac = kin.jacobian(plan.problem.chain, plan.positions)
    expected = np.einsum("nij,nj->ni", np.linalg.pinv(jac), v)
    assert np.max(np.abs(plan.velocities - expected)) <= 1e-10 * np.max(np.abs(expected))
    # and it is not the fixed plan: the redundant joint does move
    assert np.max(np.abs(plan.velocities[:, 0])) > 1e-3


def test_pinv_velocities_have_the_least_norm_among_path_velocities():
    """At pinv's own samples, any other q̇ with J q̇ = v (other q̇₁, q̇_n by eq. 19) is no shorter."""
    plan = report_plan("pinv", "force")
    resolver = plan.problem.resolver()
    v = plan.problem.path().evaluate(plan.time)[1]
    rng = np.random.default_rng(31)
    own = np.linalg.norm(plan.velocities, axis=1)
    for qd1 in (np.zeros(plan.time.size), plan.velocities[:, 0] + rng.normal(scale=0.05, size=plan.time.size)):
        other = resolver.velocities(plan.positions, v, qd1[:, None])
        assert np.all(own <= np.linalg.norm(other, axis=1) * (1 + 1e-12) + 1e-15)


# --- local --------------------------------------------------------------------------------


def _velocity_step_ratio(plan) -> float:
    """max |Δq̇| between samples over max|q̈|·h, per joint: ≈ 1 for a continuous q̇, ≫ 1 for a jump."""
    dq = np.abs(np.diff(plan.velocities, axis=0))
    bound = np.max(np.abs(plan.accelerations), axis=0) * np.diff(plan.time)[:, None] + 1e-12
    return float(np.max(dq / bound))


@pytest.mark.parametrize("case", CASES)
def test_local_is_velocity_continuous(case):
    assert _velocity_step_ratio(report_plan("local", case)) <= 1.05


def test_the_continuity_check_sees_the_report_s_jumps():
    assert _velocity_step_ratio(report_plan("report", "force")) > 5.0


@pytest.mark.parametrize("case", CASES)
def test_local_is_at_rest_at_both_ends(case):
    plan = report_plan("local", case)
    assert np.max(np.abs(plan.velocities[0])) <= 1e-12
    assert np.max(np.abs(plan.velocities[-1])) <= 1e-12
    assert plan.summary.end_speed <= 1e-12
    assert np.max(np.abs(plan.velocities[:, 0])) > 1e-3  # it does use the redundancy


# --- report ---------------------------------------------------------------------------------


def _mean_step_force(plan) -> float:
    return float(np.mean(np.linalg.norm(plan.steps.base_force, axis=1)))


def test_report_reproduces_the_ranking_of_section_8_4_at_its_step_ends():
    """§8.4: base force smallest in Case 1 (force), largest in Case 2 (moment), Case 3 in between."""
    f = {case: _mean_step_force(report_plan("report", case)) for case in CASES}
    assert f["force"] < f["combined"] < f["moment"], f


def test_report_steps_are_the_optimisation_steps():
    plan = report_plan("report", "force")
    np.testing.assert_allclose(plan.steps.time, np.arange(1, 21) * 0.1, atol=1e-12)
    assert plan.steps.base_force.shape == (20, 3) and plan.steps.base_moment.shape == (20, 3)
    assert np.all(plan.steps.evaluations > 0)


@pytest.mark.parametrize("case", CASES)
def test_report_is_not_executable_and_lists_its_jumps(case):
    plan = report_plan("report", case)
    assert not plan.executable
    assert len(plan.jumps) > 0
    assert plan.summary.impulse_count == len(plan.jumps)
    assert plan.summary.max_impulse_force > 0.0 and plan.summary.max_impulse_moment > 0.0
    assert any("executable" in note for note in plan.notes)


@pytest.mark.parametrize("case", CASES)
def test_report_impulses_are_the_momentum_change_of_each_jump(case):
    plan = report_plan("report", case)
    chain = plan.problem.chain
    for jump in plan.jumps:
        i = int(np.argmin(np.abs(plan.time - jump.time)))
        assert abs(plan.time[i] - jump.time) <= 1e-9  # jumps sit on step boundaries, which are samples
        q = plan.positions[i]
        p0, l0 = ne.momentum(chain, q, jump.velocity_before)
        p1, l1 = ne.momentum(chain, q, jump.velocity_after)
        scale = max(1.0, np.linalg.norm(p1 - p0), np.linalg.norm(l1 - l0))
        np.testing.assert_allclose(jump.impulse_force, -(np.ravel(p1) - np.ravel(p0)), rtol=0, atol=1e-8 * scale)
        np.testing.assert_allclose(jump.impulse_moment, -(np.ravel(l1) - np.ravel(l0)), rtol=0, atol=1e-8 * scale)
        # both velocities keep the end effector on its path: J q̇ = v on either side
        v = plan.problem.path().evaluate(jump.time)[1][0]
        jac = kin.jacobian(chain, q)
        for qd in (jump.velocity_before, jump.velocity_after):
            assert np.max(np.abs(jac @ qd - v)) <= 1e-8


@pytest.mark.parametrize("case", CASES)
def test_report_jump_velocities_are_the_plan_s_one_sided_limits(case):
    plan = report_plan("report", case)
    times = [j.time for j in plan.jumps]
    assert times == sorted(times)
    for jump in plan.jumps:
        i = int(np.argmin(np.abs(plan.time - jump.time)))
        if jump.time == 0.0:
            assert np.max(np.abs(jump.velocity_before)) <= 1e-12  # from rest
            np.testing.assert_allclose(jump.velocity_after, plan.velocities[0], atol=1e-9)
        elif i == plan.time.size - 1:
            assert np.max(np.abs(jump.velocity_after)) <= 1e-12  # to rest at T
            np.testing.assert_allclose(jump.velocity_before, plan.velocities[-1], atol=1e-9)
        else:
            np.testing.assert_allclose(jump.velocity_after, plan.velocities[i], atol=1e-9)  # right limit
            left = 2 * plan.velocities[i - 1] - plan.velocities[i - 2]  # extrapolated from the left
            assert np.max(np.abs(jump.velocity_before - left)) <= 0.02


def test_report_jump_at_the_start_is_large():
    plan = report_plan("report", "force")
    first = plan.jumps[0]
    assert first.time == 0.0
    dq1 = abs(first.velocity_after[0] - first.velocity_before[0])
    assert dq1 > 0.3  # the issue's independent run: 0.77 rad/s
    assert dq1 == pytest.approx(0.77, abs=0.1)


def test_report_impulses_exceed_the_smooth_reaction_impulse():
    """the jumps' impulses, in total, are more than the whole smooth reaction impulse."""
    plan = report_plan("report", "force")
    smooth = trapezoid(plan.time, np.linalg.norm(plan.base_force, axis=1))
    assert plan.summary.total_impulse_force > smooth
    assert plan.summary.max_impulse_force == pytest.approx(8.4, abs=0.05)  # docs/results.md's table


# --- the fast per-step solver ---------------------------------------------------------------


def _step_costs(plan, weights) -> np.ndarray:
    return weights.evaluate(plan.steps.base_force, plan.steps.base_moment)


@pytest.fixture(scope="module")
def local_hooke_jeeves():
    return planner.plan(report_problem(step_solver="hooke_jeeves"), "local", "force")


def test_newton_and_hooke_jeeves_start_from_the_same_first_step(local_hooke_jeeves):
    newton = report_plan("local", "force")
    a, b = _step_costs(newton, newton.weights), _step_costs(local_hooke_jeeves, newton.weights)
    assert a.shape == b.shape
    assert a[0] <= b[0] * (1 + 1e-9)  # the same state at t = 0: Newton's step optimum is no worse
    np.testing.assert_allclose(a, b, rtol=1e-6)  # the chains of steps stay close


@pytest.mark.parametrize("method", ["fixed", "pinv", "report"])
def test_other_methods_declare_no_acceleration_steps(method):
    plan = report_plan(method, "force")
    assert plan.acceleration_steps == () and plan.summary.acceleration_step_count == 0


@pytest.mark.parametrize("case", CASES)
def test_global_declares_its_steps_from_and_back_to_rest(case):
    """q̈ is free at both ends by default: the arm at rest steps to q̈(0) at t = 0 and from q̈(T) back to rest
    after T. Both steps are declared, with the wrench on either side, and nothing else is."""
    plan = report_plan("global", case)
    first, last = plan.acceleration_steps
    assert (first.time, last.time) == (0.0, REPORT_DURATION) and plan.summary.acceleration_step_count == 2
    np.testing.assert_array_equal(first.acceleration_before, 0.0)
    np.testing.assert_array_equal(first.acceleration_after, plan.accelerations[0])
    np.testing.assert_array_equal(last.acceleration_before, plan.accelerations[-1])
    np.testing.assert_array_equal(last.acceleration_after, 0.0)
    chain = plan.problem.chain
    for step, k in ((first, 0), (last, -1)):
        assert step.size == pytest.approx(np.max(np.abs(plan.accelerations[k])), rel=1e-15)
        for qdd, force, moment in ((step.acceleration_before, step.force_before, step.moment_before),
                                   (step.acceleration_after, step.force_after, step.moment_after)):
            dyn = ne.inverse_dynamics(chain, plan.positions[k], plan.velocities[k], qdd)
            np.testing.assert_allclose(dyn.base_force[0], force, rtol=0, atol=1e-12)
            np.testing.assert_allclose(dyn.base_moment[0], moment, rtol=0, atol=1e-12)
    np.testing.assert_allclose(last.force_before, plan.base_force[-1], rtol=0, atol=1e-12)  # the before side at T
    assert np.linalg.norm(last.force_before) > 1.0 and np.linalg.norm(first.force_after) > 1.0
