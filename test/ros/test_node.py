"""End-to-end tests of the planner node over real rclpy and Fast DDS on loopback.

The node runs in-process (its own Context / DDS participant, a
MultiThreadedExecutor in a background thread, see helpers/ros_rig.py); the test
is the client in a second Context. One test also runs the ``planner_node``
console script as a child process and stops it with SIGINT.

What is checked: the service's trajectory and wrenches
equal the core's plan for the same inputs to 1e-12; the JointTrajectory
follows the JointTrajectoryController's rules; the ``base_wrench`` topic
delivers the samples (burst, and paced in realtime with a new plan stopping
the old playback); every kind of bad request gets its error code and a
message with the numbers, and good requests succeed after them; concurrent
requests from several clients are all answered correctly.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from helpers.ros_rig import (
    PARAMS_FILE,
    TIMEOUT,
    assert_response_matches_plan,
    call,
    call_fresh,
    compile_kernels,
    core_plan,
    make_request,
    stamps_ns,
    times_ns,
    unique_namespace,
    wait_for,
    wrench_arrays,
)

FLOAT_EPS = float(np.finfo(np.float32).eps)


SHARED_OVERRIDES = {
    'wrench_publish_mode': 'burst',
    # the report arm has no joint limits; joint_4 gets wide ones (never reached) so a start can lie outside them
    'joint_limits.joint_4.has_position_limits': True,
    'joint_limits.joint_4.min_position': -6.5,
    'joint_limits.joint_4.max_position': 6.5,
}


@pytest.fixture(scope='module')
def params():
    """The parameters of the shared planner: the params file, burst publishing, joint_4's position limits."""
    from base_reaction_planner import parameters

    return dict(parameters.read_params_file(PARAMS_FILE), **SHARED_OVERRIDES)


@pytest.fixture(scope='module')
def planner(rig):
    """A planner node loaded from config/nasa_4dof.yaml, publishing in burst mode, joint_4's limits set."""
    return rig.start_planner(dict(SHARED_OVERRIDES))


def _subscribe(rig, planner, depth=1000):
    """Collect (arrival monotonic time, WrenchStamped) from the planner's base_wrench topic."""
    from geometry_msgs.msg import WrenchStamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    received = []
    lock = threading.Lock()

    def on_message(msg):
        with lock:
            received.append((time.monotonic(), msg))

    sub = rig.client_node.create_subscription(
        WrenchStamped, planner.name('base_wrench'), on_message,
        QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE))
    # Both ends must know each other: a reliable sample sent before the reader has matched
    # the writer is only delivered on a later heartbeat (a stall that looks like bad pacing).
    wait_for(lambda: planner.node.count_subscribers(planner.name('base_wrench')) >= 1
             and rig.client_node.count_publishers(planner.name('base_wrench')) >= 1,
             what='base_wrench publisher and subscription to match')

    def snapshot():
        with lock:
            return list(received)

    return sub, snapshot


def check_controller_rules(response, start, joint_names, base_frame, duration):
    """The JointTrajectoryController's acceptance rules, and this project's (rest to rest)."""
    traj = response.trajectory
    assert traj.header.stamp.sec == 0 and traj.header.stamp.nanosec == 0, 'stamp must be zero'
    assert traj.header.frame_id == base_frame
    assert list(traj.joint_names) == list(joint_names)
    m = len(joint_names)
    assert len(traj.points) >= 2
    ns = [p.time_from_start.sec * 10**9 + p.time_from_start.nanosec for p in traj.points]
    assert ns[0] == 0
    assert all(b > a for a, b in zip(ns, ns[1:])), 'time_from_start must increase strictly'
    assert ns[-1] == round(duration * 1e9)
    for p in traj.points:
        assert len(p.positions) == len(p.velocities) == len(p.accelerations) == len(p.effort) == m
        assert all(math.isfinite(v) for v in (*p.positions, *p.velocities, *p.accelerations, *p.effort))
    assert list(traj.points[0].positions) == [float(v) for v in start], 'first point = start state'
    for end in (traj.points[0], traj.points[-1]):
        assert max(abs(v) for v in end.velocities) <= FLOAT_EPS, 'at rest at both ends'
    assert len(response.base_wrench) == len(traj.points)
    for w, p in zip(response.base_wrench, traj.points):
        assert w.header.frame_id == base_frame
        assert (w.header.stamp.sec, w.header.stamp.nanosec) == (p.time_from_start.sec, p.time_from_start.nanosec)


