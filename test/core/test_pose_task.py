"""The pose task: the tool point on the line and the tool frame's orientation, on arms of six joints or more.

What these tests prove:

* The task's Jacobian rows and bias: J q̇ is Pinocchio's tool twist (linear
  velocity of the tool point, angular velocity of the tool frame) and J̇ q̇ its
  classical acceleration at q̈ = 0, on the shipped 7-joint arm and on the
  7-joint DH test chain (a prismatic joint: angular row 0; a rotated tool frame).
* The pose path: it starts at the start pose and ends at the goal pose, the
  orientation follows scipy's Slerp between them with the same σ = s/L as the
  point, and its twist and twist rate are the time derivatives of its
  targets (central differences).
* Plans: every method tracks the pose to 1e-9 m and 1e-9 rad at every
  sample, measured with Pinocchio's forward kinematics against a target built
  here (line + Slerp); the tool's twist and its rate from the returned q, q̇, q̈
  (Pinocchio) are the path's; the base wrench and the joint efforts equal
  Pinocchio's RNEA of the returned samples.
* The shipped 7-joint arm with the orientation held and with a turn: fixed,
  pinv and global all plan within the limits and global's ∫|F₀|² dt is no
  larger than either's; with the shoulder yaw as the one redundant joint.
* A 6-joint arm (the space arm with its shoulder yaw locked in the URDF):
  every method returns the same plan, and it is the unique motion (its twist
  is the path's).
* A turn in place (goal = start point) is timed by max_angular_acceleration:
  the tool's peak |ω̇| is that bound; below the cycloid's minimum it is
  INFEASIBLE_TIMING naming the smallest feasible value; with a line, the bound
  that binds sets the law (peak |v̇| ≤ A and peak |ω̇| ≤ α).
* Optimised timings (optimal, time_optimal) plan the pose task too.
* Errors: a pose task on the 4-joint arm, a goal orientation that is not a
  unit quaternion or not finite, an orientation with the position task, the
  wrong number of redundant joints: INVALID_REQUEST; a wrist singularity of
  the 6 × 6 J_n: SINGULAR_PATH.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation, Slerp

from base_reaction_planner.core import checks, planner
from base_reaction_planner.core.errors import InfeasibleTiming, InvalidRequest, SingularPath
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.urdf import chain_from_urdf
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import PlannerSettings
from base_reaction_planner.core.task import TaskSpace
from base_reaction_planner.core.timing.cycloid import H_STAR
from helpers.chains import seven_dof_chain
from helpers.pinocchio_oracle import PinocchioArm, pin_base_reaction, pinocchio_model
from helpers.planning_fixtures import SEVEN_REDUNDANT
from helpers.space_arm import (
    CHAIN,
    START,
    TURN,
    URDF,
    arm_plan,
    arm_problem,
    quaternion_turned,
)
from helpers.urdf_cases import CASES as URDF_CASES

ARM, ARM_START = CHAIN, START
TOOL = (0.0, 0.0, 0.15)
# The space arm with the shoulder yaw locked at 0: six joints, no redundancy left for the pose.
SIX_URDF = URDF.replace('<joint name="shoulder_yaw_joint" type="revolute">',
                        '<joint name="shoulder_yaw_joint" type="fixed">')
SIX = chain_from_urdf(SIX_URDF, "base_link", "end_effector", tool_xyz=TOOL)
SIX_START = np.delete(ARM_START, 1)
SIX_CASE = (SIX_URDF, "base_link", "end_effector", "base_link", TOOL)
TOL = 1e-9


# --- Pinocchio: the tool's pose, twist and classical acceleration -------------------------------


class Tool:
    """The tool frame of a Pinocchio model: placement ``placement`` in joint ``joint``'s frame."""

    def __init__(self, model, joint, placement, configuration=None, velocity=None, world_base=None):
        self.model, self.data = model, model.createData()
        self.joint, self.placement = joint, placement
        self.configuration = configuration or (lambda q: np.asarray(q, dtype=float))
        self.velocity = velocity or (lambda qd: np.asarray(qd, dtype=float))
        self.base = world_base or pin.SE3.Identity()

    @classmethod
    def of_urdf(cls, arm: PinocchioArm) -> "Tool":
        frame = arm.model.frames[arm.tip]
        placement = frame.placement * pin.SE3(np.eye(3), arm.tool)
        return cls(arm.model, frame.parentJoint, placement, arm.configuration, arm.velocity, arm.world_base)

    @classmethod
    def of_dh(cls, name: str) -> "Tool":
        model, placement = pinocchio_model(name)
        return cls(model, model.njoints - 1, placement)

    def states(self, q, qd=None, qdd=None):
        """(pose (4, 4), twist (6,), classical acceleration (6,)) in the base frame, one state."""
        qp = self.configuration(q)
        vp = self.velocity(np.zeros(len(q)) if qd is None else qd)
        ap = self.velocity(np.zeros(len(q)) if qdd is None else qdd)
        pin.forwardKinematics(self.model, self.data, qp, vp, ap)
        frame = pin.LOCAL_WORLD_ALIGNED
        pose = self.base.actInv(self.data.oMi[self.joint] * self.placement).homogeneous
        rot = self.base.rotation.T
        twist = pin.getFrameVelocity(self.model, self.data, self.joint, self.placement, frame)
        acc = pin.getFrameClassicalAcceleration(self.model, self.data, self.joint, self.placement, frame)
        return (pose, np.concatenate([rot @ twist.linear, rot @ twist.angular]),
                np.concatenate([rot @ acc.linear, rot @ acc.angular]))


