"""The generated base_reaction_planner_interfaces/srv/PlanPointToPoint type.

Proves that interfaces/ was built and installed into the venv as it is in the
source tree, that the request/response have the documented fields, types,
defaults and error constants, and that the type works over DDS on loopback:
between two rclpy contexts (two DDS participants) in this process, and
between this process and a child process.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from helpers.paths import ROOT

SRV_SOURCE = ROOT / 'interfaces' / 'srv' / 'PlanPointToPoint.srv'
TIMEOUT = 20.0  # s, for discovery and each call

REQUEST_FIELDS = {
    'start_positions': 'sequence<double>',
    'goal': 'geometry_msgs/Point',
    'duration': 'double',
    'max_acceleration': 'double',
    'time_step': 'double',
    'cost': 'string',
    'method': 'string',
    'timing': 'string',
    'max_base_force': 'double',
    'max_base_moment': 'double',
    'task': 'string',
    'goal_orientation': 'geometry_msgs/Quaternion',
    'max_angular_acceleration': 'double',
    'execute': 'boolean',
    'max_base_angular_momentum': 'double',
}

RESPONSE_FIELDS = {
    'success': 'boolean',
    'error_code': 'int32',
    'message': 'string',
    'trajectory': 'trajectory_msgs/JointTrajectory',
    'base_wrench': 'sequence<geometry_msgs/WrenchStamped>',
    'executable': 'boolean',
    'peak_force': 'double',
    'peak_moment': 'double',
    'rms_force': 'double',
    'rms_moment': 'double',
    'cost_integral': 'double',
    'planning_time': 'double',
    'baseline_peak_force': 'double',
    'baseline_peak_moment': 'double',
    'baseline_cost_integral': 'double',
    'duration': 'double',
    'peak_linear_momentum': 'double',
    'peak_angular_momentum': 'double',
    'baseline_peak_linear_momentum': 'double',
    'baseline_peak_angular_momentum': 'double',
    'free_floating': 'boolean',
    'base_attitude_change': 'double',
    'base_attitude_axis': 'geometry_msgs/Vector3',
    'base_position_drift': 'double',
    'tool_line_deviation': 'double',
    'tool_goal_miss': 'double',
    'baseline_base_attitude_change': 'double',
}

ERROR_CODES = (
    'SUCCESS', 'INVALID_REQUEST', 'INVALID_START_STATE', 'GOAL_UNREACHABLE',
    'INFEASIBLE_TIMING', 'SINGULAR_PATH', 'JOINT_LIMITS', 'UNRESOLVED_MOTION', 'INTERNAL_ERROR', 'CANCELLED',
)


def test_import_from_a_new_process():
    code = (
        'import base_reaction_planner_interfaces.srv as m; '
        'from base_reaction_planner_interfaces.srv import PlanPointToPoint; '
        'print(PlanPointToPoint.__name__, m.__name__)'
    )
    out = subprocess.run(
        [sys.executable, '-c', code], capture_output=True, text=True, timeout=60, check=True,
    ).stdout
    assert out.split() == ['PlanPointToPoint', 'base_reaction_planner_interfaces.srv']


def test_request_fields_and_types(srv):
    assert srv.Request.get_fields_and_field_types() == REQUEST_FIELDS


def test_response_fields_and_types(srv):
    assert srv.Response.get_fields_and_field_types() == RESPONSE_FIELDS


def test_fields_added_later_come_last(srv):
    # Newer fields were appended at the end of each part, so older clients' field order holds.
    assert list(srv.Request.get_fields_and_field_types())[-8:] == [
        'timing', 'max_base_force', 'max_base_moment', 'task', 'goal_orientation', 'max_angular_acceleration',
        'execute', 'max_base_angular_momentum']
    fields = list(srv.Response.get_fields_and_field_types())
    assert fields[fields.index('duration') - 1:fields.index('duration') + 2] == [
        'baseline_cost_integral', 'duration', 'peak_linear_momentum']
    assert fields[-1] == 'baseline_base_attitude_change'


def test_request_defaults_mean_use_the_parameters(srv):
    req = srv.Request()
    assert list(req.start_positions) == []
    assert (req.goal.x, req.goal.y, req.goal.z) == (0.0, 0.0, 0.0)
    assert req.duration == req.max_acceleration == req.time_step == 0.0
    assert req.cost == req.method == req.timing == ''
    assert req.max_base_force == req.max_base_moment == 0.0
    assert req.task == '' and req.max_angular_acceleration == 0.0
    assert req.execute is False  # plan only
    # the message's own default is the identity, not zeros: the .srv says so (zeros hold the start orientation)
    o = req.goal_orientation
    assert (o.x, o.y, o.z, o.w) == (0.0, 0.0, 0.0, 1.0)


def test_response_defaults(srv):
    res = srv.Response()
    assert res.success is False and res.executable is False
    assert res.error_code == 0 and res.message == ''
    assert list(res.base_wrench) == [] and list(res.trajectory.points) == []
    for name, kind in RESPONSE_FIELDS.items():
        if kind == 'double':
            assert getattr(res, name) == 0.0, name


def test_error_code_constants(srv):
    values = {name: getattr(srv.Response, name) for name in ERROR_CODES}
    for name, value in values.items():
        assert type(value) is int, name
        assert -2**31 <= value < 2**31, name
    assert values['SUCCESS'] == 1
    failures = {k: v for k, v in values.items() if k != 'SUCCESS'}
    assert all(v < 0 for v in failures.values()), failures
    assert len(set(values.values())) == len(values), 'error codes must be distinct'
    # The same constants, as rosidl sees them (and nothing on the request side).
    consts = srv.Response.__class__.__prepare__('', ())
    assert set(ERROR_CODES) <= set(consts)
    assert srv.Request.__class__.__prepare__('', ()) == {}


def test_core_error_codes_have_a_constant(srv):
    """Every ``code`` of base_reaction_planner.core.errors names a constant."""
    errors = pytest.importorskip('base_reaction_planner.core.errors')
    codes = {
        cls.code for cls in vars(errors).values()
        if isinstance(cls, type) and isinstance(getattr(cls, 'code', None), str)
    }
    assert codes, 'no error classes with a code found'
    for code in codes:
        assert hasattr(srv.Response, code.upper()), code


def test_typed_setters_reject_wrong_types(srv):
    # Jazzy checks field types only on request (or ROS_PYTHON_CHECK_FIELDS=1).
    req = srv.Request(check_fields=True)
    with pytest.raises(AssertionError):
        req.duration = 'two seconds'
    with pytest.raises(AssertionError):
        req.cost = 3
    res = srv.Response(check_fields=True)
    with pytest.raises(AssertionError):
        res.error_code = 2**40
    req.start_positions = [0.1, -0.2, 0.3]
    assert list(req.start_positions) == pytest.approx([0.1, -0.2, 0.3])


def test_srv_file_documents_every_field_and_constant():
    lines = SRV_SOURCE.read_text().splitlines()
    field = re.compile(r'^[A-Za-z][\w/]*(\[\])?\s+\w+(\s*=.*)?$')
    declared = []
    for i, line in enumerate(lines):
        if field.match(line.strip()) and not line.startswith('#'):
            declared.append(line.split()[1].split('=')[0])
            assert i > 0 and lines[i - 1].lstrip().startswith('#'), (
                f'{SRV_SOURCE.name}:{i + 1}: {line!r} has no comment above it')
    assert set(REQUEST_FIELDS) | set(RESPONSE_FIELDS) | set(ERROR_CODES) == set(declared)


def test_installed_share_matches_the_source():
    """The venv holds the interfaces as they are in the tree (catches a stale build)."""
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory('base_reaction_planner_interfaces'))
    installed = share / 'srv' / 'PlanPointToPoint.srv'
    assert installed.read_text() == SRV_SOURCE.read_text(), 'rebuild: make venv'
    assert (share / 'package.xml').is_file()


def test_ament_index_finds_this_package():
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory('base_reaction_planner'))
    assert (share / 'package.xml').is_file()


# ---------------------------------------------------------------- over DDS


def _fill_reply(request, response, srv):
    """A trivial planner: echo the request into every kind of response field."""
    from geometry_msgs.msg import WrenchStamped
    from trajectory_msgs.msg import JointTrajectoryPoint

    response.success = True
    response.error_code = srv.Response.SUCCESS
    response.message = f'{request.method}/{request.cost}'
    joints = range(len(request.start_positions))
    response.trajectory.joint_names = [f'joint_{i + 1}' for i in joints]
    point = JointTrajectoryPoint()
    point.positions = list(request.start_positions)
    point.time_from_start.sec = int(request.duration)
    response.trajectory.points = [point]
    wrench = WrenchStamped()
    wrench.header.frame_id = 'base_link'
    wrench.wrench.force.x = request.goal.x
    wrench.wrench.torque.z = request.goal.z
    response.base_wrench = [wrench, wrench]
    response.executable = True
    response.peak_force = 2.0 * request.max_acceleration
    response.planning_time = request.time_step
    response.baseline_cost_integral = math.pi
    return response


def _make_request(srv):
    req = srv.Request()
    req.start_positions = [0.1, 0.2, 0.3, 0.4]
    req.goal.x, req.goal.y, req.goal.z = 0.5, -0.25, 1.5
    req.duration = 3.0
    req.max_acceleration = 0.75
    req.time_step = 0.01
    req.cost = 'force'
    req.method = 'global'
    return req


def _check_reply(res, srv):
    assert res.success is True
    assert res.error_code == srv.Response.SUCCESS
    assert res.message == 'global/force'
    assert list(res.trajectory.joint_names) == ['joint_1', 'joint_2', 'joint_3', 'joint_4']
    assert list(res.trajectory.points[0].positions) == pytest.approx([0.1, 0.2, 0.3, 0.4])
    assert res.trajectory.points[0].time_from_start.sec == 3
    assert len(res.base_wrench) == 2
    assert res.base_wrench[1].header.frame_id == 'base_link'
    assert res.base_wrench[0].wrench.force.x == 0.5
    assert res.base_wrench[0].wrench.torque.z == 1.5
    assert res.executable is True
    assert res.peak_force == 1.5
    assert res.planning_time == 0.01
    assert res.baseline_cost_integral == math.pi


def _call(client_node, executor, client, request):
    assert client.wait_for_service(timeout_sec=TIMEOUT), 'service not discovered'
    future = client.call_async(request)
    executor.spin_until_future_complete(future, timeout_sec=TIMEOUT)
    assert future.done(), 'no reply within the timeout'
    return future.result()


def test_loopback_round_trip_between_two_participants(srv, ros_context_factory):
    """Server and client in two contexts (two DDS participants) in this process."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    server_ctx, client_ctx = ros_context_factory(), ros_context_factory()
    name = f'test_plan_{os.getpid()}'
    calls = []

    def serve(request, response):
        calls.append(request.method)
        return _fill_reply(request, response, srv)

    server_node = Node('test_planner_server', context=server_ctx)
    server_node.create_service(srv, name, serve)
    server_exec = SingleThreadedExecutor(context=server_ctx)
    server_exec.add_node(server_node)
    stop = threading.Event()

    def spin_server():
        while not stop.is_set() and server_ctx.ok():
            server_exec.spin_once(timeout_sec=0.05)

    spinner = threading.Thread(target=spin_server, daemon=True)
    spinner.start()
    client_node = Node('test_planner_client', context=client_ctx)
    client_exec = SingleThreadedExecutor(context=client_ctx)
    client_exec.add_node(client_node)
    try:
        client = client_node.create_client(srv, name)
        res = _call(client_node, client_exec, client, _make_request(srv))
        _check_reply(res, srv)
        assert calls == ['global']
    finally:
        stop.set()
        spinner.join(timeout=5)
        for executor, node in ((client_exec, client_node), (server_exec, server_node)):
            executor.shutdown()
            node.destroy_node()