# ------------------------------------------------------------------ names


def test_service_and_topics_are_relative_names(rig, planner):
    ns = planner.namespace
    assert planner.node.resolve_service_name('plan_point_to_point') == f'{ns}/plan_point_to_point'
    services = dict(rig.client_node.get_service_names_and_types())
    assert services[f'{ns}/plan_point_to_point'] == ['base_reaction_planner_interfaces/srv/PlanPointToPoint']

    def topics():
        found = dict(rig.client_node.get_topic_names_and_types())
        return found if {f'{ns}/base_wrench', f'{ns}/joint_states'} <= set(found) else None

    found = wait_for(topics, what='the planner topics')
    assert found[f'{ns}/base_wrench'] == ['geometry_msgs/msg/WrenchStamped']
    assert found[f'{ns}/joint_states'] == ['sensor_msgs/msg/JointState']


# ------------------------------------------------------- equal to the core


def test_empty_request_uses_the_parameters_and_equals_the_core(planner, params):
    """All fields zero / empty: the file's defaults (method, cost, start, goal, T, a, dt)."""
    sent = time.perf_counter()
    response = planner.call()
    elapsed = time.perf_counter() - sent
    assert response.success, response.message
    plan, baseline = core_plan(params)
    assert_response_matches_plan(response, plan, baseline)
    assert response.error_code == 1
    assert f"method {params['method']}, cost {params['cost']}, start from parameter" in response.message
    assert 0.0 < response.planning_time < elapsed  # the main plan's time, inside the call's


@pytest.mark.parametrize('method, cost, fields', [
    ('fixed', 'moment', dict(start_positions=[0.05, 0.4, -1.0, 2.0], goal=(1.3, -0.4, 0.3), duration=2.5,
                             max_acceleration=1.5)),
    ('local', 'force', dict(goal=(1.25, -0.45, 0.25), duration=1.8, max_acceleration=3.0, time_step=0.2)),
    ('global', 'moment', dict(goal=(1.3, -0.4, 0.3))),
])
def test_explicit_request_equals_the_core(planner, params, method, cost, fields):
    response = planner.call(method=method, cost=cost, **fields)
    plan, baseline = core_plan(
        params, start=fields.get('start_positions'), goal=fields.get('goal'), duration=fields.get('duration'),
        max_acceleration=fields.get('max_acceleration'), time_step=fields.get('time_step'), method=method,
        cost=cost)
    assert_response_matches_plan(response, plan, baseline)
    if method == 'fixed':
        assert response.baseline_cost_integral == response.cost_integral


# ----------------------------------------------------- trajectory rules


@pytest.mark.parametrize('method', ['fixed', 'local', 'global'])
def test_trajectory_follows_the_controller_rules(planner, params, method):
    from base_reaction_planner import parameters

    response = planner.call(method=method, cost='force')
    assert response.success and response.executable, response.message
    check_controller_rules(response, params['start_positions'], params['robot.joint_names'],
                           parameters.build_chain(params).base_frame, params['duration'])
    assert 'executable' in response.message


def test_report_method_answers_but_not_executable(planner, params):
    """`report` has velocity jumps (and starts moving): answered, executable false, reason given."""
    response = planner.call(method='report', cost='force', time_step=1.0)
    assert response.success and response.error_code == 1, response.message
    assert response.executable is False
    assert 'NOT EXECUTABLE' in response.message
    assert 'jumps' in response.message
    assert 'first point is not at rest' in response.message
    traj = response.trajectory
    ns = [p.time_from_start.sec * 10**9 + p.time_from_start.nanosec for p in traj.points]
    assert all(b > a for a, b in zip(ns, ns[1:]))
    assert list(traj.points[0].positions) == params['start_positions']
    assert len(response.base_wrench) == len(traj.points)


# ------------------------------------------------------------ the topic


