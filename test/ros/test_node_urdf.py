"""The node with a URDF: robot_description, robot.base_link / robot.tip_link, joint_limits.*, over DDS.

What these tests prove:

* A node started with config/space_arm_7dof.yaml and the URDF as
  robot_description (as ``make run PARAMS=... URDF=...`` starts it) plans the
  7-joint arm: its service answers with the URDF's joint names, the base
  frame, efforts in every point, and the same plan as the core's.
* Its joint_limits.* parameters are declared for every joint of the chain,
  the yaml's acceleration limits are in force (a run-time tightening makes a
  request fail with JOINT_LIMITS naming acceleration) and can be removed again.
* A bad robot_description set at run time (every kind of bad URDF) is
  refused with the reason over the parameter service; the node keeps its
  previous model and keeps serving.
* At start: a joint_limits.* key for a joint the chain lacks, or with a
  misspelt field, and a params file that names URDF links without a
  robot_description, are refused with the reason.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import yaml

from base_reaction_planner import parameters
from helpers.paths import ROOT
from helpers.ros_rig import (
    TIMEOUT,
    assert_response_matches_plan,
    core_plan,
    trajectory_arrays,
    wait_for,
)

ARM_PARAMS = ROOT / "config" / "space_arm_7dof.yaml"
ARM_URDF = (ROOT / "config" / "space_arm_7dof.urdf").read_text()
NODE = parameters.NODE_NAME
JOINTS = ["shoulder_roll_joint", "shoulder_yaw_joint", "shoulder_pitch_joint", "elbow_pitch_joint",
          "wrist_pitch_joint", "wrist_yaw_joint", "wrist_roll_joint"]


@pytest.fixture(scope="module")
def arm_params(tmp_path_factory):
    """config/space_arm_7dof.yaml keyed for any node name ("/**"): the rig's nodes live in their own namespaces."""
    tree = yaml.safe_load(ARM_PARAMS.read_text())
    path = tmp_path_factory.mktemp("arm") / "space_arm_7dof.yaml"
    path.write_text(yaml.safe_dump({"/**": tree[NODE]}))
    return path


@pytest.fixture(scope="module")
def arm(rig, arm_params):
    """The space arm's node (burst mode) and a parameter client of it over DDS."""
    from rclpy.parameter_client import AsyncParameterClient

    planner = rig.start_planner({"robot_description": ARM_URDF, "wrench_publish_mode": "burst"},
                                params_file=arm_params)
    client = AsyncParameterClient(rig.client_node, f"{planner.namespace}/{NODE}")
    assert client.wait_for_services(timeout_sec=TIMEOUT)
    return planner, client


def _wait(future):
    wait_for(future.done, what="parameter service reply")
    return future.result()


def _set(client, **values):
    from rclpy.parameter import Parameter

    params = [Parameter(name.replace("__", "."), value=value) for name, value in values.items()]
    return list(_wait(client.set_parameters(params)).results)


def _unset(client, *names):
    from rclpy.parameter import Parameter

    return list(_wait(client.set_parameters([Parameter(n, Parameter.Type.NOT_SET) for n in names])).results)


def test_the_space_arm_is_planned_from_its_urdf(arm):
    planner, _ = arm
    response = planner.call(method="fixed", cost="force")
    assert response.success, response.message
    assert list(response.trajectory.joint_names) == JOINTS
    assert response.trajectory.header.frame_id == "base_link"
    assert {w.header.frame_id for w in response.base_wrench} == {"base_link"}
    assert all(len(p.effort) == 7 for p in response.trajectory.points)
    params = planner.node.parameters_snapshot()
    plan, baseline = core_plan(params, method="fixed", cost="force")
    assert_response_matches_plan(response, plan, baseline)
    efforts = np.array([list(p.effort) for p in response.trajectory.points])
    np.testing.assert_allclose(efforts, plan.joint_efforts, rtol=1e-12, atol=1e-9)
    _, q, _, _ = trajectory_arrays(response.trajectory)
    np.testing.assert_allclose(q[0], params["start_positions"], rtol=0, atol=1e-12)