_SERVER_SCRIPT = textwrap.dedent('''
    import os, sys, time
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    import rclpy
    from rclpy.node import Node
    sys.path[:0] = [sys.argv[2], sys.argv[3]]
    from test_interfaces import _fill_reply
    from base_reaction_planner_interfaces.srv import PlanPointToPoint as srv
    rclpy.init()
    node = Node("test_planner_child_server")
    node.create_service(srv, sys.argv[1], lambda req, res: _fill_reply(req, res, srv))
    print("READY", flush=True)
    deadline = time.monotonic() + 60.0
    while rclpy.ok() and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
    node.destroy_node()
    rclpy.try_shutdown()
''')


def test_loopback_round_trip_with_a_child_process(srv, ros_context):
    """Server in a child process (same env, so LOCALHOST and our domain), client here."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    name = f'test_plan_child_{os.getpid()}'
    child = subprocess.Popen(
        [sys.executable, '-c', _SERVER_SCRIPT, name, str(Path(__file__).parent), str(ROOT / 'test')],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    node = Node('test_planner_parent_client', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    try:
        assert child.stdout.readline().strip() == 'READY', child.stderr.read()
        client = node.create_client(srv, name)
        start = time.monotonic()
        res = _call(node, executor, client, _make_request(srv))
        _check_reply(res, srv)
        assert time.monotonic() - start < 2 * TIMEOUT
    finally:
        executor.shutdown()
        node.destroy_node()
        child.terminate()
        try:
            child.wait(timeout=10)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait(timeout=10)