def test_burst_topic_delivers_every_sample(rig, planner):
    sub, received = _subscribe(rig, planner)
    try:
        before = planner.node.get_clock().now().nanoseconds * 1e-9
        response = planner.call(method='fixed', cost='force')
        assert response.success, response.message
        n = len(response.base_wrench)
        got = wait_for(lambda: (lambda r: r if len(r) >= n else None)(received()), what=f'{n} wrench samples')
        time.sleep(0.1)
        assert len(received()) == n, 'exactly one message per sample'
        msgs = [m for _, m in got]
        _, force, torque = wrench_arrays(msgs)
        _, want_force, want_torque = wrench_arrays(response.base_wrench)
        np.testing.assert_array_equal(force, want_force)
        np.testing.assert_array_equal(torque, want_torque)
        stamps = stamps_ns(msgs)
        np.testing.assert_array_equal(stamps - stamps[0], times_ns(response.trajectory))
        assert before <= stamps[0] * 1e-9 <= before + TIMEOUT, 'stamps = plan time + time_from_start'
        assert {m.header.frame_id for m in msgs} == {'base_link'}
    finally:
        rig.client_node.destroy_subscription(sub)


def test_realtime_playback_is_paced_and_a_new_plan_stops_the_old(rig):
    planner = rig.start_planner()  # the file's wrench_publish_mode: realtime
    assert planner.node.get_parameter('wrench_publish_mode').value == 'realtime'
    sub, received = _subscribe(rig, planner)
    try:
        # One full playback of a 1 s plan.
        sent = time.monotonic()
        a = planner.call(method='fixed', cost='force', duration=1.0, max_acceleration=10.0)
        assert a.success, a.message
        n = len(a.base_wrench)
        got = wait_for(lambda: (lambda r: r if len(r) >= n else None)(received()), timeout=10,
                       what='the realtime playback')
        arrival = np.array([t for t, _ in got])
        _, force, _ = wrench_arrays([m for _, m in got])
        stamps = stamps_ns([m for _, m in got])
        np.testing.assert_array_equal(stamps - stamps[0], times_ns(a.trajectory))
        np.testing.assert_array_equal(force, wrench_arrays(a.base_wrench)[1])
        t = times_ns(a.trajectory) * 1e-9
        # Paced: no sample before its time (playback starts after the request was sent), and
        # arrival - time_from_start about constant (a burst would spread it over the whole 1 s).
        offset = arrival - sent - t
        assert offset.min() >= -0.01, f'sample {int(offset.argmin())} came {-offset.min():.3f} s early'
        assert offset.max() - offset.min() < 0.25, (offset.min(), offset.max())
        span = arrival[-1] - arrival[0]
        assert 0.9 <= span <= 2.5, f'playback of a 1 s plan took {span:.3f} s'
        wait_for(lambda: not planner.node.playback_active(), timeout=2, what='playback end')

        # A 2 s plan, replaced after ~0.5 s of playback by a 1 s plan.
        count = len(received())
        b = planner.call(method='fixed', cost='force')
        assert b.success, b.message
        time.sleep(0.5)
        c = planner.call(method='fixed', cost='force', duration=1.0, max_acceleration=10.0,
                         goal=(1.3, -0.3, 0.3))
        assert c.success, c.message
        # The samples are told apart by their force; both plans start and end at rest with q̈ = 0, where the
        # force is exactly zero in either: those samples are left out.
        rest = (0.0, 0.0, 0.0)
        c_moving = np.array([tuple(f) != rest for f in wrench_arrays(c.base_wrench)[1]])
        nc = int(c_moving.sum())
        b_forces = {tuple(f) for f in wrench_arrays(b.base_wrench)[1]} - {rest}
        c_forces = {tuple(f) for f in wrench_arrays(c.base_wrench)[1]} - {rest}
        assert not (b_forces & c_forces)

        def c_complete():
            msgs = received()[count:]
            got_c = [(t, m) for t, m in msgs if (m.wrench.force.x, m.wrench.force.y, m.wrench.force.z) in c_forces]
            return msgs if len(got_c) >= nc else None

        msgs = wait_for(c_complete, timeout=10, what='the second playback')
        time.sleep(0.3)
        msgs = [(t, m) for t, m in received()[count:] if (m.wrench.force.x, m.wrench.force.y, m.wrench.force.z) != rest]
        kinds = ['b' if (m.wrench.force.x, m.wrench.force.y, m.wrench.force.z) in b_forces else 'c'
                 for _, m in msgs]
        b_stamps = stamps_ns([m for (_, m), k in zip(msgs, kinds) if k == 'b'])
        assert 0 < len(b_stamps) < len(b.base_wrench), 'the first playback was cut short'
        assert kinds.count('c') == nc
        c_stamps = stamps_ns([m for (_, m), k in zip(msgs, kinds) if k == 'c'])
        c_times = times_ns(c.trajectory)[c_moving]
        np.testing.assert_array_equal(c_stamps - c_stamps[0], c_times - c_times[0])
        # The old playback stopped when the new plan started: no old sample is stamped after it.
        assert b_stamps.max() <= c_stamps[0], 'a sample of the old plan after the new one started'
        # ... and at about 0.5 s of its 2 s (plus the second plan's planning time).
        assert 0.3 <= (b_stamps.max() - b_stamps[0]) * 1e-9 <= 1.9
    finally:
        rig.client_node.destroy_subscription(sub)
        planner.close()