ARM_PIN = PinocchioArm(ARM, URDF_CASES["space_arm_7dof"])
ARM_TOOL = Tool.of_urdf(ARM_PIN)
SIX_ARM = PinocchioArm(SIX, SIX_CASE)
SIX_TOOL = Tool.of_urdf(SIX_ARM)


# --- an independent target and the checks every plan gets ------------------------------------


def expected_path(problem, t, tool: Tool):
    """(positions (N, 3), rotations (N,), σ, σ̇, σ̈, R_i, R_f, r_i) of the pose path, built here from the
    problem's inputs: the start pose from Pinocchio, the line, scipy's Slerp, σ = s/L of the problem's law."""
    pose0, _, _ = tool.states(problem.start_positions)
    start, r0 = pose0[:3, 3], Rotation.from_matrix(pose0[:3, :3])
    rf = r0 if problem.goal_orientation is None else Rotation.from_quat(problem.goal_orientation)
    distance = float(np.linalg.norm(problem.goal - start))
    angle = float(np.linalg.norm((rf * r0.inv()).as_rotvec()))
    length = distance if distance > 0 else angle
    s, sd, sdd = (np.atleast_1d(x) for x in problem.path().timing.evaluate(t))
    sigma = s / length if length > 0 else np.zeros_like(s)
    slerp = Slerp([0.0, 1.0], Rotation.concatenate([r0, rf]))
    return (start + sigma[:, None] * (problem.goal - start), slerp(np.clip(sigma, 0.0, 1.0)), sigma,
            sd / (length or 1.0), sdd / (length or 1.0), r0, rf, start)


def check_plan(plan, tool: Tool, oracle=None):
    """Pose tracking, twist and rate (Pinocchio) against the independent path; wrench and efforts against RNEA."""
    problem = plan.problem
    position, rotations, _, sigma_d, sigma_dd, r0, rf, start = expected_path(problem, plan.time, tool)
    turn = (rf * r0.inv()).as_rotvec()
    worst_position = worst_angle = 0.0
    for k in range(plan.time.size):
        pose, twist, acc = tool.states(plan.positions[k], plan.velocities[k], plan.accelerations[k])
        worst_position = max(worst_position, float(np.linalg.norm(pose[:3, 3] - position[k])))
        worst_angle = max(worst_angle, float(np.linalg.norm(
            (rotations[k].inv() * Rotation.from_matrix(pose[:3, :3])).as_rotvec())))
        tangent = np.concatenate([problem.goal - start, turn])
        np.testing.assert_allclose(twist, tangent * sigma_d[k], rtol=0, atol=1e-8, err_msg=f"twist at {k}")
        np.testing.assert_allclose(acc, tangent * sigma_dd[k], rtol=0, atol=1e-7, err_msg=f"twist rate at {k}")
        if oracle is not None:
            force, moment, tau = oracle(plan.positions[k], plan.velocities[k], plan.accelerations[k])
            scale = max(1.0, float(np.max(np.abs(plan.base_moment))), float(np.max(np.abs(plan.joint_efforts))))
            assert np.max(np.abs(plan.base_force[k] - force)) <= 1e-9 * scale
            assert np.max(np.abs(plan.base_moment[k] - moment)) <= 1e-9 * scale
            assert np.max(np.abs(plan.joint_efforts[k] - tau)) <= 1e-9 * scale
    assert worst_position <= TOL, worst_position
    assert worst_angle <= TOL, worst_angle
    assert plan.summary.max_tracking_error <= TOL and plan.summary.max_orientation_error <= TOL
    np.testing.assert_allclose(plan.velocities[[0, -1]], 0.0, rtol=0, atol=1e-12)  # rest to rest


