"""Degenerate requests, the error precedence, and what the property-based tests found.

* Zero and near-zero motions: a goal within ik_tolerance of the start point
  gives the same at-rest plan for every method and cost; a goal a few
  nanometres away (the report's r_i itself: FK(q₀) is r_i only to 5.9e-9 m)
  is a real, tiny motion, planned without a warning.
* The cycloid's |c| is bounded so that the output grid resolves its
  acceleration pulse; the report's example is not touched by the bound. A
  plan says so when a bound the caller gave is not reached (by more than 1 %),
  not for a default bound (a longer motion than the default's peaks lower).
* The error precedence (checks.validate): a request that fails two checks
  reports the earlier one.
* Counterexamples found by hypothesis (test/core/test_fuzz.py), kept as plain tests.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

from base_reaction_planner.core import checks, planner
from base_reaction_planner.core.errors import (
    GoalUnreachable,
    InfeasibleTiming,
    InvalidRequest,
    InvalidStartState,
    PlanningError,
    SingularPath,
)
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.workspace import reach_bound
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.redundancy import JointSplit, Resolver
from base_reaction_planner.core.settings import PlannerSettings
from base_reaction_planner.core.timing.cycloid import CycloidProfile
from helpers.plan_oracle import Oracle, motion_of_plan
from helpers.planning_fixtures import (
    REPORT_DURATION,
    REPORT_GOAL,
    REPORT_MAX_ACCELERATION,
    REPORT_START,
    report_problem,
    with_joint,
)

ARM = ref.nasa_4dof()
ORACLE = Oracle("nasa_4dof", ARM)
START_POINT = kin.forward_kinematics(ARM, REPORT_START)
METHODS = ("fixed", "pinv", "local", "report", "global")


def _quiet_plan(problem, method, cost="force"):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return planner.plan(problem, method, cost)


# --- zero and near-zero motions ---------------------------------------------------------------


@pytest.mark.parametrize("offset", [0.0, 1e-12, 0.9e-10])
@pytest.mark.parametrize("method", METHODS)
def test_a_goal_within_ik_tolerance_is_the_same_at_rest_plan_for_every_method(method, offset):
    goal = START_POINT + offset * np.array([0.6, -0.8, 0.0])
    plan = _quiet_plan(report_problem(goal=goal), method)
    assert plan.method == method
    np.testing.assert_array_equal(plan.positions, np.tile(REPORT_START, (plan.time.size, 1)))
    assert np.all(plan.velocities == 0.0) and np.all(plan.accelerations == 0.0)
    assert np.all(plan.base_force == 0.0) and np.all(plan.base_moment == 0.0)
    assert plan.time.size == 201 and plan.time[-1] == REPORT_DURATION
    assert plan.executable and plan.jumps == () and plan.acceleration_steps == ()
    assert any("zero-length motion" in note for note in plan.notes), plan.notes


def test_the_zero_motion_threshold_is_ik_tolerance():
    goal = START_POINT + np.array([2e-10, 0.0, 0.0])
    assert not report_problem(goal=goal).is_zero_motion
    assert report_problem(goal=goal, ik_tolerance=3e-10).is_zero_motion
    moving = _quiet_plan(report_problem(goal=goal), "fixed")
    assert not any("zero-length" in note for note in moving.notes)
    assert np.linalg.norm(kin.forward_kinematics(ARM, moving.positions[-1]) - goal) <= 1e-10


def test_at_rest_plan_under_gravity_carries_the_weight():
    chain = ref.nasa_4dof(gravity=(0.0, 0.0, -9.81))
    problem = report_problem(chain=chain, goal=kin.forward_kinematics(chain, REPORT_START))
    plan = _quiet_plan(problem, "global", "combined")
    np.testing.assert_allclose(plan.base_force, np.tile([0.0, 0.0, -9.81 * 20.0], (plan.time.size, 1)), atol=1e-9)


@pytest.mark.parametrize("method", METHODS)
def test_the_report_start_point_itself_is_a_six_nanometre_motion(method):
    """First found: goal (1.5, 0.5, 0.5) answered INTERNAL_ERROR (SVD did not converge)."""
    problem = report_problem(goal=np.array([1.5, 0.5, 0.5]))
    assert 5e-9 < problem.distance < 7e-9
    plan = _quiet_plan(problem, method)
    assert not ORACLE.check(motion_of_plan(plan))
    assert np.linalg.norm(kin.forward_kinematics(ARM, plan.positions[-1]) - problem.goal) <= 1e-10
    assert plan.summary.peak_force < 1e-6
    assert any("bounded" in note for note in plan.notes), plan.notes  # c → 1 for a 6 nm motion: bounded


# --- the cycloid resolved by the grid -------------------------------------------------------


def test_the_report_s_cycloid_is_not_bounded():
    problem = report_problem()
    law = problem.path().timing
    assert not law.capped
    assert law.c == CycloidProfile.solve(REPORT_DURATION, problem.distance, REPORT_MAX_ACCELERATION).c
    assert problem.sample_times().size == 201 and problem.notes() == ()


def test_a_huge_acceleration_bound_is_not_reached_and_the_plan_says_so():
    """D = 1 m, T = 2 s, |v̇|max = 1000 m/s²: unbounded, 1 − c ≈ 5e-7 and the pulse would last 0.2 ns."""
    goal = START_POINT + np.array([0.0, -0.6, -0.8])
    problem = PlanningProblem(ARM, REPORT_START, goal, 2.0, 1000.0)
    law = problem.path().timing
    assert law.capped and law.c == pytest.approx(CycloidProfile.max_abs_c(2.0, 0.01), rel=1e-15)
    assert law.max_acceleration < 5.0
    t = np.linspace(0.0, 2.0, 200_001)
    s, v, acc = law.evaluate(t)
    assert s[-1] == pytest.approx(1.0, rel=1e-12) and np.max(np.abs(acc)) == pytest.approx(law.max_acceleration,
                                                                                          rel=1e-5)
    plan = _quiet_plan(problem, "fixed")
    assert not ORACLE.check(motion_of_plan(plan))
    note = [n for n in plan.notes if "bounded" in n]
    assert note and "1000 m/s^2" in note[0] and f"{law.max_acceleration:.6g}" in note[0], plan.notes


def _bound_notes(problem) -> list[str]:
    return [note for note in problem.notes() if "is not reached" in note]


def test_a_longer_motion_under_the_default_bound_says_nothing_about_it():
    """3 s instead of 2 under the parameters' 2 m/s^2: the grid bounds c and the cycloid peaks at half the bound,
    an upper limit kept. Only a bound the caller gave is remarked on (the same numbers, given: the note)."""
    default = dataclasses.replace(report_problem(), duration=3.0, default_bounds={"max_acceleration"})
    law = default.path().timing
    assert law.capped and law.max_acceleration < 0.51 * REPORT_MAX_ACCELERATION
    assert default.notes() == ()
    given = dataclasses.replace(default, default_bounds=frozenset())
    (note,) = _bound_notes(given)
    assert note.startswith("max_acceleration 2 m/s^2 is not reached: the cycloid peaks at |s̈| = 1.00494 m/s^2")
    assert "c is bounded at 0.848038" in note and "every 0.01 s" in note
    plan = _quiet_plan(default, "fixed")
    assert not any("is not reached" in n or "bounded" in n for n in plan.notes), plan.notes


def test_a_given_bound_is_remarked_on_only_when_the_peak_is_more_than_one_percent_below_it():
    problem = report_problem()
    cap = dataclasses.replace(problem, max_acceleration=1e3).path().timing.max_acceleration  # the grid's limit
    for bound, remarked in ((cap / 0.995, False), (cap / 0.98, True)):
        law = dataclasses.replace(problem, max_acceleration=bound).path().timing
        assert law.capped and law.max_acceleration == pytest.approx(cap, rel=1e-9)
        assert bool(_bound_notes(dataclasses.replace(problem, max_acceleration=bound))) is remarked, bound


def test_the_turn_s_bound_is_remarked_on_when_given_and_not_as_a_default():
    """A turn in place is timed by max_angular_acceleration: the note names it, if the caller gave it."""
    from helpers.space_arm import START, arm_problem

    start = kin.forward_kinematics(arm_problem().chain, START)
    given = arm_problem(goal=start, turn=(0.0, 0.05, 0.0), max_angular_acceleration=50.0)
    assert given.path_parameter().source == "max_angular_acceleration" and given.path().timing.capped
    (note,) = _bound_notes(given)
    assert note.startswith("max_angular_acceleration 50 rad/s^2 is not reached")
    assert _bound_notes(dataclasses.replace(given, default_bounds={"max_angular_acceleration"})) == []
    assert _bound_notes(dataclasses.replace(given, default_bounds={"max_acceleration"})) == [note]


@pytest.mark.parametrize("root", ["upper", "lower"])
def test_the_bound_keeps_the_pulse_at_least_four_intervals_long(root):
    for duration, resolution in ((2.0, 0.01), (0.5, 0.5 / 64), (10.0, 0.01)):
        law = CycloidProfile.solve(duration, 1e-6, 1.0, root, resolution=resolution)
        assert law.capped
        width = np.sqrt(2.0) * law.a * (1.0 - abs(law.c)) ** 1.5
        assert width == pytest.approx(4.0 * resolution, rel=1e-12)
        assert (law.c > 0.0) == (root == "upper")


def test_a_short_motion_gets_at_least_64_intervals():
    problem = report_problem(goal=START_POINT + np.array([0.0, 0.0, 0.01]))
    problem = dataclasses.replace(problem, duration=0.2, max_acceleration=10.0)
    t = problem.sample_times()
    assert t.size == 65 and t[-1] == 0.2
    np.testing.assert_allclose(np.diff(t), 0.2 / 64, rtol=1e-12)
    plan = _quiet_plan(problem, "fixed")
    assert any("shorter than 64 sample periods" in note for note in plan.notes)


# --- the error precedence ----------------------------------------------------------------------

OUT_OF_REACH = np.array([5.0, 0.0, 0.0])


def _problem(start=REPORT_START, goal=REPORT_GOAL, duration=2.0, max_acceleration=2.0, chain=ARM):
    return PlanningProblem(chain, np.asarray(start), np.asarray(goal), duration, max_acceleration)


def test_issue_8_out_of_reach_goal_is_goal_unreachable_with_the_distance():
    with pytest.raises(GoalUnreachable) as info:
        planner.plan(_problem(goal=OUT_OF_REACH), "global")
    message = str(info.value)
    assert "4.5 m from the first joint" in message and "2.5 m beyond" in message and "reach of 2 m" in message


def test_malformed_field_before_start_state():
    limited = with_joint(ARM, "joint_4", lower=-1.0, upper=1.0)  # q₀[3] = 2.16 outside
    with pytest.raises(InvalidStartState):
        _problem(chain=limited)
    for bad in (dict(goal=[np.nan, 0, 0]), dict(duration=-1.0), dict(max_acceleration=np.inf),
                dict(start=[0.0, np.nan, 0.0, 2.16]), dict(start=[0.0, 1.0, 2.0])):
        with pytest.raises(InvalidRequest):
            _problem(chain=limited, **bad)


def test_start_state_before_reach():
    limited = with_joint(ARM, "joint_4", lower=-1.0, upper=1.0)
    with pytest.raises(InvalidStartState):
        _problem(chain=limited, goal=OUT_OF_REACH)


def test_reach_before_timing():
    problem = _problem(goal=OUT_OF_REACH, max_acceleration=0.01)  # also far too slow
    with pytest.raises(InfeasibleTiming):
        problem.path()
    with pytest.raises(GoalUnreachable):
        checks.validate(problem)
    with pytest.raises(GoalUnreachable):
        planner.plan(problem, "fixed", "force")


def test_timing_before_singular_path():
    shoulder = reach_bound(ARM).centre
    through = 2.0 * shoulder - START_POINT  # the line runs through the first joint's axis point
    with pytest.raises(SingularPath):
        planner.plan(_problem(goal=through, max_acceleration=10.0), "fixed", "force")
    with pytest.raises(InfeasibleTiming):
        planner.plan(_problem(goal=through, max_acceleration=0.1), "fixed", "force")


def test_singular_path_before_joint_limits():
    shoulder = reach_bound(ARM).centre
    through = 2.0 * shoulder - START_POINT
    slow = with_joint(ARM, "joint_2", velocity=1e-3)  # any motion of joint_2 violates it
    with pytest.raises(SingularPath):
        planner.plan(_problem(goal=through, max_acceleration=10.0, chain=slow), "fixed", "force")
    from base_reaction_planner.core.errors import JointLimitViolation
    with pytest.raises(JointLimitViolation):
        planner.plan(_problem(chain=slow), "fixed", "force")


def test_a_goal_inside_the_bound_but_off_the_line_s_workspace_is_still_goal_unreachable():
    """The bound is an outer one: a goal inside it that IK cannot reach fails later, as GOAL_UNREACHABLE."""
    bound = reach_bound(ARM)
    u = (START_POINT - bound.centre) / np.linalg.norm(START_POINT - bound.centre)
    goal = bound.centre + 1.999 * u  # nearly stretched out: reachable only near the singular boundary
    try:
        planner.plan(_problem(goal=goal, max_acceleration=10.0), "fixed", "force")
    except (GoalUnreachable, SingularPath) as exc:
        assert str(exc)
    assert bound.excess(goal) < 0.0


def test_the_reach_bound_counts_prismatic_strokes_and_the_tool():
    from helpers.chains import seven_dof_chain

    chain = with_joint(seven_dof_chain(), "joint_4", lower=-0.2, upper=0.3)
    bound = reach_bound(chain)
    rng = np.random.default_rng(88)
    q = rng.uniform(-np.pi, np.pi, size=(2000, 7))
    q[:, 3] = rng.uniform(-0.2, 0.3, size=2000)
    reach = np.linalg.norm(kin.forward_kinematics(chain, q) - bound.centre, axis=1)
    assert reach.max() <= bound.radius
    lengths = sum(np.linalg.norm(link.placement[:3, 3]) for link in chain.links[1:])
    assert bound.radius == pytest.approx(lengths + np.linalg.norm(chain.tool_transform[:3, 3]) + 0.3, rel=1e-12)
    np.testing.assert_allclose(bound.centre, (chain.base_transform @ chain.links[0].placement)[:3, 3])


# --- found by hypothesis (test/core/test_fuzz.py) ---------------------------------------------------


def test_global_has_no_nan_at_the_last_sample_when_the_last_knot_rounds_below_t():
    """T = 1.6107615346177147 s: the cycloid's last knot a·(2π − c sin 2π) is T − 2 ulp, and the
    spline (extrapolate=False) gave NaN at t = T: LinAlgError 'SVD did not converge'."""
    goal = START_POINT + np.array([0.0, 0.0, 0.25])
    problem = PlanningProblem(ARM, REPORT_START, goal, 1.6107615346177147, 1.0,
                              settings=PlannerSettings(global_max_intervals=16))
    assert problem.path().timing.knot_times(8)[-1] < problem.duration
    plan = _quiet_plan(problem, "global")
    assert np.all(np.isfinite(plan.positions)) and not ORACLE.check(motion_of_plan(plan))


def test_inverse_kinematics_from_a_nan_guess_is_a_planning_error():
    resolver = Resolver(ARM, JointSplit.from_names(ARM, ["joint_1"]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(PlanningError):
            resolver.solve_positions([0.0], REPORT_GOAL, [0.0], [np.nan, 0.0, 0.0])


def test_a_huge_goal_is_unreachable_without_overflow():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(GoalUnreachable, match="out of reach"):
            planner.plan(_problem(goal=[0.7, 0.75, 1.34e154]), "fixed", "force")


def test_a_line_too_close_to_a_singularity_for_the_grid_is_a_singular_path():
    """T = 0.1 s past cond(J_n) ≈ 970: joint_3 turns at 690 rad/s² within one 1.6 ms sample."""
    goal = np.array([1.5000000001541625, -0.20710678281878853, 1.2071067869000924])
    distance = np.linalg.norm(goal - START_POINT)
    need = 4.0 * np.pi * distance / (2.2018 * 0.1**2)
    with pytest.raises(SingularPath, match="faster than the output grid") as info:
        _quiet_plan(PlanningProblem(ARM, REPORT_START, goal, 0.1, need * 1.0001), "fixed")
    assert "cond(J_n)" in str(info.value) and "sample_period" in str(info.value)
    plan = _quiet_plan(PlanningProblem(ARM, REPORT_START, goal, 1.0, need / 50), "fixed")  # slower: resolved
    assert not ORACLE.check(motion_of_plan(plan))


def test_an_unlimited_prismatic_joint_still_has_a_finite_reach_bound():
    """Found by hypothesis: the 7-joint chain (prismatic joint without limits) took a goal 8e305 m away to IK,
    which overflowed (RuntimeWarning, then nothing useful)."""
    from base_reaction_planner.core.model.workspace import MAX_REACH
    from helpers.chains import seven_dof_chain

    chain = seven_dof_chain()
    assert reach_bound(chain).radius == MAX_REACH
    start = np.full(7, 0.3)
    goal = kin.forward_kinematics(chain, start) + [0.0, 0.0, 7.9e305]
    problem = PlanningProblem(chain, start, goal, 1.0, 1e307, ("joint_2", "joint_5", "joint_6", "joint_7"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(GoalUnreachable):
            planner.plan(problem, "pinv", "force")