# -------------------------------------------------------- joint_states


def test_start_from_joint_states_matched_by_name(rig, params, srv):
    from sensor_msgs.msg import JointState

    planner = rig.start_planner({'wrench_publish_mode': 'burst'})
    publisher = rig.client_node.create_publisher(JointState, planner.name('joint_states'), 10)
    try:
        # Before any joint_states: the parameter.
        first = planner.call(method='fixed', cost='force')
        assert first.success and 'start from parameter' in first.message, first.message
        assert list(first.trajectory.points[0].positions) == params['start_positions']

        def send(names, positions, until):
            msg = JointState(name=list(names), position=[float(v) for v in positions])

            def delivered():
                publisher.publish(msg)
                latest = planner.node.latest_joint_state()
                return latest is not None and until(latest)

            wait_for(delivered, interval=0.05, what='joint_states to reach the node')

        q = [0.05, 0.4, -1.0, 2.0]
        order = ['joint_3', 'gripper', 'joint_1', 'joint_4', 'joint_2']
        values = {'joint_1': q[0], 'joint_2': q[1], 'joint_3': q[2], 'joint_4': q[3], 'gripper': 0.7}
        send(order, [values[n] for n in order], lambda m: list(m.name) == order)
        response = planner.call(method='fixed', cost='force')
        assert 'start from joint_states' in response.message, response.message
        assert list(response.trajectory.points[0].positions) == q
        assert_response_matches_plan(response, *core_plan(params, start=q, method='fixed', cost='force'))

        # An explicit start wins over joint_states.
        explicit = planner.call(method='fixed', cost='force', start_positions=params['start_positions'])
        assert explicit.success and 'start from request' in explicit.message
        assert list(explicit.trajectory.points[0].positions) == params['start_positions']

        # A joint_states without joint_4: invalid start state, names listed.
        send(['joint_1', 'joint_2', 'joint_3', 'elbow'], q, lambda m: 'elbow' in m.name)
        bad = planner.call(method='fixed', cost='force')
        assert not bad.success and bad.error_code == srv.Response.INVALID_START_STATE
        assert 'lacks joint_4' in bad.message and 'elbow' in bad.message, bad.message

        # Names and positions of different counts.
        send(['joint_1', 'joint_2', 'joint_3', 'joint_4'], q[:3], lambda m: len(m.position) == 3)
        bad = planner.call(method='fixed', cost='force')
        assert bad.error_code == srv.Response.INVALID_START_STATE
        assert '4 names but 3 positions' in bad.message, bad.message

        # A good message again: served.
        send(['joint_1', 'joint_2', 'joint_3', 'joint_4'], q, lambda m: len(m.position) == 4)
        assert planner.call(method='fixed', cost='force').success
    finally:
        rig.client_node.destroy_publisher(publisher)
        planner.close()


# ----------------------------------------------------------- bad input


def _through_the_shoulder(params):
    """A goal whose straight line from FK(start) passes through the shoulder (arm folded: J_n singular)."""
    from base_reaction_planner import parameters
    from base_reaction_planner.core.model.kinematics import forward_kinematics

    chain = parameters.build_chain(params)
    start = forward_kinematics(chain, np.array(params['start_positions']))
    shoulder = np.array(params['robot.base_xyz'])
    return tuple(2.0 * shoulder - start)