# --- the task's rows against Pinocchio ---------------------------------------------------------


@pytest.mark.parametrize("which", ["space_arm", "seven_dof_dh"])
def test_task_jacobian_and_bias_are_pinocchios_twist_and_acceleration(which):
    chain, tool = (ARM, ARM_TOOL) if which == "space_arm" else (seven_dof_chain(), Tool.of_dh("seven_dof"))
    task = TaskSpace.of("pose", chain)
    rng = np.random.default_rng(1212)
    q = rng.uniform(-np.pi, np.pi, size=(8, chain.dof))
    q[:, ~chain.is_revolute] = rng.uniform(-0.2, 0.3, size=(8, int(np.sum(~chain.is_revolute))))
    qd = rng.uniform(-1.5, 1.5, size=q.shape)
    frames = kin.chain_frames(chain, q)
    jac = task.jacobian(chain, frames)
    bias = task.bias(kin.chain_rates(chain, frames, qd))
    jdot = task.jacobian_dot(chain, q, qd)
    for k in range(q.shape[0]):
        pose, twist, acc = tool.states(q[k], qd[k])
        np.testing.assert_allclose(task.coordinates(frames)[k], np.concatenate([pose[:3, 3], pose[:3, :3].ravel()]),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(jac[k] @ qd[k], twist, rtol=0, atol=1e-12)
        np.testing.assert_allclose(bias[k], acc, rtol=0, atol=1e-11)  # J̇q̇ = the classical acceleration at q̈ = 0
        np.testing.assert_allclose(jdot[k] @ qd[k], acc, rtol=0, atol=1e-11)
    if which == "seven_dof_dh":
        assert np.all(jac[:, 3:, ~chain.is_revolute] == 0.0)  # a prismatic joint does not turn the tool


def test_the_pose_error_is_the_rotation_vector_that_closes_the_gap():
    chain = ARM
    task = TaskSpace.of("pose", chain)
    frames = kin.chain_frames(chain, ARM_START)
    pose = kin.end_effector_pose(chain, ARM_START)
    turn, shift = np.array([0.3, -0.1, 0.2]), np.array([0.01, 0.02, -0.03])
    target = np.concatenate([pose[:3, 3] + shift, (Rotation.from_rotvec(turn).as_matrix() @ pose[:3, :3]).ravel()])
    np.testing.assert_allclose(task.error(target, frames)[0], np.concatenate([shift, turn]), rtol=0, atol=1e-14)


def test_newton_closes_the_orientation_gap_even_where_the_point_is_already_there():
    """A target at the guess's own tool point but turned by 0.1 rad: IK must still turn the tool onto it."""
    resolver = arm_problem().resolver()
    non = list(resolver.split.nonredundant)
    pose = kin.end_effector_pose(ARM, ARM_START)
    turned = Rotation.from_rotvec([0.0, 0.1, 0.0]).as_matrix() @ pose[:3, :3]
    target = np.concatenate([pose[:3, 3], turned.ravel()])
    q, frames, _ = resolver.solve(0.0, target, ARM_START[[1]], ARM_START[non])
    assert resolver.task.orientation_error(target, frames)[0] <= 1e-10
    assert np.linalg.norm(frames.ee_position[0] - pose[:3, 3]) <= 1e-10
    assert np.max(np.abs(q[0] - ARM_START)) > 1e-3


# --- the path ----------------------------------------------------------------------------------


def test_the_pose_path_runs_from_start_to_goal_with_one_speed_law():
    problem = arm_problem(**TURN)
    path = problem.path()
    t = np.linspace(0.0, problem.duration, 401)
    targets, twist, rate = path.evaluate(t)
    position, rotations, sigma, _, _, r0, rf, _ = expected_path(problem, t, ARM_TOOL)
    np.testing.assert_allclose(targets[:, :3], position, rtol=0, atol=1e-14)
    np.testing.assert_allclose(targets[:, 3:].reshape(-1, 3, 3), rotations.as_matrix(), rtol=0, atol=1e-13)
    np.testing.assert_allclose(targets[0, 3:].reshape(3, 3), r0.as_matrix(), rtol=0, atol=1e-14)
    np.testing.assert_allclose(targets[-1, 3:].reshape(3, 3), rf.as_matrix(), rtol=0, atol=1e-13)
    np.testing.assert_allclose(targets[-1, :3], problem.goal, rtol=0, atol=1e-14)
    assert sigma[0] == pytest.approx(0.0, abs=1e-15) and sigma[-1] == pytest.approx(1.0, abs=1e-14)
    # twist and rate are the derivatives of the targets (central differences)
    h = 1e-6
    for tk in (0.3, 0.9, 1.6):
        before, after = path.evaluate(tk - h)[0][0], path.evaluate(tk + h)[0][0]
        linear = (after[:3] - before[:3]) / (2 * h)
        angular = Rotation.from_matrix(after[3:].reshape(3, 3) @ before[3:].reshape(3, 3).T).as_rotvec() / (2 * h)
        _, tw, rt = path.evaluate(tk)
        np.testing.assert_allclose(np.concatenate([linear, angular]), tw[0], rtol=1e-6, atol=1e-9)
        tw_minus, tw_plus = path.evaluate(tk - h)[1][0], path.evaluate(tk + h)[1][0]
        np.testing.assert_allclose((tw_plus - tw_minus) / (2 * h), rt[0], rtol=1e-5, atol=1e-7)
    # the point and the turn share σ: the angular twist is φ/D times the linear speed, at every instant
    ratio = np.linalg.norm((rf * r0.inv()).as_rotvec()) / np.linalg.norm(problem.goal - targets[0, :3])
    np.testing.assert_allclose(np.linalg.norm(twist[:, 3:], axis=1), ratio * np.linalg.norm(twist[:, :3], axis=1),
                               rtol=1e-12, atol=1e-15)
    assert np.max(np.abs(rate)) > 0


# --- plans on the 7-joint space arm ------------------------------------------------------------


def test_the_pose_task_leaves_the_shoulder_yaw_redundant():
    split = arm_problem().split()
    assert [ARM.joint_names[j] for j in split.redundant] == ["shoulder_yaw_joint"]


@pytest.mark.parametrize("move", ["hold", "turn"])
@pytest.mark.parametrize("method", ["fixed", "pinv", "global", "local"])
def test_space_arm_plans_track_the_pose_and_match_pinocchio(move, method):
    plan = arm_plan(move, method)
    assert plan.executable
    check_plan(plan, ARM_TOOL, ARM_PIN.base_reaction)
    checks.check_limits(plan)


@pytest.mark.parametrize("move", ["hold", "turn"])
def test_global_is_no_worse_than_fixed_or_pinv(move):
    j = {m: arm_plan(move, m).summary.cost_integral for m in ("fixed", "pinv", "global")}
    assert j["global"] <= min(j["fixed"], j["pinv"]) * (1 + 1e-9), j
    assert j["global"] < 0.9 * j["fixed"], j  # the one redundant joint buys something on this arm
    held = arm_plan(move, "fixed").positions[:, 1]
    assert np.all(held == ARM_START[1])  # fixed holds the shoulder yaw, global moves it
    assert np.ptp(arm_plan(move, "global").positions[:, 1]) > 1e-3


def test_report_plans_the_pose_on_the_seven_joint_test_chain():
    """``report`` (every coefficient free per step) breaks the space arm's limits, as for the position task;
    the DH test chain has none. Its q̇ jumps (not executable) but it still tracks the pose exactly."""
    chain = seven_dof_chain()
    q0 = np.full(7, 0.3)
    problem = PlanningProblem(chain, q0, kin.forward_kinematics(chain, q0) + np.array([0.0, 0.15, -0.1]), 2.0, 0.7,
                              SEVEN_REDUNDANT, PlannerSettings(), task="pose",
                              goal_orientation=quaternion_turned(chain, q0, (0.1, 0.2, -0.1)))
    tool = Tool.of_dh("seven_dof")
    for method in ("report", "local", "global"):
        plan = planner.plan(problem, method, "force")
        position, rotations, *_ = expected_path(problem, plan.time, tool)
        for k in range(plan.time.size):
            pose, _, _ = tool.states(plan.positions[k])
            assert np.linalg.norm(pose[:3, 3] - position[k]) <= TOL
            assert np.linalg.norm((rotations[k].inv() * Rotation.from_matrix(pose[:3, :3])).as_rotvec()) <= TOL
        assert plan.executable == (method != "report")
        model, _ = pinocchio_model("seven_dof")
        data = model.createData()
        force, moment, tau = pin_base_reaction(model, data, plan.positions[7], plan.velocities[7], plan.accelerations[7])
        np.testing.assert_allclose(plan.base_force[7], force, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(plan.joint_efforts[7], tau, rtol=1e-9, atol=1e-9)


# --- a 6-joint arm: the motion is unique ----------------------------------------------------------


@functools.cache
def six_plans():
    problem = arm_problem(offset=(0.1, -0.3, -0.2), turn=(0.0, 0.2, -0.15), chain=SIX, q0=SIX_START,
                          redundant_joints=())
    return {m: planner.plan(problem, m, "force") for m in planner.METHODS}


def test_six_joints_every_method_returns_the_unique_motion():
    plans = six_plans()
    fixed = plans["fixed"]
    check_plan(fixed, SIX_TOOL, SIX_ARM.base_reaction)  # the path's twist: the motion eq. (19)-(20) make unique
    for method, plan in plans.items():
        assert plan.method == method and plan.executable
        for field in ("positions", "velocities", "accelerations", "base_force", "base_moment"):
            np.testing.assert_allclose(getattr(plan, field), getattr(fixed, field), rtol=0, atol=1e-12,
                                       err_msg=f"{method} {field}")
        if method != "fixed":
            assert any("unique" in n for n in plan.notes), plan.notes


def test_six_joints_also_take_the_position_tasks_list_or_none():
    problem = arm_problem(chain=SIX, q0=SIX_START, redundant_joints=("shoulder_roll_joint", "elbow_pitch_joint",
                                                                     "wrist_roll_joint"))
    assert problem.split().redundant == ()  # the first m − 6 = 0 of the position task's m − 3


# --- turning in place, and which bound times the turn -------------------------------------------


def peak_angular_acceleration(plan, tool):
    return max(np.linalg.norm(tool.states(q, qd, qdd)[2][3:])
               for q, qd, qdd in zip(plan.positions, plan.velocities, plan.accelerations))


def test_a_turn_in_place_is_timed_by_the_angular_bound():
    start = kin.forward_kinematics(ARM, ARM_START)
    problem = arm_problem(goal=start, turn=(0.0, 0.5, 0.0), max_angular_acceleration=1.0)
    assert problem.path_parameter().unit == "rad"
    for method in ("fixed", "global"):
        plan = planner.plan(problem, method, "force")
        check_plan(plan, ARM_TOOL)
        np.testing.assert_allclose(plan.ee_position, np.tile(start, (plan.time.size, 1)), rtol=0, atol=TOL)
    peak = peak_angular_acceleration(plan, ARM_TOOL)
    law = problem.path().timing  # the cycloid peaks at the bound, or below it where the grid caps it (noted)
    assert law.max_acceleration <= 1.0 + 1e-12 and (law.capped or law.max_acceleration == pytest.approx(1.0))
    assert 0.99 * law.max_acceleration <= peak <= 1.0 + 1e-9, peak  # (between samples: within 1 %)
    assert law.capped == any("c is bounded" in note for note in plan.notes)


def test_a_turn_in_place_too_fast_for_the_bound_is_infeasible_timing():
    start = kin.forward_kinematics(ARM, ARM_START)
    angle, duration = 1.2, 2.0
    least = 4 * np.pi * angle / (H_STAR * duration**2)  # eq. (8) with (6a): the cycloid's smallest |ω̇|max
    problem = arm_problem(goal=start, turn=(0.0, 0.0, angle), max_angular_acceleration=0.9 * least)
    with pytest.raises(InfeasibleTiming, match="max_angular_acceleration") as err:
        planner.plan(problem, "fixed", "force")
    assert f"{least:.6g} rad/s^2" in str(err.value)
    plan = planner.plan(dataclasses.replace(problem, max_angular_acceleration=1.1 * least), "fixed", "force")
    assert plan.summary.max_orientation_error <= TOL


def test_with_a_line_the_binding_bound_times_the_move():
    """A big turn on a short line: the angular bound binds (|v̇| stays below A), and vice versa."""
    tight = arm_problem(offset=(0.0, 0.05, 0.0), turn=(0.0, 0.0, 0.6), max_angular_acceleration=1.0)
    plan = planner.plan(tight, "fixed", "force")
    check_plan(plan, ARM_TOOL)
    assert 0.99 <= peak_angular_acceleration(plan, ARM_TOOL) <= 1.0 + 1e-9
    assert np.max(np.linalg.norm(tight.path().evaluate(plan.time)[2][:, :3], axis=1)) < 0.1 * tight.max_acceleration
    assert "max_angular_acceleration" in tight.path_parameter().bound
    loose = dataclasses.replace(tight, max_angular_acceleration=1e3)
    assert loose.path_parameter().max_acceleration == loose.max_acceleration
    t = loose.sample_times()
    acc = loose.path().evaluate(t)[2]
    assert np.max(np.linalg.norm(acc[:, :3], axis=1)) <= loose.max_acceleration * (1 + 1e-9)


@pytest.mark.parametrize("timing", ["optimal", "time_optimal"])
def test_optimised_timings_plan_the_pose(timing):
    problem = arm_problem(**TURN, settings={"timing": timing})
    plan = planner.plan(problem, "fixed", "force")
    check_plan(plan, ARM_TOOL)
    checks.check_limits(plan)
    if timing == "optimal":
        assert plan.summary.cost_integral <= arm_plan("turn", "fixed").summary.cost_integral


def test_an_optimised_turn_in_place():
    start = kin.forward_kinematics(ARM, ARM_START)
    problem = arm_problem(goal=start, turn=(0.3, 0.0, 0.0), settings={"timing": "optimal"})
    plan = planner.plan(problem, "fixed", "force")
    check_plan(plan, ARM_TOOL)
    with pytest.raises(InfeasibleTiming, match="max_angular_acceleration 0.1 rad/s"):
        planner.plan(dataclasses.replace(problem, max_angular_acceleration=0.1), "fixed", "force")  # 4θ/T² = 0.3


# --- errors ------------------------------------------------------------------------------------


def test_pose_on_the_four_joint_arm_is_invalid():
    with pytest.raises(InvalidRequest, match="at least 6 joints"):
        PlanningProblem(ref.nasa_4dof(), np.zeros(4), np.ones(3), 2.0, 2.0, task="pose")


@pytest.mark.parametrize("quaternion, match", [
    ((0.0, 0.0, 0.5, 0.5), "not a unit quaternion"),
    ((0.0, 0.0, 0.0, 1.01), "not a unit quaternion"),
    ((np.nan, 0.0, 0.0, 1.0), "finite"),
    ((0.0, 0.0, 1.0), "4 finite numbers"),
])
def test_a_bad_goal_orientation_is_invalid(quaternion, match):
    with pytest.raises(InvalidRequest, match=match):
        arm_problem(goal_orientation=np.array(quaternion))


def test_a_nearly_unit_quaternion_is_normalised_and_zeros_hold():
    near = arm_problem(goal_orientation=np.array([0.0, 0.0, 0.7071, 0.7071]))
    assert np.linalg.norm(near.goal_orientation) == pytest.approx(1.0, abs=1e-15)
    held = arm_problem(goal_orientation=np.zeros(4))
    assert held.goal_orientation is None
    np.testing.assert_array_equal(held.goal_rotation, kin.end_effector_pose(ARM, ARM_START)[:3, :3])


def test_an_orientation_with_the_position_task_is_invalid():
    with pytest.raises(InvalidRequest, match="task is 'position'"):
        arm_problem(task="position", goal_orientation=np.array([0.0, 0.0, 0.0, 1.0]))


def test_the_wrong_number_of_redundant_joints_is_invalid():
    with pytest.raises(InvalidRequest, match="leaves 1 redundant joint"):
        arm_problem(redundant_joints=("shoulder_yaw_joint", "wrist_roll_joint"))
    with pytest.raises(InvalidRequest, match="unknown redundant joint"):
        arm_problem(redundant_joints=("no_such_joint",))


def test_a_wrist_singularity_of_the_six_by_six_jn_is_a_singular_path():
    """Wrist yaw at 90°: the wrist roll axis is parallel to the three pitch axes, J_n (6 × 6) loses rank."""
    q0 = ARM_START.copy()
    q0[5] = np.pi / 2
    with pytest.raises(SingularPath, match=r"J_n \(6x6, 6-D pose task\) is singular"):
        planner.plan(arm_problem(q0=q0, offset=(0.0, 0.1, 0.0)), "fixed", "force")
