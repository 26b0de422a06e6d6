"""base_reaction_planner.ros.conversions without DDS: request → problem, Plan → messages."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from base_reaction_planner import parameters
from base_reaction_planner.core import errors, planner
from base_reaction_planner.core.planner import PlanResult
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.ros import conversions as conv
from helpers.ros_rig import PARAMS_FILE, configured, make_request, stamps_ns, times_ns


@pytest.fixture(scope='module')
def params():
    return parameters.read_params_file(PARAMS_FILE)


@pytest.fixture(scope='module')
def problem(params):
    return PlanningProblem(
        parameters.build_chain(params), np.array(params['start_positions']), np.array(params['goal']),
        params['duration'], params['max_acceleration'], tuple(params['robot.redundant_joints']),
        parameters.build_settings(params))


@pytest.fixture(scope='module')
def plan(problem):
    return planner.plan(problem, 'fixed', 'force')


def _joint_state(names, positions):
    from sensor_msgs.msg import JointState

    return JointState(name=list(names), position=[float(v) for v in positions])


# ----------------------------------------------------------------- time


@pytest.mark.parametrize('seconds, sec, nanosec', [
    (0.0, 0, 0), (0.01, 0, 10_000_000), (1.37, 1, 370_000_000), (2.0, 2, 0), (1e-9, 0, 1), (0.4e-9, 0, 0),
    (12345.000000001, 12345, 1),
])
def test_duration_msg_rounds_to_the_nanosecond(seconds, sec, nanosec):
    msg = conv.duration_msg(seconds)
    assert (msg.sec, msg.nanosec) == (sec, nanosec)
    assert abs(conv.seconds_of(msg) - seconds) <= 5e-10


def test_grid_times_survive_the_round_trip_to_1e12():
    t = np.arange(201) * 0.01
    back = np.array([conv.seconds_of(conv.duration_msg(v)) for v in t])
    assert np.max(np.abs(back - t)) < 1e-12


def test_time_msg_from_nanoseconds():
    msg = conv.time_msg(1_700_000_000_123_456_789)
    assert (msg.sec, msg.nanosec) == (1_700_000_000, 123_456_789)
    assert conv.nanoseconds_of(msg) == 1_700_000_000_123_456_789


# ----------------------------------------------------------- error codes


def test_every_core_error_maps_to_its_constant(srv):
    classes = [c for c in vars(errors).values() if isinstance(c, type) and issubclass(c, errors.PlanningError)]
    assert len(classes) >= 7
    for cls in classes:
        want = getattr(srv.Response, cls.code.upper())
        assert conv.error_code(cls('x'), srv.Response) == want, cls
    assert conv.error_code(errors.SingularPath('x'), srv.Response) == srv.Response.SINGULAR_PATH
    assert conv.error_code(errors.JointLimitViolation('x'), srv.Response) == srv.Response.JOINT_LIMITS


def test_other_exceptions_are_internal_errors(srv):
    for exc in (RuntimeError('x'), np.linalg.LinAlgError('Singular matrix'), KeyError('k'), errors.PlanningError()):
        assert conv.error_code(exc, srv.Response) == srv.Response.INTERNAL_ERROR


def test_fill_error_messages(srv):
    res = conv.fill_error(srv.Response(), errors.InfeasibleTiming('too fast: 1.5 m/s^2 needed'))
    assert (res.success, res.error_code, res.message) == (False, srv.Response.INFEASIBLE_TIMING,
                                                          'too fast: 1.5 m/s^2 needed')
    res = conv.fill_error(srv.Response(), ZeroDivisionError('division by zero'))
    assert res.error_code == srv.Response.INTERNAL_ERROR
    assert res.message == 'internal error: ZeroDivisionError: division by zero'


# ------------------------------------------------------------- requests


def test_empty_request_takes_every_value_from_the_parameters(params):
    resolved = conv.resolve_request(make_request(), configured(params))
    p = resolved.problem
    assert resolved.method == params['method'] and resolved.cost == params['cost']
    assert resolved.start_source == 'parameter'
    assert p.start_positions.tolist() == params['start_positions']
    assert p.goal.tolist() == params['goal']
    assert p.duration == params['duration'] and p.max_acceleration == params['max_acceleration']
    assert p.settings == parameters.build_settings(params)
    assert p.redundant_joints == tuple(params['robot.redundant_joints'])
    assert p.chain.joint_names == params['robot.joint_names']


def test_request_fields_override_the_parameters(params):
    request = make_request(start_positions=[0.1, 0.2, 0.3, 0.4], goal=(1.0, 0.5, 0.25), duration=3.0,
                           max_acceleration=1.25, time_step=0.05, cost='moment', method='pinv')
    resolved = conv.resolve_request(request, configured(params))
    p = resolved.problem
    assert resolved.start_source == 'request'
    assert (resolved.method, resolved.cost) == ('pinv', 'moment')
    assert p.start_positions.tolist() == [0.1, 0.2, 0.3, 0.4]
    assert p.goal.tolist() == [1.0, 0.5, 0.25]
    assert (p.duration, p.max_acceleration, p.settings.time_step) == (3.0, 1.25, 0.05)


def test_the_method_follows_the_core_method_list(params):
    for method in planner.METHODS:
        assert conv.resolve_request(make_request(method=method), configured(params)).method == method
    with pytest.raises(errors.InvalidRequest, match="unknown method 'bogus'") as info:
        conv.resolve_request(make_request(method='bogus'), configured(params))
    assert all(m in str(info.value) for m in planner.METHODS)


def test_unknown_cost(params):
    with pytest.raises(errors.InvalidRequest, match="unknown cost 'torque'; known costs: force, moment, combined"):
        conv.resolve_request(make_request(cost='torque'), configured(params))


@pytest.mark.parametrize('fields, pattern', [
    (dict(duration=math.nan), 'duration must be finite, got nan'),
    (dict(duration=math.inf), 'duration must be finite, got inf'),
    (dict(max_acceleration=-math.inf), 'max_acceleration must be finite, got -inf'),
    (dict(time_step=math.nan), 'time_step must be finite'),
    (dict(goal=(0.0, math.nan, 0.0)), r'goal must be finite, got \[0.0, nan, 0.0\]'),
    (dict(start_positions=[0.0, 0.0, math.inf, 0.0]), 'start_positions must be finite'),
    (dict(duration=-1.0), r'duration must be > 0 s \(0 means the parameter, 2 s\), got -1'),
    (dict(max_acceleration=-0.5), r'max_acceleration must be > 0 m/s\^2 .*got -0.5'),
    (dict(time_step=-0.01), 'time_step must be > 0 s .*got -0.01'),
    (dict(start_positions=[0.0, 1.0]), r'start_positions has 2 values but the arm has 4 joints \(joint_1, '),
])
def test_bad_fields_are_invalid_requests(params, fields, pattern):
    with pytest.raises(errors.InvalidRequest, match=pattern):
        conv.resolve_request(make_request(**fields), configured(params))


def test_start_outside_the_limits_is_an_invalid_start_state(params):
    limited = dict(params, **{'joint_limits.joint_2.has_position_limits': True,
                              'joint_limits.joint_2.min_position': -3.0, 'joint_limits.joint_2.max_position': 3.0})
    with pytest.raises(errors.InvalidStartState, match='joint_2 = 3e.09 is outside its limits'):
        conv.resolve_request(make_request(start_positions=[0.0, 3e9, 0.0, 0.0]), configured(limited))


def test_joint_states_matched_by_name_extras_ignored(params):
    state = _joint_state(['gripper', 'joint_4', 'joint_2', 'joint_1', 'joint_3'], [9.0, 0.4, 0.2, 0.1, 0.3])
    resolved = conv.resolve_request(make_request(), configured(params), state)
    assert resolved.start_source == 'joint_states'
    assert resolved.problem.start_positions.tolist() == [0.1, 0.2, 0.3, 0.4]


def test_request_start_wins_over_joint_states(params):
    state = _joint_state(['joint_1', 'joint_2', 'joint_3', 'joint_4'], [0.1, 0.2, 0.3, 0.4])
    resolved = conv.resolve_request(make_request(start_positions=params['start_positions']), configured(params), state)
    assert resolved.start_source == 'request'
    assert resolved.problem.start_positions.tolist() == params['start_positions']


def test_joint_states_missing_a_joint(params):
    state = _joint_state(['joint_1', 'joint_2', 'wrist'], [0.1, 0.2, 0.3])
    with pytest.raises(errors.InvalidStartState, match=r'lacks joint_3, joint_4 \(it names joint_1, joint_2, wrist'):
        conv.resolve_request(make_request(), configured(params), state)


def test_joint_states_with_unequal_names_and_positions(params):
    state = _joint_state(['joint_1', 'joint_2', 'joint_3', 'joint_4'], [0.1, 0.2])
    with pytest.raises(errors.InvalidStartState, match='4 names but 2 positions'):
        conv.resolve_request(make_request(), configured(params), state)


def test_zero_goal_means_the_goal_parameter(params):
    assert conv.resolve_request(make_request(goal=(0.0, 0.0, 0.0)), configured(params)).problem.goal.tolist() == params['goal']
    assert conv.resolve_request(make_request(goal=(0.0, 0.0, 0.1)), configured(params)).problem.goal.tolist() == [0, 0, 0.1]


# ------------------------------------------------------------ messages


def test_joint_trajectory_carries_the_plan_exactly(plan, params):
    traj = conv.joint_trajectory(plan, plan.problem.start_positions)
    assert (traj.header.stamp.sec, traj.header.stamp.nanosec) == (0, 0)
    assert traj.header.frame_id == 'base_link'
    assert list(traj.joint_names) == params['robot.joint_names']
    assert len(traj.points) == len(plan.time)
    for k, point in enumerate(traj.points):
        assert list(point.positions) == plan.positions[k].tolist()
        assert list(point.velocities) == plan.velocities[k].tolist()
        assert list(point.accelerations) == plan.accelerations[k].tolist()
        assert list(point.effort) == plan.joint_efforts[k].tolist()
    ns = times_ns(traj)
    assert ns[0] == 0 and np.all(np.diff(ns) > 0)
    assert np.max(np.abs(ns * 1e-9 - plan.time)) < 1e-12


def test_efforts_are_the_plans_rnea_and_can_be_left_out(plan, params):
    """A JointTrajectoryController without an effort interface rejects points with efforts."""
    from base_reaction_planner.core.model.newton_euler import inverse_dynamics

    traj = conv.joint_trajectory(plan, plan.problem.start_positions)
    efforts = np.array([list(p.effort) for p in traj.points])
    expected = inverse_dynamics(plan.problem.chain, plan.positions, plan.velocities, plan.accelerations).joint_efforts
    np.testing.assert_allclose(efforts, expected, rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(efforts)) > 1.0  # the report's example needs tens of N m: not a vacuous check
    bare = conv.joint_trajectory(plan, plan.problem.start_positions, efforts=False)
    assert all(len(p.effort) == 0 for p in bare.points)
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    for setting in (True, False):
        resolved = conv.resolve_request(make_request(), configured(dict(params, trajectory_efforts=setting)))
        assert resolved.trajectory_efforts is setting
        response = conv.fill_response(PlanPointToPoint.Response(), resolved, PlanResult(plan, plan, '', 0.1))
        assert [len(p.effort) for p in response.trajectory.points] == [4 if setting else 0] * len(plan.time)


def test_first_point_is_the_start_state(plan):
    start = plan.problem.start_positions
    noisy = dataclasses.replace(plan, positions=plan.positions + np.r_[[[0.0, 3e-16, -2e-13, 0.0]],
                                                                      np.zeros((len(plan.time) - 1, 4))])
    traj = conv.joint_trajectory(noisy, start)
    assert list(traj.points[0].positions) == start.tolist()
    assert conv.executability(noisy, start) == (True, [])
    far = dataclasses.replace(plan, positions=plan.positions + 1e-6)
    assert list(conv.joint_trajectory(far, start).points[0].positions) == far.positions[0].tolist()
    ok, reasons = conv.executability(far, start)
    assert not ok and 'first point differs from the start state by 1e-06' in reasons[0]


def test_times_that_do_not_increase_are_refused(plan):
    bad = dataclasses.replace(plan, time=np.r_[plan.time[:3], plan.time[2] + 1e-10, plan.time[4:]])
    with pytest.raises(ValueError, match='strictly increasing at sample 3'):
        conv.joint_trajectory(bad)


def test_executability_at_rest_means_float_epsilon(plan):
    assert conv.FLOAT_EPSILON == pytest.approx(1.1920929e-07)
    assert conv.executability(plan) == (True, [])
    for value, ok in ((1e-8, True), (conv.FLOAT_EPSILON, True), (2e-7, False), (-3e-4, False)):
        qd = plan.velocities.copy()
        qd[-1, 2] = value
        verdict, reasons = conv.executability(dataclasses.replace(plan, velocities=qd))
        assert verdict is ok, (value, reasons)
        if not ok:
            assert 'last point is not at rest: velocity of joint_3' in reasons[0]
            assert f'{value:.6g}' in reasons[0]
    qd = plan.velocities.copy()
    qd[0, 0] = 0.5
    verdict, reasons = conv.executability(dataclasses.replace(plan, velocities=qd))
    assert not verdict and 'first point is not at rest: velocity of joint_1 is 0.5' in reasons[0]


def test_the_core_verdict_counts(plan):
    note = 'not executable: the redundant joint velocity jumps at 3 instants'
    verdict, reasons = conv.executability(dataclasses.replace(plan, executable=False, notes=(note,)))
    assert not verdict and reasons == [note]


def test_base_wrenches_one_per_point(plan):
    wrenches = conv.base_wrenches(plan)
    traj = conv.joint_trajectory(plan)
    assert len(wrenches) == len(traj.points)
    np.testing.assert_array_equal(stamps_ns(wrenches), times_ns(traj))
    for w, f, n in zip(wrenches, plan.base_force, plan.base_moment):
        assert w.header.frame_id == 'base_link'
        assert [w.wrench.force.x, w.wrench.force.y, w.wrench.force.z] == f.tolist()
        assert [w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z] == n.tolist()
    start = 1_800_000_000_000_000_001
    later = conv.base_wrenches(plan, start)
    np.testing.assert_array_equal(stamps_ns(later) - start, times_ns(traj))
    again = conv.restamp(wrenches, start)
    np.testing.assert_array_equal(stamps_ns(again), stamps_ns(later))
    assert [w.wrench for w in again] == [w.wrench for w in wrenches]


def test_fill_response(srv, plan, params):
    resolved = conv.resolve_request(make_request(method='fixed', cost='force'), configured(params))
    res = conv.fill_response(srv.Response(), resolved, PlanResult(plan, plan, '', 0.25))
    assert res.success and res.error_code == srv.Response.SUCCESS and res.executable
    assert res.peak_force == plan.summary.peak_force and res.rms_moment == plan.summary.rms_moment
    assert res.cost_integral == res.baseline_cost_integral == plan.summary.cost_integral
    assert res.planning_time == 0.25
    assert res.message.startswith('method fixed, cost force, start from parameter: 201 points over 2 s')
    assert res.message.endswith('executable')
    res = conv.fill_response(srv.Response(), resolved, PlanResult(plan, None, 'fixed hits joint_2 limit', 0.25))
    assert math.isnan(res.baseline_peak_force) and math.isnan(res.baseline_cost_integral)
    assert 'baseline (fixed) failed: fixed hits joint_2 limit' in res.message
    moving = plan.velocities.copy()
    moving[-1, 1] = 1e-3
    res = conv.fill_response(srv.Response(), resolved, PlanResult(dataclasses.replace(plan, velocities=moving), plan, '', 0.1))
    assert res.success and not res.executable
    assert 'NOT EXECUTABLE: the last point is not at rest: velocity of joint_2 is 0.001' in res.message


# ------------------------------------------------- defaults that differ


def test_empty_request_takes_each_default_from_its_own_parameter(params):
    """duration, max_acceleration and time_step default to 2, 2 and 0.1: give them values that differ."""
    distinct = dict(params, duration=3.25, max_acceleration=1.75, time_step=0.125, cost='moment', method='pinv')
    resolved = conv.resolve_request(make_request(), configured(distinct))
    p = resolved.problem
    assert (p.duration, p.max_acceleration, p.settings.time_step) == (3.25, 1.75, 0.125)
    assert (resolved.method, resolved.cost) == ('pinv', 'moment')
    one = conv.resolve_request(make_request(duration=2.5), configured(distinct)).problem
    assert (one.duration, one.max_acceleration, one.settings.time_step) == (2.5, 1.75, 0.125)
    one = conv.resolve_request(make_request(max_acceleration=4.5), configured(distinct)).problem
    assert (one.duration, one.max_acceleration, one.settings.time_step) == (3.25, 4.5, 0.125)
    one = conv.resolve_request(make_request(time_step=0.2), configured(distinct)).problem
    assert (one.duration, one.max_acceleration, one.settings.time_step) == (3.25, 1.75, 0.2)


def test_fill_response_takes_the_baseline_figures_from_the_baseline(srv, problem, params):
    plan = planner.plan(problem, 'pinv', 'force')
    baseline = planner.plan(problem, 'fixed', 'force')
    assert plan.summary.peak_force != baseline.summary.peak_force
    resolved = conv.resolve_request(make_request(method='pinv', cost='force'), configured(params))
    res = conv.fill_response(srv.Response(), resolved, PlanResult(plan, baseline, '', 0.5))
    assert (res.peak_force, res.peak_moment, res.cost_integral) == (
        plan.summary.peak_force, plan.summary.peak_moment, plan.summary.cost_integral)
    assert (res.baseline_peak_force, res.baseline_peak_moment, res.baseline_cost_integral) == (
        baseline.summary.peak_force, baseline.summary.peak_moment, baseline.summary.cost_integral)
    assert f'baseline (fixed): peak |F0| {baseline.summary.peak_force:.6g} N' in res.message
    assert f'peak |F0| {plan.summary.peak_force:.6g} N' in res.message


def test_time_from_start_on_a_grid_that_does_not_end_at_a_round_number(problem):
    odd = dataclasses.replace(problem, duration=2.3456789, max_acceleration=2.0)
    plan = planner.plan(odd, 'fixed', 'force')
    traj = conv.joint_trajectory(plan, odd.start_positions)
    ns = times_ns(traj)
    assert ns[-1] == 2_345_678_900 and ns[-2] == 2_340_000_000
    assert np.all(np.diff(ns[:-1]) == 10_000_000)
    assert len(traj.points) == 236
    stamps = stamps_ns(conv.base_wrenches(plan))
    np.testing.assert_array_equal(stamps, ns)


def test_joint_states_with_a_nan_position_is_an_invalid_start_state(params):
    state = _joint_state(['joint_1', 'joint_2', 'joint_3', 'joint_4'], [0.1, math.nan, 0.3, 0.4])
    with pytest.raises(errors.InvalidStartState, match='non-finite'):
        conv.resolve_request(make_request(), configured(params), state)


# ------------------------------------------------------------ task pose


@pytest.fixture(scope='module')
def arm_params():
    root = PARAMS_FILE.parent.parent / 'config'
    return parameters.read_params_file(root / 'space_arm_7dof.yaml',
                                   overrides={'robot_description': (root / 'space_arm_7dof.urdf').read_text()})


def _quaternion(x, y, z, w):
    from geometry_msgs.msg import Quaternion

    return Quaternion(x=float(x), y=float(y), z=float(z), w=float(w))


def test_a_pose_request_becomes_a_pose_problem(arm_params):
    q = np.array([0.1, -0.2, 0.3, 0.927])  # norm 0.99966: within the tolerance, normalised
    resolved = conv.resolve_request(make_request(task='pose', goal_orientation=_quaternion(*q),
                                                 max_angular_acceleration=0.7), configured(arm_params))
    problem = resolved.problem
    assert problem.task == 'pose' and problem.max_angular_acceleration == 0.7
    np.testing.assert_allclose(problem.goal_orientation, q / np.linalg.norm(q), rtol=0, atol=1e-15)
    held = conv.resolve_request(make_request(task='pose', goal_orientation=_quaternion(0, 0, 0, 0)), configured(arm_params))
    assert held.problem.goal_orientation is None  # all zeros: hold the start orientation
    assert held.problem.max_angular_acceleration == arm_params['max_angular_acceleration']  # 0: the parameter
    # the message default (identity) is an orientation like any other
    identity = conv.resolve_request(make_request(task='pose'), configured(arm_params))
    np.testing.assert_array_equal(identity.problem.goal_orientation, [0.0, 0.0, 0.0, 1.0])


def test_the_task_parameter_applies_when_the_request_gives_none(arm_params):
    as_pose = dict(arm_params, task='pose')
    assert conv.resolve_request(make_request(goal_orientation=_quaternion(0, 0, 0, 0)), configured(as_pose)).problem.task == 'pose'
    assert conv.resolve_request(make_request(), configured(arm_params)).problem.task == 'position'


@pytest.mark.parametrize('fields, match', [
    (dict(task='orientation'), "unknown task 'orientation'"),
    (dict(task='position', goal_orientation=(0.0, 0.0, 1.0, 0.0)), "task is 'position'"),
    (dict(task='pose', goal_orientation=(0.0, 0.0, 0.5, 0.5)), 'not a unit quaternion'),
    (dict(task='pose', goal_orientation=(math.nan, 0.0, 0.0, 1.0)), 'goal_orientation must be finite'),
    (dict(task='pose', max_angular_acceleration=-1.0), 'max_angular_acceleration must be > 0'),
])
def test_bad_pose_fields_are_invalid_requests(arm_params, srv, fields, match):
    if 'goal_orientation' in fields:
        fields['goal_orientation'] = _quaternion(*fields['goal_orientation'])
    with pytest.raises(errors.InvalidRequest, match=match) as err:
        conv.resolve_request(make_request(**fields), configured(arm_params))
    assert conv.error_code(err.value, srv.Response) == srv.Response.INVALID_REQUEST


def test_a_position_request_may_carry_the_default_orientation(arm_params):
    for q in ((0, 0, 0, 0), (0, 0, 0, 1)):
        resolved = conv.resolve_request(make_request(task='position', goal_orientation=_quaternion(*q)), configured(arm_params))
        assert resolved.problem.goal_orientation is None


def test_pose_on_the_four_joint_arm_is_an_invalid_request(params, srv):
    with pytest.raises(errors.InvalidRequest, match='at least 6 joints') as err:
        conv.resolve_request(make_request(task='pose'), configured(params))
    assert conv.error_code(err.value, srv.Response) == srv.Response.INVALID_REQUEST


def test_a_pose_response_says_what_the_tool_did(arm_params, srv):
    turn = conv.resolve_request(make_request(task='pose', method='fixed', cost='force',
                                             goal_orientation=_quaternion(0.0, 0.0, 0.0, 0.0)), configured(arm_params))
    plan = planner.plan(turn.problem, 'fixed', 'force')
    response = conv.fill_response(srv.Response(), turn, PlanResult(plan, plan, '', 0.1))
    assert 'task pose: the tool holds its start orientation' in response.message
    assert 'largest orientation error' in response.message


def test_the_momentum_cost_is_a_request_cost(params):
    resolved = conv.resolve_request(make_request(cost='momentum', method='fixed'), configured(params))
    assert (resolved.method, resolved.cost) == ('fixed', 'momentum')