NAN, INF = float('nan'), float('inf')
BAD_REQUESTS = [
    # id, request fields, error constant, words the message must contain
    ('nan_duration', dict(duration=NAN), 'INVALID_REQUEST', ['duration', 'finite', 'nan']),
    ('inf_max_acceleration', dict(max_acceleration=INF), 'INVALID_REQUEST', ['max_acceleration', 'inf']),
    ('nan_time_step', dict(time_step=NAN), 'INVALID_REQUEST', ['time_step', 'nan']),
    ('inf_goal', dict(goal=(INF, 0.0, 0.2)), 'INVALID_REQUEST', ['goal', 'inf']),
    ('nan_goal', dict(goal=(1.2, NAN, 0.2)), 'INVALID_REQUEST', ['goal', 'nan']),
    ('nan_start', dict(start_positions=[0.0, NAN, -1.1, 2.16]), 'INVALID_REQUEST', ['start_positions', 'nan']),
    ('negative_duration', dict(duration=-1.0), 'INVALID_REQUEST', ['duration', '-1', '> 0 s']),
    ('negative_max_acceleration', dict(max_acceleration=-2.0), 'INVALID_REQUEST', ['max_acceleration', '-2']),
    ('negative_time_step', dict(time_step=-0.1), 'INVALID_REQUEST', ['time_step', '-0.1']),
    ('three_start_positions', dict(start_positions=[0.0, 0.37, -1.1]), 'INVALID_REQUEST',
     ['3 values', '4 joints', 'joint_1, joint_2, joint_3, joint_4']),
    ('five_start_positions', dict(start_positions=[0.0] * 5), 'INVALID_REQUEST', ['5 values', '4 joints']),
    ('start_outside_limits', dict(start_positions=[0.0, 0.37183426, -1.10714872, 2e9]), 'INVALID_START_STATE',
     ['joint_4', '2e+09', 'limits']),
    ('unknown_cost', dict(cost='torque'), 'INVALID_REQUEST', ['torque', 'force, moment, combined']),
    ('unknown_method', dict(method='bogus'), 'INVALID_REQUEST', ['bogus']),
    ('goal_out_of_reach', dict(goal=(5.0, 0.0, 0.0), max_acceleration=100.0, method='fixed'), 'GOAL_UNREACHABLE',
     ['goal (5, 0, 0) m is out of reach', '4.5 m from the first joint', '2.5 m beyond', 'reach of 2 m']),
    # answered INFEASIBLE_TIMING before; the reach check comes first
    ('goal_out_of_reach_default_acceleration', dict(goal=(5.0, 0.0, 0.0)), 'GOAL_UNREACHABLE',
     ['2.5 m beyond']),
    ('line_leaves_the_workspace', dict(goal=(1.62, 0.98, 0.5), max_acceleration=10.0, method='fixed'),
     'GOAL_UNREACHABLE', ['inverse kinematics']),
    # precedence: each of these fails two checks and reports the earlier
    ('nan_duration_and_start_outside_limits', dict(duration=NAN, start_positions=[0.0, 0.37183426, -1.10714872, 2e9]),
     'INVALID_REQUEST', ['duration']),
    ('start_outside_limits_and_goal_out_of_reach', dict(start_positions=[0.0, 0.37183426, -1.10714872, 2e9],
                                                        goal=(5.0, 0.0, 0.0)), 'INVALID_START_STATE', ['joint_4']),
    ('goal_out_of_reach_and_acceleration_too_low', dict(goal=(5.0, 0.0, 0.0), max_acceleration=0.01),
     'GOAL_UNREACHABLE', ['out of reach']),
    ('acceleration_too_low_and_singular_line', dict(goal='shoulder', max_acceleration=0.05, method='fixed'),
     'INFEASIBLE_TIMING', ['smallest feasible']),
    ('max_acceleration_too_low', dict(max_acceleration=0.1), 'INFEASIBLE_TIMING',
     ['0.1 m/s^2', '1.08628 m', '2 s', '1.54991']),
    ('duration_too_short', dict(duration=0.5), 'INFEASIBLE_TIMING', ['0.5 s', 'smallest feasible']),
    ('path_through_singularity', dict(goal='shoulder', max_acceleration=10.0, method='fixed'), 'SINGULAR_PATH',
     ['singular', 'condition number', 't = 1']),
    ('path_through_singularity_default_method', dict(goal='shoulder', max_acceleration=10.0), 'SINGULAR_PATH',
     ['condition number']),
]


