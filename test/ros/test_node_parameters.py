"""The node's parameters: config/nasa_4dof.yaml loads completely, unknown keys are refused,
and run-time changes are validated (a bad one refused with its reason, the old value kept;
a good one used by the next request).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from base_reaction_planner import parameters
from base_reaction_planner.core import planner as core_planner
from base_reaction_planner.parameters.params_file import flatten_tree
from helpers.ros_rig import (
    PARAMS_FILE,
    TIMEOUT,
    assert_response_matches_plan,
    core_plan,
    wait_for,
)

NODE = parameters.NODE_NAME


class _RosLoader(yaml.SafeLoader):
    """YAML as the ROS params parser reads it: ``1.0e9`` is a float (PyYAML's YAML 1.1 says str)."""


_RosLoader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$|^[-+]?\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$'),
    list('-+0123456789.'))


def _load(text):
    return yaml.load(text, Loader=_RosLoader)


@pytest.fixture(scope='module')
def file_values():
    tree = _load(PARAMS_FILE.read_text())
    assert list(tree) == [NODE], 'the file keys its parameters by the node name'
    return flatten_tree(tree[NODE]['ros__parameters'])


def _write_params(tmp_path: Path, edit) -> Path:
    tree = _load(PARAMS_FILE.read_text())
    edit(tree[NODE]['ros__parameters'])
    path = tmp_path / 'params.yaml'
    path.write_text(yaml.safe_dump(tree))
    return path


def _same(a, b):
    if isinstance(b, list):
        return list(a) == b
    return a == b and isinstance(a, bool) == isinstance(b, bool)


# ------------------------------------------------------------------ the file


def test_every_key_of_the_file_is_a_parameter_and_every_parameter_is_in_the_file(file_values):
    declared = {spec.name for spec in parameters.PARAMETERS}
    assert set(file_values) - declared == set(), 'keys in the file that no parameter declares'
    assert declared - set(file_values) == set(), 'parameters the file does not set'


def test_read_params_file_agrees_with_the_yaml(file_values):
    params = parameters.read_params_file(PARAMS_FILE)
    for name, value in file_values.items():
        assert _same(params[name], value), (name, params[name], value)


def test_node_loads_the_file_every_parameter_declared_and_equal(ros_context, file_values):
    from rcl_interfaces.msg import ParameterType

    from base_reaction_planner.ros.node import PlannerNode

    node = PlannerNode(context=ros_context, cli_args=['--ros-args', '--params-file', str(PARAMS_FILE)])
    try:
        for spec in parameters.PARAMETERS:
            assert node.has_parameter(spec.name), spec.name
            value = node.get_parameter(spec.name).value
            assert _same(value, file_values[spec.name]), (spec.name, value)
            d = node.describe_parameter(spec.name)
            assert d.description == spec.description
            assert d.type != ParameterType.PARAMETER_NOT_SET
            if spec.kind == 'float' and spec.low is not None:
                (r,) = d.floating_point_range
                assert (r.from_value, r.to_value) == (spec.low, spec.high), spec.name
            if spec.kind == 'int' and spec.low is not None:
                (r,) = d.integer_range
                assert (r.from_value, r.to_value) == (spec.low, spec.high), spec.name
            for choice in spec.choices if spec.name != 'method' else core_planner.METHODS:
                assert choice in d.additional_constraints, (spec.name, d.additional_constraints)
        assert node.parameters_snapshot() == parameters.read_params_file(PARAMS_FILE)
    finally:
        node.destroy_node()


def test_a_node_without_a_params_file_runs_on_the_table_s_defaults(ros_context):
    """Every declared parameter starts at the table's default (itself the core's: test/parameters/test_schema.py)."""
    from base_reaction_planner.ros.node import PlannerNode

    node = PlannerNode(context=ros_context)
    try:
        for spec in parameters.PARAMETERS:
            assert _same(node.get_parameter(spec.name).value, spec.default), spec.name
        assert node.parameters_snapshot() == parameters.defaults()
    finally:
        node.destroy_node()


def test_params_file_from_the_process_arguments(tmp_path):
    """rclpy.init(args=[--ros-args --params-file ...]), as `ros2 run ... --params-file` does."""
    import rclpy
    from rclpy.context import Context

    from base_reaction_planner.ros.node import PlannerNode

    path = _write_params(tmp_path, lambda p: p.update(duration=3.5, cost='moment'))
    context = Context()
    rclpy.init(context=context, args=['planner_node', '--ros-args', '--params-file', str(path)])
    try:
        node = PlannerNode(context=context)
        assert node.get_parameter('duration').value == 3.5
        assert node.get_parameter('cost').value == 'moment'
        assert node.parameters_snapshot()['duration'] == 3.5
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