def test_a_pose_request_turns_the_tool_of_the_space_arm(arm):
    """task pose + goal_orientation over the service: the core's pose plan, ending in the goal orientation."""
    from geometry_msgs.msg import Quaternion
    from scipy.spatial.transform import Rotation

    from base_reaction_planner.core import planner as core_planner
    from base_reaction_planner.core.model import kinematics as kin
    from base_reaction_planner.core.problem import PlanningProblem

    planner, _ = arm
    params = planner.node.parameters_snapshot()
    chain = parameters.build_chain(params)
    start = kin.end_effector_pose(chain, np.array(params["start_positions"]))
    goal = (Rotation.from_rotvec([0.0, 0.0, 0.3]) * Rotation.from_matrix(start[:3, :3])).as_quat()
    response = planner.call(method="fixed", cost="force", task="pose", goal_orientation=Quaternion(
        x=goal[0], y=goal[1], z=goal[2], w=goal[3]))
    assert response.success, response.message
    assert "task pose: the tool turns 0.3 rad" in response.message
    problem = PlanningProblem(chain, params["start_positions"], params["goal"], params["duration"],
                              params["max_acceleration"], tuple(params["robot.redundant_joints"]),
                              parameters.build_settings(params), task="pose", goal_orientation=goal,
                              max_angular_acceleration=params["max_angular_acceleration"])
    plan = core_planner.plan(problem, "fixed", "force")
    assert_response_matches_plan(response, plan, plan)
    _, q, _, _ = trajectory_arrays(response.trajectory)
    end = Rotation.from_matrix(kin.end_effector_pose(chain, q[-1])[:3, :3])
    assert (end * Rotation.from_quat(goal).inv()).magnitude() < 1e-9
    refused = planner.call(task="pose", goal_orientation=Quaternion(x=0.0, y=0.0, z=0.6, w=0.6))
    assert not refused.success and refused.error_code == refused.INVALID_REQUEST
    assert "not a unit quaternion" in refused.message


POSE_DOC = ROOT / "docs" / "pose.md"


def documented_service_call(marker: str) -> dict:
    """The request of docs/pose.md's ``ros2 service call`` whose YAML contains ``marker``, as ros2 would parse it."""
    for block in re.findall(r"```sh\n(.*?)```", POSE_DOC.read_text(), re.S):
        text = block.replace("\\\n", " ")
        for call in re.findall(r'ros2 service call \S+ \S+\s+"(.*?)"', text, re.S):
            if marker in call:
                return yaml.safe_load(call)
    raise AssertionError(f"no ros2 service call with {marker!r} in {POSE_DOC.name}")


def _fill(message, values: dict):
    for name, value in values.items():
        if isinstance(value, dict):
            _fill(getattr(message, name), value)
        else:
            setattr(message, name, type(getattr(message, name))(value))


def test_the_documented_pose_service_call_plans_as_the_docs_say(arm):
    from helpers.ros_rig import make_request

    planner, _ = arm
    fields = documented_service_call("task: pose")
    request = make_request()
    _fill(request, fields)
    response = planner.call(request)
    assert response.success, response.message
    page = " ".join(POSE_DOC.read_text().split())
    said = re.search(r"`message` says `(task pose: [^`(]*)", page).group(1)
    assert said in response.message, (response.message, said)
    assert "the tool turns 0.3 rad about [0, 0, 1]" in said