@pytest.mark.parametrize('fields, constant, words', [c[1:] for c in BAD_REQUESTS], ids=[c[0] for c in BAD_REQUESTS])
def test_bad_request_is_answered_with_its_error(planner, params, srv, fields, constant, words):
    from base_reaction_planner.core import planner as core_planner

    fields = dict(fields)
    if fields.get('goal') == 'shoulder':
        fields['goal'] = _through_the_shoulder(params)
    response = planner.call(**fields)
    assert response.success is False
    assert response.error_code == getattr(srv.Response, constant), (response.error_code, response.message)
    for word in words:
        assert word in response.message, (word, response.message)
    if fields.get('method') == 'bogus':
        assert all(m in response.message for m in core_planner.METHODS), response.message
    assert response.executable is False
    assert len(response.trajectory.points) == 0 and len(response.base_wrench) == 0


@pytest.mark.parametrize('method', ['global', 'local', 'report', 'fixed', 'pinv'])
def test_goal_at_the_report_start_point_is_planned_by_every_method(planner, params, method):
    """Goal (1.5, 0.5, 0.5), the report's r_i (once answered INTERNAL_ERROR: SVD did not converge). FK(start) is
    5.9e-9 m from it: a real motion of 6 nm, planned, at rest at both ends, the trajectory equal to the core's."""
    fields = dict(goal=(1.5, 0.5, 0.5), method=method, time_step=1.0 if method == 'report' else 0.0)
    response = planner.call(**fields)
    assert response.success, response.message
    assert response.executable == (method != 'report'), response.message
    plan, baseline = core_plan(params, goal=fields['goal'], method=method, time_step=fields['time_step'] or None)
    assert_response_matches_plan(response, plan, baseline)
    assert response.peak_force < 1e-6
    assert 'is not reached' not in response.message  # the bound is the parameter's, not the request's


@pytest.mark.parametrize('given', [False, True], ids=['default_bound', 'requested_bound'])
def test_an_unreached_acceleration_bound_is_remarked_on_only_when_the_request_gave_it(planner, params, given):
    """A 3 s motion peaks at 1.005 m/s^2 (the grid bounds the cycloid's c); the bound is 2 m/s^2 either way."""
    response = planner.call(method='fixed', cost='force', duration=3.0,
                            max_acceleration=params['max_acceleration'] if given else 0.0)
    assert response.success, response.message
    assert ('max_acceleration 2 m/s^2 is not reached: the cycloid peaks at |s̈| = 1.00494 m/s^2'
            in response.message) is given, response.message
    assert 'bounded' in response.message if given else 'bounded' not in response.message


@pytest.mark.parametrize('method', ['global', 'local', 'report', 'fixed', 'pinv'])
def test_goal_at_the_start_is_the_at_rest_plan_for_every_method(planner, params, method):
    from base_reaction_planner import parameters
    from base_reaction_planner.core.model.kinematics import forward_kinematics

    start = forward_kinematics(parameters.build_chain(params), np.array(params['start_positions']))
    response = planner.call(goal=tuple(start), method=method)
    assert response.success and response.executable, response.message
    assert 'zero-length motion' in response.message
    points = response.trajectory.points
    assert len(points) == 201
    for p in points:
        assert list(p.positions) == params['start_positions']
        assert not any(p.velocities) and not any(p.accelerations)
    assert response.peak_force == 0.0 and response.peak_moment == 0.0 and response.cost_integral == 0.0


def test_joint_limit_violation_is_answered_with_its_error(planner, params, srv):
    old = params['robot.velocity_limits']
    assert all(r.successful for r in planner.set_parameters(robot__velocity_limits=[0.2] * 4))
    try:
        response = planner.call(method='fixed', cost='force')
        assert response.error_code == srv.Response.JOINT_LIMITS, response.message
        assert 'velocity' in response.message and '0.2' in response.message, response.message
    finally:
        assert all(r.successful for r in planner.set_parameters(robot__velocity_limits=old))


