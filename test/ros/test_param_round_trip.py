"""``ros2 param dump`` round-trips, for both shipped arms, through rclpy's own loaders.

A dump holds what rclpy's re-parse mangles: every unset ``joint_limits.*``
entry as ``null`` (``'None'`` after ``ros2 param load``, the string ``'null'``
for rcl at start-up) and floats like ``ik_tolerance: 1.0e-10`` (strings after
``ros2 param load``). What these tests prove, with the YAML functions rclpy
uses (:mod:`helpers.ros_param_cli`):

* ``ros2 param load`` of a node's dump into it sets every parameter but
  rclpy's read-only ``start_type_description_service``, and the next dump
  is the same text (the space arm's without robot_description: a URDF makes
  rclpy's loader raise before anything is sent; ``load_parameters`` loads it);
* a node started with the dump as ``--params-file`` has the same parameters:
  its dump is the same text, the URDF byte for byte;
* ``ros2 param set`` of ``1e-10``, ``2`` and ``'[1, -0.5, 0.2]'`` works.
"""

from __future__ import annotations

import pytest
import yaml

from base_reaction_planner import parameters
from helpers.paths import ROOT
from helpers.ros_param_cli import dump, load, set_text
from helpers.ros_rig import PARAMS_FILE, TIMEOUT, unique_namespace

NODE = parameters.NODE_NAME
ARM_URDF = (ROOT / 'config' / 'space_arm_7dof.urdf').read_text(encoding='utf-8')
READ_ONLY = 'start_type_description_service'  # rclpy's own, in every dump


def _any_node(path, directory):
    """The params file keyed "/**" (the rig's nodes live in namespaces of their own)."""
    out = directory / path.name
    out.write_text(yaml.safe_dump({'/**': yaml.safe_load(path.read_text())[NODE]}))
    return out


@pytest.fixture(scope='module', params=['nasa_4dof', 'space_arm_7dof'])
def arm(request, tmp_path_factory):
    """(name, params file, overrides) of a shipped arm."""
    directory = tmp_path_factory.mktemp(request.param)
    overrides = {'robot_description': ARM_URDF} if request.param == 'space_arm_7dof' else {}
    return request.param, _any_node(ROOT / 'config' / f'{request.param}.yaml', directory), overrides


def _start(rig, arm, namespace=None, params_file=None):
    from rclpy.parameter_client import AsyncParameterClient

    _, file, overrides = arm
    planner = rig.start_planner(overrides if params_file is None else None, params_file=params_file or file,
                                namespace=namespace)
    client = AsyncParameterClient(rig.client_node, f'{planner.namespace}/{NODE}')
    assert client.wait_for_services(timeout_sec=TIMEOUT)
    return planner, client


def test_the_dump_holds_what_rclpy_s_reparse_mangles(rig, arm):
    planner, client = _start(rig, arm)
    try:
        text = dump(client, f'{planner.namespace}/{NODE}')
    finally:
        planner.close()
    assert 'ik_tolerance: 1.0e-10' in text
    assert ': null' in text and 'joint_limits:' in text
    assert f'{READ_ONLY}: ' in text


def test_ros2_param_load_of_a_dump_sets_everything_and_changes_nothing(rig, arm, tmp_path):
    from rclpy.parameter import parameter_dict_from_yaml_file

    name, _, _ = arm
    planner, client = _start(rig, arm)
    try:
        node = f'{planner.namespace}/{NODE}'
        before = dump(client, node)
        snapshot = planner.node.parameters_snapshot()
        path = tmp_path / 'dump.yaml'
        path.write_text(before)
        if name == 'space_arm_7dof':
            with pytest.raises(yaml.YAMLError):  # rclpy's loader re-parses the URDF's text: before anything is sent
                parameter_dict_from_yaml_file(str(path), True)
            tree = yaml.safe_load(before)
            del tree[node]['ros__parameters']['robot_description']
            path.write_text(yaml.dump(tree, default_flow_style=False))
        results = load(client, path)
        assert len(results) > 80
        failed = {k: r.reason for k, r in results.items() if not r.successful}
        assert list(failed) == [READ_ONLY], failed
        assert dump(client, node) == before
        assert planner.node.parameters_snapshot() == snapshot
    finally:
        planner.close()


def test_a_node_started_from_a_dump_has_the_same_parameters(rig, arm, tmp_path):
    planner, client = _start(rig, arm)
    namespace = planner.namespace
    try:
        before = dump(client, f'{namespace}/{NODE}')
        snapshot = planner.node.parameters_snapshot()
    finally:
        planner.close()
    path = tmp_path / 'dump.yaml'
    path.write_text(before)
    again, client = _start(rig, arm, namespace=namespace, params_file=path)  # the dump's key is this node's name
    try:
        assert again.node.parameters_snapshot() == snapshot
        assert again.node.get_parameter('robot_description').value == snapshot['robot_description']
        assert dump(client, f'{namespace}/{NODE}') == before
        assert again.call(method='fixed', cost='force').success
    finally:
        again.close()


def test_ros2_param_set_of_numbers_as_the_command_line_writes_them(rig):
    from rclpy.parameter_client import AsyncParameterClient

    planner = rig.start_planner(params_file=PARAMS_FILE, namespace=unique_namespace())
    client = AsyncParameterClient(rig.client_node, f'{planner.namespace}/{NODE}')
    assert client.wait_for_services(timeout_sec=TIMEOUT)
    try:
        for name, text, want in (('ik_tolerance', '1e-10', 1e-10), ('duration', '2', 2.0),
                                 ('goal', '[1.2, -0.5, 0]', [1.2, -0.5, 0.0]),
                                 ('robot.velocity_limits', '[1e+16, 1e9, 5e-1, 2]', [1e16, 1e9, 0.5, 2.0]),
                                 ('joint_limits.joint_2.max_velocity', '5e-1', 0.5),
                                 ('joint_limits.joint_2.max_velocity', 'null', None)):
            result = set_text(client, name, text)
            assert result.successful, (name, text, result.reason)
            value = planner.node.parameters_snapshot().get(name)
            assert value == want and (want is None or type(value) is type(want)), (name, value)
        refused = set_text(client, 'duration', 'two')
        assert not refused.successful and 'DOUBLE' in refused.reason  # still refused: not a number
    finally:
        planner.close()


def test_a_null_entry_for_a_joint_the_arm_lacks_sets_nothing_at_start(rig, tmp_path):
    """A dump may list unset entries a node of another arm had; a value there is still refused."""
    tree = yaml.safe_load(PARAMS_FILE.read_text())
    tree[NODE]['ros__parameters']['joint_limits'] = {'elbow_pitch_joint': {'max_velocity': None}}
    path = tmp_path / 'params.yaml'
    path.write_text(yaml.dump({'/**': tree[NODE]}))
    assert 'max_velocity: null' in path.read_text()
    planner = rig.start_planner(params_file=path)
    try:
        assert not planner.node.has_parameter('joint_limits.elbow_pitch_joint.max_velocity')
        assert planner.node.parameters_snapshot() == parameters.read_params_file(PARAMS_FILE)
    finally:
        planner.close()
    tree[NODE]['ros__parameters']['joint_limits'] = {'elbow_pitch_joint': {'max_velocity': 1.0}}
    path.write_text(yaml.dump({'/**': tree[NODE]}))
    with pytest.raises(parameters.ConfigError, match="the chain has no joint 'elbow_pitch_joint'"):
        rig.start_planner(params_file=path)