def test_joint_limits_are_declared_for_every_joint_of_the_chain(arm):
    planner, _ = arm
    node = planner.node
    for joint in JOINTS:
        for field in ("has_position_limits", "max_velocity", "has_acceleration_limits", "max_effort"):
            assert node.has_parameter(f"joint_limits.{joint}.{field}"), (joint, field)
    assert node.get_parameter("joint_limits.wrist_roll_joint.max_acceleration").value == 3.0
    assert node.get_parameter("joint_limits.wrist_roll_joint.max_velocity").value is None  # unset: the URDF's
    chain = parameters.build_chain(node.parameters_snapshot())
    np.testing.assert_array_equal(chain.acceleration_limits, [1.5, 1.5, 1.5, 1.5, 2.0, 2.0, 3.0])
    np.testing.assert_array_equal(chain.velocity_limits, [0.5, 0.5, 0.5, 0.5, 0.8, 0.8, 1.0])


def test_an_acceleration_limit_set_at_run_time_is_used_and_removed(arm):
    planner, client = arm
    name = "joint_limits.shoulder_pitch_joint.max_acceleration"
    (result,) = _set(client, **{name.replace(".", "__"): 0.2})
    assert result.successful, result.reason
    try:
        response = planner.call(method="fixed", cost="force")
        assert not response.success and response.error_code == response.JOINT_LIMITS
        assert "shoulder_pitch_joint to acceleration" in response.message and "outside [-0.2, 0.2]" in response.message
    finally:
        (result,) = _set(client, **{name.replace(".", "__"): 1.5})
        assert result.successful, result.reason
    assert planner.call(method="fixed", cost="force").success
    # unset (ros2 param delete) leaves no override: the URDF has no acceleration limit, so none
    flag = "joint_limits.shoulder_pitch_joint.has_acceleration_limits"
    results = _unset(client, flag, name)  # the flag first: has_*_limits true needs a limit
    assert all(r.successful for r in results), [r.reason for r in results]
    wait_for(lambda: planner.node.has_parameter(name), what="the unset parameter declared again")
    assert planner.node.get_parameter(name).value is None
    chain = parameters.build_chain(planner.node.parameters_snapshot())
    assert chain.acceleration_limits[2] == np.inf
    results = _set(client, **{name.replace(".", "__"): 1.5, flag.replace(".", "__"): True})  # settable again
    assert all(r.successful for r in results), [r.reason for r in results]
    assert parameters.build_chain(planner.node.parameters_snapshot()).acceleration_limits[2] == 1.5


def test_a_bad_joint_limit_at_run_time_is_refused(arm):
    planner, client = arm
    (result,) = _set(client, joint_limits__wrist_roll_joint__max_effort=-3.0)
    assert not result.successful and "effort limit must be > 0" in result.reason
    (result,) = _set(client, joint_limits__wrist_roll_joint__has_velocity_limits="yes")
    assert not result.successful and "must be true or false" in result.reason


BAD_URDFS = [
    ("not_xml", "this is not a robot", ["not well-formed"]),
    ("bomb", '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;&a;">]><robot name="&b;"/>',
     ["DTD"]),
    ("no_tip", ARM_URDF.replace('"end_effector"', '"grapple"'), ["no link 'end_effector'", "tip link"]),
    ("floating", ARM_URDF.replace('name="elbow_pitch_joint" type="revolute"', 'name="elbow_pitch_joint" type="floating"'),
     ["'elbow_pitch_joint' is floating"]),
    ("negative_mass", ARM_URDF.replace('<mass value="24"/>', '<mass value="-24"/>', 1), ["URDF link 'boom_1'", "negative mass"]),
    ("indefinite_inertia", ARM_URDF.replace('izz="0.24"', 'izz="-0.24"', 1), ["boom_1", "not positive semi-definite"]),
    ("revolute_without_limit",
     ARM_URDF.replace('<limit lower="-2.618" upper="2.618" velocity="0.5" effort="250"/>', ''),
     ["'elbow_pitch_joint'", "needs a <limit>"]),
    ("loop", ARM_URDF.replace("</robot>", '<joint name="x" type="fixed"><parent link="boom_2"/><child link="boom_1"/>'
                                         '</joint></robot>'), ["two parents", "closed loops"]),
]