def test_exception_inside_planning_is_an_internal_error_and_the_node_keeps_serving(planner, srv, monkeypatch):
    from base_reaction_planner.core import planner as core_planner

    def broken(*args, **kwargs):
        raise RuntimeError('solver exploded at step 42')

    monkeypatch.setattr(core_planner, 'plan', broken)
    response = planner.call(method='fixed')
    assert response.success is False
    assert response.error_code == srv.Response.INTERNAL_ERROR
    assert 'RuntimeError' in response.message and 'step 42' in response.message
    monkeypatch.undo()
    assert planner.call(method='fixed', cost='force').success


def test_good_request_succeeds_after_the_bad_ones(planner, params):
    response = planner.call(method='fixed', cost='combined')
    assert response.success and response.executable, response.message
    assert_response_matches_plan(response, *core_plan(params, method='fixed', cost='combined'))


# ---------------------------------------------------------- concurrency


def test_concurrent_requests_from_several_clients(rig, planner, params, srv):
    """Five clients (own nodes) fire at once; requests are queued and each gets its own answer."""
    cases = [
        dict(method='fixed', cost='force'),
        dict(method='fixed', cost='moment', goal=(1.3, -0.4, 0.3)),
        dict(method='local', cost='force', goal=(1.25, -0.45, 0.25), time_step=0.25),
        dict(method='fixed', cost='force', duration=3.0, goal=(1.1, -0.3, 0.4)),
        dict(method='bogus'),
    ]
    expected = []
    for case in cases:
        if case['method'] == 'bogus':
            expected.append(None)
            continue
        expected.append(core_plan(params, goal=case.get('goal'), duration=case.get('duration'),
                                  time_step=case.get('time_step'), method=case['method'], cost=case['cost']))
    clients = []
    for i in range(len(cases)):
        node = rig.node(f'concurrent_client_{os.getpid()}_{i}')
        client = node.create_client(srv, planner.name('plan_point_to_point'))
        assert client.wait_for_service(timeout_sec=TIMEOUT)
        clients.append(client)

    requests = [make_request(**case) for case in cases]
    results = [None] * len(cases)
    barrier = threading.Barrier(len(cases))

    def fire(i):
        barrier.wait()
        results[i] = call(clients[i], requests[i], timeout=2 * TIMEOUT)

    threads = [threading.Thread(target=fire, args=(i,)) for i in range(len(cases))]
    started = time.monotonic()
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=3 * TIMEOUT)
    elapsed = time.monotonic() - started
    for case, response, want in zip(cases, results, expected):
        assert response is not None, case
        if want is None:
            assert response.error_code == srv.Response.INVALID_REQUEST and 'bogus' in response.message
        else:
            assert_response_matches_plan(response, *want)
            assert f"method {case['method']}, cost {case['cost']}" in response.message
    assert elapsed < 2 * TIMEOUT


# ------------------------------------------------------- console script


def test_console_script_serves_and_stops_cleanly_on_sigint(rig, srv):
    compile_kernels()
    script = Path(sys.executable).with_name('planner_node')
    command = [str(script)] if script.exists() else [sys.executable, '-m', 'base_reaction_planner.ros.node']
    namespace = unique_namespace('brp_proc')
    env = dict(os.environ)
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    child = subprocess.Popen(
        [*command, '--ros-args', '--params-file', str(PARAMS_FILE), '-p', 'wrench_publish_mode:=burst',
         '-r', f'__ns:={namespace}'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    client = rig.client_node.create_client(srv, f'{namespace}/plan_point_to_point')
    try:
        assert client.wait_for_service(timeout_sec=TIMEOUT), 'the child node never offered its service'

        response = call_fresh(client, make_request(method='fixed', cost='force'))
        assert response.success and response.executable, response.message
        assert child.poll() is None
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=20)
        assert child.returncode == 0, err
        assert 'ready: service' in err + out
        assert 'Traceback' not in err, err
    finally:
        rig.client_node.destroy_client(client)
        if child.poll() is None:
            child.kill()
            child.communicate(timeout=10)


def test_the_node_loads_the_compiled_kernels_in_the_background(planner):
    """Started by the node when it starts (core.warm_up); serving does not wait for it."""
    assert planner.node.kernels_loaded(timeout=60.0)
    assert planner.call(method='fixed', cost='force').success
