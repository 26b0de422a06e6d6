"""Loading a URDF into a running node: ``load_parameters`` (one atomic set) and the start-up params file.

What these tests prove:

* ``tools/robot_description_params.py`` writes a params file whose
  robot_description is the URDF byte for byte, read by PyYAML (the first,
  and for ``load_parameters`` only, parse rclpy's loaders make) and by rcl at
  start-up, for both shipped URDFs and a text with a character beyond U+FFFF
  (which the JSON escapes it wrote before made unreadable for both);
* ``load_parameters`` switches a running report-arm node to the 7-joint
  URDF arm (config/space_arm_7dof.yaml --urdf config/space_arm_7dof.urdf:
  robot_description, robot.tip_link, its joint_limits, start_positions ... in
  one SetParametersAtomically call) and back (config/nasa_4dof.yaml): the
  node plans the new arm, its URDF byte for byte, and afterwards has exactly
  the parameters of a node started with the file; a bad set changes nothing
  and says why; the same through the console script, with its exit codes;
* the node's whole dump, URDF included, loads back with it.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from base_reaction_planner import parameters
from base_reaction_planner.ros import load_parameters as tool
from helpers.paths import ROOT
from helpers.ros_param_cli import dump
from helpers.ros_rig import PARAMS_FILE, TIMEOUT, assert_response_matches_plan, core_plan

NODE = parameters.NODE_NAME
ARM_PARAMS = ROOT / 'config' / 'space_arm_7dof.yaml'
ARM_URDF = ROOT / 'config' / 'space_arm_7dof.urdf'
REPORT_URDF = ROOT / 'config' / 'nasa_4dof.urdf'
ASTRAL = "<?xml version='1.0'?>\n<!-- a: b # c, \U0001F680 \u00b5 'q' \"d\"\t-->\n<robot name='r'/>\n"


def _writer():
    spec = importlib.util.spec_from_file_location('robot_description_params',
                                                  ROOT / 'tools' / 'robot_description_params.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# ------------------------------------------------------------------ the start-up params file


@pytest.mark.parametrize('text', [ARM_URDF.read_text(encoding='utf-8'), REPORT_URDF.read_text(encoding='utf-8'),
                                  ASTRAL], ids=['space_arm_7dof', 'nasa_4dof', 'beyond_U+FFFF'])
def test_the_robot_description_file_is_the_urdf_byte_for_byte(tmp_path, ros_context, text):
    from rclpy.node import Node

    source, path = tmp_path / 'arm.urdf', tmp_path / 'robot_description.yaml'
    source.write_text(text, encoding='utf-8')
    done = subprocess.run([sys.executable, str(ROOT / 'tools' / 'robot_description_params.py'), str(source),
                           str(path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert path.read_text(encoding='utf-8') == _writer().params_text(text)
    assert yaml.safe_load(path.read_text(encoding='utf-8'))['/**']['ros__parameters']['robot_description'] == text
    assert tool.file_values(path, f'/{NODE}') == {'robot_description': text}
    # rcl's parser, as --params-file at start-up
    node = Node(NODE, context=ros_context, cli_args=['--ros-args', '--params-file', str(path)],
                automatically_declare_parameters_from_overrides=True)
    try:
        assert node.get_parameter('robot_description').value == text
    finally:
        node.destroy_node()


# ------------------------------------------------------------------ the values a load sends


def test_values_are_read_once_and_typed_by_the_table(tmp_path):
    path = tmp_path / 'p.yaml'
    path.write_text("/**:\n  ros__parameters:\n    duration: 2\n    ik_tolerance: 1.0e-10\n"
                    f"{NODE}:\n  ros__parameters:\n    duration: 3\n    goal: [1, -0.5, 0]\n"
                    "    robot: {tip_link: end_effector}\n    joint_limits: {j: {max_velocity: null}}\n"
                    "other_node:\n  ros__parameters:\n    duration: 9.0\n")
    values = tool.requested_values(f'/ns/{NODE}', [path], ARM_URDF)
    assert values == {'duration': 3.0, 'ik_tolerance': 1e-10, 'goal': [1.0, -0.5, 0.0], 'robot.tip_link': 'end_effector',
                      'joint_limits.j.max_velocity': None, 'robot_description': ARM_URDF.read_text(encoding='utf-8')}
    assert type(values['duration']) is float
    with pytest.raises(tool.UsageError, match='no parameters for /x'):
        tool.requested_values('/x', [ARM_PARAMS], None)
    with pytest.raises(tool.UsageError, match='not valid YAML'):
        (tmp_path / 'bad.yaml').write_text('a: [1,\n')
        tool.requested_values(f'/{NODE}', [tmp_path / 'bad.yaml'], None)


# ------------------------------------------------------------------ a running node


def _client(rig, planner):
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(rig.client_node, f'{planner.namespace}/{NODE}')
    assert client.wait_for_services(timeout_sec=TIMEOUT)
    return client


def _load(rig, planner, files, urdf=None):
    values = tool.requested_values(f'{planner.namespace}/{NODE}', files, urdf)
    return tool.load(f'{planner.namespace}/{NODE}', values, TIMEOUT, context=rig.client_context)


def _joint_limits(planner) -> set[str]:
    return {name for name in planner.node._parameters if name.startswith('joint_limits.')}


def test_load_parameters_switches_a_running_node_to_the_urdf_arm_and_back(rig):
    planner = rig.start_planner()
    try:
        fresh_report = planner.node.parameters_snapshot()
        ok, message = _load(rig, planner, [ARM_PARAMS], ARM_URDF)
        assert ok, message
        assert 'parameters atomically' in message and 'unset' not in message, message
        assert planner.node.get_parameter('robot_description').value == ARM_URDF.read_text(encoding='utf-8')
        want = parameters.read_params_file(ARM_PARAMS, overrides={
            'robot_description': ARM_URDF.read_text(encoding='utf-8')})
        assert planner.node.parameters_snapshot() == want
        limits = [name for name in want if name.startswith('joint_limits.')]
        assert len(limits) >= 5  # the yaml's acceleration limits
        assert len(_joint_limits(planner)) == 7 * 9  # the new arm's joints only
        response = planner.call(method='fixed', cost='force')
        assert response.success, response.message
        assert len(response.trajectory.joint_names) == 7
        assert_response_matches_plan(response, *core_plan(want, method='fixed', cost='force'))

        ok, message = _load(rig, planner, [PARAMS_FILE])
        assert ok, message
        assert f'unset {len(limits)} joint_limits entries of joints the new arm lacks' in message, message
        assert planner.node.parameters_snapshot() == fresh_report
        assert len(_joint_limits(planner)) == 4 * 9
        response = planner.call(method='fixed', cost='force')
        assert_response_matches_plan(response, *core_plan(fresh_report, method='fixed', cost='force'))
    finally:
        planner.close()


def test_a_refused_load_changes_nothing_and_says_why(rig, tmp_path):
    planner = rig.start_planner()
    try:
        before = planner.node.parameters_snapshot()
        tree = yaml.safe_load(ARM_PARAMS.read_text())
        tree[NODE]['ros__parameters']['robot']['tip_link'] = 'no_such_link'
        path = tmp_path / 'bad.yaml'
        path.write_text(yaml.safe_dump(tree))
        ok, message = _load(rig, planner, [path], ARM_URDF)
        assert not ok and 'refused' in message and 'no_such_link' in message, message
        assert planner.node.parameters_snapshot() == before
        assert len(_joint_limits(planner)) == 4 * 9
        assert planner.call(method='fixed', cost='force').success
    finally:
        planner.close()


def test_a_whole_dump_with_its_urdf_loads_back(rig, tmp_path):
    """What ``ros2 param load`` cannot (rclpy's loader raises on the URDF): the space arm's dump into a report-arm
    node makes it the space arm's twin."""
    arm_file = tmp_path / 'arm.yaml'
    arm_file.write_text(yaml.safe_dump({'/**': yaml.safe_load(ARM_PARAMS.read_text())[NODE]}))
    source = rig.start_planner({'robot_description': ARM_URDF.read_text(encoding='utf-8')}, params_file=arm_file)
    target = rig.start_planner()
    try:
        text = dump(_client(rig, source), f'{source.namespace}/{NODE}')
        path = tmp_path / 'dump.yaml'
        path.write_text(text.replace(f'{source.namespace}/{NODE}:', f'{target.namespace}/{NODE}:', 1))
        ok, message = _load(rig, target, [path])
        assert ok, message
        assert 'skipped read-only start_type_description_service' in message
        assert target.node.parameters_snapshot() == source.node.parameters_snapshot()
        assert dump(_client(rig, target), f'{target.namespace}/{NODE}') == path.read_text()
    finally:
        source.close()
        target.close()


def _run_tool(*args, timeout=120):
    script = Path(sys.executable).with_name('load_parameters')
    command = [str(script)] if script.exists() else [sys.executable, '-m', 'base_reaction_planner.ros.load_parameters']
    env = dict(os.environ)
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST' and 1 <= int(env['ROS_DOMAIN_ID']) <= 101
    return subprocess.run([*command, *map(str, args)], env=env, capture_output=True, text=True, timeout=timeout)


def test_the_console_script_and_its_exit_codes(rig, tmp_path):
    planner = rig.start_planner()
    node = f'{planner.namespace}/{NODE}'
    try:
        done = _run_tool(node, ARM_PARAMS, '--urdf', ARM_URDF)
        assert done.returncode == 0, done.stderr
        assert done.stdout.startswith(f'{node}: set ') and 'atomically' in done.stdout
        assert planner.node.configuration().chain.dof == 7
        bad = tmp_path / 'bad.yaml'
        bad.write_text(yaml.safe_dump({'/**': {'ros__parameters': {'duration': -1.0}}}))
        done = _run_tool(node, bad)
        assert done.returncode == 1 and 'duration' in done.stderr and 'Traceback' not in done.stderr, done.stderr
        done = _run_tool(node, tmp_path / 'missing.yaml')
        assert done.returncode == 2 and 'cannot read' in done.stderr, done.stderr
        done = _run_tool(f'{planner.namespace}/no_such_node', bad, '--timeout', '1')
        assert done.returncode == 3 and 'no parameter services' in done.stderr, done.stderr
        assert _run_tool(node, PARAMS_FILE).returncode == 0
        assert planner.node.configuration().chain.dof == 4
    finally:
        planner.close()