@pytest.mark.parametrize("xml, words", [b[1:] for b in BAD_URDFS], ids=[b[0] for b in BAD_URDFS])
def test_a_bad_robot_description_is_refused_and_the_node_keeps_serving(arm, xml, words):
    planner, client = arm
    before = planner.node.parameters_snapshot()
    (result,) = _set(client, robot_description=xml)
    assert not result.successful
    assert result.reason.startswith("robot_description: ")
    for word in words:
        assert word in result.reason, (word, result.reason)
    assert planner.node.parameters_snapshot() == before
    assert planner.node.get_parameter("robot_description").value == ARM_URDF
    response = planner.call(method="fixed", cost="force")
    assert response.success and list(response.trajectory.joint_names) == JOINTS, response.message


def test_a_good_robot_description_change_is_used(arm):
    """A heavier end effector in the URDF: the next plan's efforts and wrench change; then back."""
    planner, client = arm
    before = planner.call(method="fixed", cost="force")
    heavier = ARM_URDF.replace('<mass value="5"/>', '<mass value="15"/>')
    (result,) = _set(client, robot_description=heavier)
    assert result.successful, result.reason
    try:
        after = planner.call(method="fixed", cost="force")
        assert after.success, after.message
        assert after.peak_force > before.peak_force * 1.05
    finally:
        (result,) = _set(client, robot_description=ARM_URDF)
        assert result.successful, result.reason
    assert planner.call(method="fixed", cost="force").peak_force == pytest.approx(before.peak_force, rel=1e-12)


# --- refused at start ---------------------------------------------------------------------------


@pytest.mark.parametrize("overrides, pattern", [
    ({"robot_description": ARM_URDF, "joint_limits.elbow_joint.max_velocity": 1.0},
     r"joint_limits.elbow_joint.max_velocity.*no joint 'elbow_joint'"),
    ({"robot_description": ARM_URDF, "joint_limits.elbow_pitch_joint.max_velocty": 1.0},
     "unknown joint-limits field 'max_velocty'"),
    ({}, r"robot.base_link is set \('base_link'\) but robot_description is empty"),
    ({"robot_description": ARM_URDF, "robot.tip_link": "hand"}, "no link 'hand'"),
], ids=["unknown_joint", "unknown_field", "urdf_links_without_urdf", "unknown_tip"])
def test_a_bad_start_is_refused_with_the_reason(ros_context, overrides, pattern):
    from rclpy.parameter import Parameter

    from base_reaction_planner.ros.node import PlannerNode

    with pytest.raises(parameters.ConfigError, match=pattern):
        PlannerNode(context=ros_context, cli_args=["--ros-args", "--params-file", str(ARM_PARAMS)],
                    parameter_overrides=[Parameter(k, value=v) for k, v in overrides.items()])


def test_a_third_party_arm_without_acceleration_limits_says_which_joints_ran_on_a_default_bound(rig, tmp_path):
    """SO-100 (example-robot-data) with its corpus params file: the default method plans, and the response's
    message names the redundant joints that ran on the optimiser's default acceleration bound, with its value
    (speed limit 1 rad/s / (4 x 0.01 s) = 25 rad/s^2), and the end steps the summary counts."""
    from helpers import corpus

    tree = yaml.safe_load(corpus.params_path("so100").read_text())
    path = tmp_path / "so100.yaml"
    path.write_text(yaml.safe_dump({"/**": tree[NODE]}))
    planner = rig.start_planner({"robot_description": corpus.urdf_text("so100"), "wrench_publish_mode": "burst"},
                                params_file=path)
    response = planner.call(cost="force")
    assert response.success and response.executable, response.message
    assert "default acceleration bounds" in response.message, response.message
    for joint in ("wrist_flex", "wrist_roll"):
        assert f"{joint} 25 rad/s^2" in response.message
    assert "back to rest after T" in response.message
    plan, baseline = core_plan(planner.node.parameters_snapshot(), method="global", cost="force")
    assert_response_matches_plan(response, plan, baseline)