# --------------------------------------------------------- refused at start


def test_unknown_key_is_refused_by_the_reader_and_the_node(tmp_path, ros_context):
    from base_reaction_planner.ros.node import PlannerNode

    path = _write_params(tmp_path, lambda p: p['robot'].update(dh_typo=[0.0, 1.0, 0.0, 1.0]))
    with pytest.raises(parameters.ConfigError, match="unknown parameter 'robot.dh_typo'"):
        parameters.read_params_file(path)
    with pytest.raises(parameters.ConfigError, match=r'unknown parameter\(s\) robot.dh_typo'):
        PlannerNode(context=ros_context, cli_args=['--ros-args', '--params-file', str(path)])


def test_unknown_override_is_refused(ros_context):
    from rclpy.parameter import Parameter

    from base_reaction_planner.ros.node import PlannerNode

    with pytest.raises(parameters.ConfigError, match='max_accel'):
        PlannerNode(context=ros_context, parameter_overrides=[Parameter('max_accel', value=2.0)])


def test_standard_ros_parameters_in_the_file_are_accepted(tmp_path, ros_context):
    """use_sim_time is declared by every rclpy node: not an unknown key."""
    from base_reaction_planner.ros.node import PlannerNode

    path = _write_params(tmp_path, lambda p: p.update(use_sim_time=False))
    node = PlannerNode(context=ros_context, cli_args=['--ros-args', '--params-file', str(path)])
    try:
        assert node.get_parameter('use_sim_time').value is False
    finally:
        node.destroy_node()


@pytest.mark.parametrize('edit, pattern', [
    (lambda p: p['robot'].update(dh_a=[0.0, 1.0, 0.0]), r"robot.dh_a' needs 4 values"),
    (lambda p: p.update(duration='two'), 'duration'),
    (lambda p: p.update(method='bogus'), "'method' must be one of"),
    (lambda p: p['robot'].update(redundant_joints=['joint_9']), 'joint_9'),
    (lambda p: p['robot'].update(position_upper=[3.0, 3.0, 3.0, 2.0]), 'joint_4 = 2.164 is outside its limits'),
])
def test_an_inconsistent_file_is_refused_with_the_reason(tmp_path, ros_context, edit, pattern):
    from base_reaction_planner.ros.node import PlannerNode

    path = _write_params(tmp_path, edit)
    with pytest.raises(parameters.ConfigError, match=pattern):
        PlannerNode(context=ros_context, cli_args=['--ros-args', '--params-file', str(path)])


def test_console_script_refuses_an_unknown_key(tmp_path):
    path = _write_params(tmp_path, lambda p: p.update(max_accel=2.0))
    script = Path(sys.executable).with_name('planner_node')
    command = [str(script)] if script.exists() else [sys.executable, '-m', 'base_reaction_planner.ros.node']
    env = dict(os.environ)
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    done = subprocess.run([*command, '--ros-args', '--params-file', str(path)], env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 1, (done.stdout, done.stderr)
    assert 'unknown parameter(s) max_accel' in done.stderr
    assert 'Traceback' not in done.stderr


# ------------------------------------------------------- run-time changes


@pytest.fixture(scope='module')
def remote(rig):
    """A planner node (burst mode) and an AsyncParameterClient of it over DDS."""
    from rclpy.parameter_client import AsyncParameterClient

    planner = rig.start_planner({'wrench_publish_mode': 'burst'})
    client = AsyncParameterClient(rig.client_node, f'{planner.namespace}/{NODE}')
    assert client.wait_for_services(timeout_sec=TIMEOUT)
    return planner, client


def _wait(future, timeout=TIMEOUT):
    wait_for(future.done, timeout=timeout, what='parameter service reply')
    return future.result()


def _get(client, name):
    from rclpy.parameter import parameter_value_to_python

    (value,) = _wait(client.get_parameters([name])).values
    value = parameter_value_to_python(value)
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, 'tolist') else value


def _set(client, atomically=False, **values):
    from rclpy.parameter import Parameter

    params = [Parameter(name.replace('__', '.'), value=value) for name, value in values.items()]
    if atomically:
        return [_wait(client.set_parameters_atomically(params)).result]
    return list(_wait(client.set_parameters(params)).results)


BAD_CHANGES = [
    ('negative_duration', dict(duration=-1.0), ['duration', '-1']),
    ('zero_time_step', dict(time_step=0.0), ['time_step']),
    ('wrong_type', dict(duration='two seconds'), ['type']),
    ('unknown_method', dict(method='bogus'), ["'method' must be one of", 'bogus']),
    ('unknown_cost', dict(cost='torque'), ['cost', 'torque']),
    ('unknown_publish_mode', dict(wrench_publish_mode='sometimes'), ['realtime, burst']),
    ('dh_a_of_wrong_length', dict(robot__dh_a=[0.0, 1.0, 0.0]), ["robot.dh_a' needs 4 values", 'got 3']),
    ('five_joint_names', dict(robot__joint_names=['a', 'b', 'c', 'd', 'e']), ['needs 5']),
    ('unknown_redundant_joint', dict(robot__redundant_joints=['joint_9']), ['joint_9']),
    ('three_start_positions', dict(start_positions=[0.0, 0.3, -1.1]), ["'start_positions' needs 4 values"]),
    ('start_outside_new_limit', dict(robot__position_upper=[3.0, 3.0, 3.0, 2.0]),
     ['joint_4 = 2.164', 'outside its limits']),
    ('nan_mass', dict(robot__masses=[0.0, float('nan'), 0.0, 10.0]), ['finite']),
    ('shape_degree_out_of_range', dict(shape_degree=99), ['shape_degree', '99']),
    ('renaming_joints_alone', dict(robot__joint_names=['a', 'b', 'c', 'd']), ['joint_1']),
]


@pytest.mark.parametrize('change, words', [c[1:] for c in BAD_CHANGES], ids=[c[0] for c in BAD_CHANGES])
def test_a_bad_runtime_change_is_refused_and_the_old_value_stays(remote, change, words):
    planner, client = remote
    names = [name.replace('__', '.') for name in change]
    before = {name: _get(client, name) for name in names}
    snapshot = planner.node.parameters_snapshot()
    (result,) = _set(client, **change)
    assert result.successful is False
    for word in words:
        assert word in result.reason, (word, result.reason)
    for name in names:
        assert _get(client, name) == before[name], name
    assert planner.node.parameters_snapshot() == snapshot


def test_a_good_runtime_change_is_used_by_the_next_request(remote):
    planner, client = remote
    params = planner.node.parameters_snapshot()
    old = {k: params[k] for k in ('duration', 'max_acceleration', 'method', 'cost')}
    results = _set(client, duration=1.5, max_acceleration=3.0, method='fixed', cost='moment')
    assert all(r.successful for r in results), [r.reason for r in results]
    try:
        assert _get(client, 'duration') == 1.5
        response = planner.call()
        assert response.success, response.message
        assert response.message.startswith('method fixed, cost moment')
        last = response.trajectory.points[-1].time_from_start
        assert (last.sec, last.nanosec) == (1, 500_000_000)
        new = dict(params, duration=1.5, max_acceleration=3.0, method='fixed', cost='moment')
        assert_response_matches_plan(response, *core_plan(new))
    finally:
        assert all(r.successful for r in _set(client, **old))


def test_dependent_parameters_change_together_atomically(remote):
    """Renaming the joints needs robot.redundant_joints renamed in the same atomic set."""
    planner, client = remote
    names = ['shoulder_yaw', 'shoulder_pitch', 'elbow_roll', 'elbow_pitch']
    (result,) = _set(client, atomically=True, robot__joint_names=names, robot__redundant_joints=['shoulder_yaw'])
    assert result.successful, result.reason
    try:
        response = planner.call(method='fixed', cost='force')
        assert response.success, response.message
        assert list(response.trajectory.joint_names) == names
    finally:
        (result,) = _set(client, atomically=True, robot__joint_names=['joint_1', 'joint_2', 'joint_3', 'joint_4'],
                         robot__redundant_joints=['joint_1'])
        assert result.successful, result.reason
    assert list(planner.call(method='fixed', cost='force').trajectory.joint_names) == ['joint_1', 'joint_2',
                                                                                      'joint_3', 'joint_4']


def test_joint_limits_change_is_used_and_undone(remote):
    planner, client = remote
    (result,) = _set(client, robot__velocity_limits=[0.2, 0.2, 0.2, 0.2])
    assert result.successful, result.reason
    try:
        response = planner.call(method='fixed', cost='force')
        assert not response.success and 'outside [-0.2, 0.2]' in response.message, response.message
    finally:
        (result,) = _set(client, robot__velocity_limits=[1e9] * 4)
        assert result.successful
    assert planner.call(method='fixed', cost='force').success
    assert np.allclose(_get(client, 'robot.velocity_limits'), [1e9] * 4)
