"""Message building for the planner node: request → problem, Plan → messages.

Everything here is free of node state, so it can be tested without DDS:

* :func:`resolve_request` turns a ``PlanPointToPoint`` request plus the
  node's current configuration (its parameters and arm) and the latest
  ``joint_states`` message, if any, into a
  :class:`~base_reaction_planner.core.problem.PlanningProblem`, the method
  and the cost case, applying the rule "a zero or empty field means the
  parameter's value" and checking every field.
* :func:`joint_trajectory` and :func:`base_wrenches` build the
  ``trajectory_msgs/JointTrajectory`` and the ``geometry_msgs/WrenchStamped``
  list of a :class:`~base_reaction_planner.core.plan.Plan`.
* :func:`executability` says whether ros2_control's JointTrajectoryController
  would accept the trajectory as is, and why not.
* :func:`fill_response` fills a response from a plan and its baseline
  (:class:`~base_reaction_planner.core.planner.PlanResult`);
  :func:`error_code` maps a core error onto the service's constants.

The trajectory follows the JointTrajectoryController's rules: joint names from
the configuration, ``header.stamp`` zero ("start on receipt"), ``frame_id`` the
base frame, strictly increasing ``time_from_start`` starting at 0, positions,
velocities and accelerations of the arm's size at every point, and the
planned joint efforts (Newton–Euler of the samples) unless the
``trajectory_efforts`` parameter is false: a JointTrajectoryController
without an effort command interface rejects a trajectory with efforts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from builtin_interfaces.msg import Duration, Time
from geometry_msgs.msg import WrenchStamped
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from base_reaction_planner.core.cost import COST_CASES
from base_reaction_planner.core.errors import InvalidRequest, InvalidStartState, PlanningError
from base_reaction_planner.core.methods.registry import METHODS
from base_reaction_planner.core.plan import Plan
from base_reaction_planner.core.planner import PlanResult
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.task import POSITION, TASKS
from base_reaction_planner.core.timing.law import TIMING_LAWS
from base_reaction_planner.core.timing.timed_plan import check_timing
from base_reaction_planner.parameters import Configuration

FLOAT_EPSILON = float(np.finfo(np.float32).eps)
"""``std::numeric_limits<float>::epsilon()``: the JointTrajectoryController (Jazzy)
rejects a trajectory whose last point has a joint velocity above it."""

START_TOLERANCE = 1e-9
"""A plan's first sample within this of the start state [rad | m] is written as
the start state itself (round-off of the core's IK); farther is not executable."""

NS_PER_S = 1_000_000_000

ERROR_CONSTANTS = {
    'invalid_request': 'INVALID_REQUEST',
    'invalid_start_state': 'INVALID_START_STATE',
    'goal_unreachable': 'GOAL_UNREACHABLE',
    'infeasible_timing': 'INFEASIBLE_TIMING',
    'singular_path': 'SINGULAR_PATH',
    'unresolved_motion': 'UNRESOLVED_MOTION',
    'joint_limits': 'JOINT_LIMITS',
    'cancelled': 'CANCELLED',
}
"""``PlanningError.code`` → name of the response constant; anything else is INTERNAL_ERROR."""


def error_code(exc: BaseException, response_type) -> int:
    """The response constant for an exception raised while planning."""
    if isinstance(exc, PlanningError):
        name = ERROR_CONSTANTS.get(exc.code)
        if name is not None:
            return int(getattr(response_type, name))
    return int(response_type.INTERNAL_ERROR)


# ------------------------------------------------------------------ time


def to_nanoseconds(seconds: float) -> int:
    """Seconds rounded to the nearest nanosecond (ROS time resolution)."""
    return int(round(float(seconds) * NS_PER_S))


def duration_msg(seconds: float) -> Duration:
    ns = to_nanoseconds(seconds)
    return Duration(sec=ns // NS_PER_S, nanosec=ns % NS_PER_S)


def time_msg(nanoseconds: int) -> Time:
    ns = int(nanoseconds)
    return Time(sec=ns // NS_PER_S, nanosec=ns % NS_PER_S)


def seconds_of(stamp) -> float:
    """A builtin_interfaces Duration or Time as seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def nanoseconds_of(stamp) -> int:
    return stamp.sec * NS_PER_S + stamp.nanosec


# ------------------------------------------------------------- request


@dataclass(frozen=True)
class ResolvedRequest:
    """What a request asks for, every default filled in."""

    problem: PlanningProblem
    method: str
    cost: str
    start_source: str  # 'request', 'joint_states' or 'parameter'
    trajectory_efforts: bool = True  # fill JointTrajectoryPoint.effort


def _require_finite(name: str, values) -> None:
    values = [float(v) for v in values]
    if not all(math.isfinite(v) for v in values):
        shown = values[0] if len(values) == 1 else values
        raise InvalidRequest(f'{name} must be finite, got {shown}')


def _time_field(name: str, value: float, params: dict, unit: str) -> float:
    """A request duration/acceleration/step: 0 → the parameter, < 0 → error."""
    value = float(value)
    _require_finite(name, [value])
    if value < 0.0:
        raise InvalidRequest(
            f'{name} must be > 0 {unit} (0 means the parameter, {params[name]:g} {unit}), got {value:g}')
    return value if value > 0.0 else float(params[name])


def start_from_joint_state(msg, joint_names) -> np.ndarray:
    """Positions of ``joint_names`` from a sensor_msgs/JointState, matched by name.

    Extra joints in the message are ignored (a robot's joint_states usually
    carries more joints than one arm); a missing joint or a message whose
    names and positions differ in number is an :class:`InvalidStartState`.
    """
    names, positions = list(msg.name), list(msg.position)
    if len(names) != len(positions):
        raise InvalidStartState(
            f'the latest joint_states message is malformed: {len(names)} names but {len(positions)} positions')
    missing = [n for n in joint_names if n not in names]
    if missing:
        raise InvalidStartState(
            f"the latest joint_states message lacks {', '.join(missing)} "
            f"(it names {', '.join(names) or 'no joints'}; the arm's joints are {', '.join(joint_names)})")
    index = {n: i for i, n in enumerate(names)}
    start = np.array([positions[index[n]] for n in joint_names], dtype=float)
    if not np.all(np.isfinite(start)):
        raise InvalidStartState(f'the latest joint_states message has non-finite positions: {start.tolist()}')
    return start


UNUSED_ORIENTATIONS = ([0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
"""goal_orientation values a position request may carry: all zeros, or the message's default (the identity)."""


def _task_fields(request, params: dict) -> tuple[str, np.ndarray | None]:
    """(task, goal orientation (x, y, z, w) or None to hold the start's) of a request; "" → the parameter."""
    task = request.task or params['task']
    if task not in TASKS:
        raise InvalidRequest(f"unknown task {task!r}; known tasks: {', '.join(TASKS)}")
    o = request.goal_orientation
    quaternion = [float(o.x), float(o.y), float(o.z), float(o.w)]
    _require_finite('goal_orientation', quaternion)
    if task == POSITION:
        if quaternion not in UNUSED_ORIENTATIONS:
            raise InvalidRequest(
                f"goal_orientation {quaternion} is given but the task is 'position' (the tool point only): "
                "ask for task 'pose' to turn the tool, or leave goal_orientation all zeros")
        return task, None
    return task, (None if quaternion == UNUSED_ORIENTATIONS[0] else np.array(quaternion))


def resolve_request(request, configuration: Configuration, joint_state=None) -> ResolvedRequest:
    """The planning problem, method and cost a request asks for.

    ``configuration``: the node's parameters and arm; ``joint_state`` the
    latest sensor_msgs/JointState or ``None``. Raises
    :class:`~base_reaction_planner.core.errors.PlanningError` subclasses
    (``InvalidRequest``, ``InvalidStartState``) for bad fields.
    """
    params, names = configuration.params, configuration.chain.joint_names
    start_values = [float(v) for v in request.start_positions]
    _require_finite('start_positions', start_values or [0.0])
    goal = [float(request.goal.x), float(request.goal.y), float(request.goal.z)]
    _require_finite('goal', goal)
    duration = _time_field('duration', request.duration, params, 's')
    max_acceleration = _time_field('max_acceleration', request.max_acceleration, params, 'm/s^2')
    time_step = _time_field('time_step', request.time_step, params, 's')

    cost = request.cost or params['cost']
    if cost not in COST_CASES:
        raise InvalidRequest(f"unknown cost {cost!r}; known costs: {', '.join(COST_CASES)}")
    method = request.method or params['method']
    if method not in METHODS:
        raise InvalidRequest(f"unknown method {method!r}; known methods: {', '.join(METHODS)}")
    timing = request.timing or params['timing']
    if timing not in TIMING_LAWS:
        raise InvalidRequest(f"unknown timing {timing!r}; known timings: {', '.join(TIMING_LAWS)}")
    check_timing(method, timing)
    max_base_force = _time_field('max_base_force', request.max_base_force, params, 'N')
    max_base_moment = _time_field('max_base_moment', request.max_base_moment, params, 'N m')
    max_base_angular_momentum = _time_field('max_base_angular_momentum', request.max_base_angular_momentum, params,
                                            'N m s')
    task, goal_orientation = _task_fields(request, params)
    max_angular_acceleration = _time_field('max_angular_acceleration', request.max_angular_acceleration, params,
                                           'rad/s^2')

    if start_values:
        if len(start_values) != len(names):
            raise InvalidRequest(
                f"start_positions has {len(start_values)} values but the arm has {len(names)} joints "
                f"({', '.join(names)}); send {len(names)} values in that order, or none")
        start, source = np.array(start_values), 'request'
    elif joint_state is not None:
        start, source = start_from_joint_state(joint_state, names), 'joint_states'
    else:
        start, source = np.array(params['start_positions'], dtype=float), 'parameter'
    problem = configuration.problem(  # the bounds a request leaves 0 are the parameters' (not its own)
        start, None if goal == [0.0, 0.0, 0.0] else goal, duration=duration,
        max_acceleration=max_acceleration if request.max_acceleration else None,
        time_step=time_step, timing=timing, max_base_force=max_base_force, max_base_moment=max_base_moment,
        max_base_angular_momentum=max_base_angular_momentum, task=task,
        goal_orientation=goal_orientation,
        max_angular_acceleration=max_angular_acceleration if request.max_angular_acceleration else None)
    return ResolvedRequest(problem, method, cost, source, bool(params['trajectory_efforts']))


# ------------------------------------------------------------ messages


def executability(plan: Plan, start_positions=None) -> tuple[bool, list[str]]:
    """Whether the JointTrajectoryController would run the plan as is, and the reasons if not.

    Rules: the core's own verdict (``plan.executable``, e.g. velocity jumps of
    the ``report`` method), at rest at both ends (every joint speed at most
    :data:`FLOAT_EPSILON`), the first point at the start state.
    """
    reasons = []
    if not plan.executable:
        reasons.extend(n for n in plan.notes if 'not executable' in n)
        if not reasons:
            reasons.append(f'method {plan.method!r} marks the plan not executable')
    names = plan.joint_names
    for label, k in (('first', 0), ('last', -1)):
        speeds = np.abs(plan.velocities[k])
        j = int(np.argmax(speeds))
        if not speeds[j] <= FLOAT_EPSILON:
            reasons.append(
                f'the {label} point is not at rest: velocity of {names[j]} is {plan.velocities[k, j]:.6g}, '
                f'above float epsilon {FLOAT_EPSILON:.3g} (JointTrajectoryController rejects a moving end)')
    if start_positions is not None:
        gap = np.abs(plan.positions[0] - np.asarray(start_positions, dtype=float))
        j = int(np.argmax(gap))
        if not gap[j] <= START_TOLERANCE:
            reasons.append(f'the first point differs from the start state by {gap[j]:.3g} at {names[j]}')
    return not reasons, reasons


def joint_trajectory(plan: Plan, start_positions=None, efforts: bool = True) -> JointTrajectory:
    """The plan as a JointTrajectory for ros2_control's JointTrajectoryController.

    ``header.stamp`` is zero (the controller starts it on receipt),
    ``frame_id`` the base frame. If ``start_positions`` is given and the first
    sample is within :data:`START_TOLERANCE` of it, the first point carries the
    start state exactly. With ``efforts`` each point carries the joint efforts
    of the plan [N m | N] (what the joints exert with the base held fixed);
    without, the effort fields are empty.
    """
    msg = JointTrajectory()
    msg.header.frame_id = plan.base_frame
    msg.joint_names = list(plan.joint_names)
    positions = np.array(plan.positions, dtype=float)
    if start_positions is not None:
        start = np.asarray(start_positions, dtype=float)
        if np.all(np.abs(positions[0] - start) <= START_TOLERANCE):
            positions[0] = start
    points = []
    previous = -1
    for k, t in enumerate(plan.time):
        ns = to_nanoseconds(t)
        if ns <= previous:
            raise ValueError(f'time_from_start not strictly increasing at sample {k}: {t!r} s')
        previous = ns
        point = JointTrajectoryPoint()
        point.positions = positions[k].tolist()
        point.velocities = plan.velocities[k].tolist()
        point.accelerations = plan.accelerations[k].tolist()
        if efforts:
            point.effort = plan.joint_efforts[k].tolist()
        point.time_from_start = Duration(sec=ns // NS_PER_S, nanosec=ns % NS_PER_S)
        points.append(point)
    msg.points = points
    return msg


def base_wrenches(plan: Plan, start_ns: int = 0) -> list[WrenchStamped]:
    """One WrenchStamped per sample: force F₀, torque N₀ on the base, in the base frame.

    The stamp of sample k is ``start_ns`` + time_from_start of point k (with
    ``start_ns`` = 0 they are stamped like the trajectory, whose stamp is zero).
    """
    out = []
    for t, f, n in zip(plan.time, plan.base_force, plan.base_moment):
        msg = WrenchStamped()
        msg.header.frame_id = plan.base_frame
        msg.header.stamp = time_msg(int(start_ns) + to_nanoseconds(t))
        msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = (float(v) for v in f)
        msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = (float(v) for v in n)
        out.append(msg)
    return out


def restamp(wrenches, start_ns: int) -> list[WrenchStamped]:
    """Copies of response wrenches (stamped from zero) stamped from ``start_ns``."""
    out = []
    for w in wrenches:
        msg = WrenchStamped()
        msg.header.frame_id = w.header.frame_id
        msg.header.stamp = time_msg(int(start_ns) + nanoseconds_of(w.header.stamp))
        msg.wrench = w.wrench
        out.append(msg)
    return out


def fill_response(response, resolved: ResolvedRequest, result: PlanResult):
    """Fill a successful PlanPointToPoint response from a plan and its ``fixed`` baseline.

    A failed baseline (``result.baseline`` None; ``result.baseline_error``
    says why) leaves the baseline figures NaN.
    """
    plan, baseline, planning_time = result.plan, result.baseline, result.planning_time
    start = resolved.problem.start_positions
    response.success = True
    response.error_code = int(response.SUCCESS)
    response.trajectory = joint_trajectory(plan, start, resolved.trajectory_efforts)
    response.base_wrench = base_wrenches(plan)
    executable, reasons = executability(plan, start)
    response.executable = executable
    s = plan.summary
    response.peak_force = float(s.peak_force)
    response.peak_moment = float(s.peak_moment)
    response.rms_force = float(s.rms_force)
    response.rms_moment = float(s.rms_moment)
    response.cost_integral = float(s.cost_integral)
    response.planning_time = float(planning_time)
    response.duration = float(plan.time[-1])
    response.peak_linear_momentum = float(s.peak_linear_momentum)
    response.peak_angular_momentum = float(s.peak_angular_momentum)
    if baseline is not None:
        b = baseline.summary
        response.baseline_peak_force = float(b.peak_force)
        response.baseline_peak_moment = float(b.peak_moment)
        response.baseline_cost_integral = float(b.cost_integral)
        response.baseline_peak_linear_momentum = float(b.peak_linear_momentum)
        response.baseline_peak_angular_momentum = float(b.peak_angular_momentum)
    else:
        response.baseline_peak_force = response.baseline_peak_moment = float('nan')
        response.baseline_cost_integral = float('nan')
        response.baseline_peak_linear_momentum = response.baseline_peak_angular_momentum = float('nan')
    fill_free_floating(response, result)
    parts = [
        f'method {resolved.method}, cost {resolved.cost}, start from {resolved.start_source}: '
        f'{len(plan.time)} points over {plan.time[-1]:g} s; peak |F0| {s.peak_force:.6g} N, '
        f'peak |N0| {s.peak_moment:.6g} N m, cost integral {s.cost_integral:.6g}'
    ]
    timing = resolved.problem.settings.timing
    if timing != 'cycloid':
        parts.append(f'timing {timing}: duration {plan.time[-1]:.6g} s')
    if resolved.problem.task != POSITION:
        parts.append(pose_summary(plan))
    if baseline is not None:
        parts.append(f'baseline (fixed): peak |F0| {baseline.summary.peak_force:.6g} N, '
                     f'peak |N0| {baseline.summary.peak_moment:.6g} N m, '
                     f'cost integral {baseline.summary.cost_integral:.6g}')
    else:
        parts.append(f'baseline (fixed) failed: {result.baseline_error}')
    parts.append(momentum_summary(plan, baseline))
    if result.free_floating is not None:
        parts.append(free_floating_summary(result))
    if executable:
        parts.append('executable')
    else:
        parts.append('NOT EXECUTABLE: ' + '; '.join(reasons))
    parts.extend(n for n in plan.notes if n not in reasons)
    response.message = '. '.join(parts)
    return response


def fill_free_floating(response, result: PlanResult) -> None:
    """The free-floating prediction's figures (all zero, ``free_floating`` false, without a base body)."""
    ff = result.free_floating
    response.free_floating = ff is not None
    if ff is None:
        return
    angle, axis = ff.attitude_change
    response.base_attitude_change = angle
    response.base_attitude_axis.x, response.base_attitude_axis.y, response.base_attitude_axis.z = (float(v) for v in axis)
    response.base_position_drift = ff.position_drift
    response.tool_line_deviation = ff.max_line_deviation
    response.tool_goal_miss = ff.goal_miss
    base = result.baseline_free_floating
    response.baseline_base_attitude_change = float('nan') if base is None else base.attitude_change[0]


def momentum_summary(plan: Plan, baseline: Plan | None) -> str:
    """The momentum the base's attitude control must absorb, in words."""
    s = plan.summary
    text = f'peak |P| {s.peak_linear_momentum:.4g} N s, peak |L| {s.peak_angular_momentum:.4g} N m s (base held)'
    if baseline is not None:
        text += f' against {baseline.summary.peak_angular_momentum:.4g} N m s for the baseline'
    return text


def free_floating_summary(result: PlanResult) -> str:
    """What a free-floating base would do, in words."""
    ff = result.free_floating
    angle, axis = ff.attitude_change
    axis_text = ', '.join(f'{v:.3g}' for v in np.round(axis, 3) + 0.0)
    return (f'if the base floated free: it turns {angle:.4g} rad about [{axis_text}] and drifts '
            f'{ff.position_drift:.3g} m; the tool leaves the line by up to {ff.max_line_deviation:.3g} m and ends '
            f'{ff.goal_miss:.3g} m from the goal')


def pose_summary(plan: Plan) -> str:
    """What a pose plan did with the tool's orientation, in words."""
    problem = plan.problem
    path = problem.path_geometry()
    error = f'largest orientation error {plan.summary.max_orientation_error:.3g} rad'
    if path.angle == 0.0:
        return f'task pose: the tool holds its start orientation ({error})'
    axis = ', '.join(f'{v:.4g}' for v in np.round(path.turn / path.angle, 4) + 0.0)  # + 0.0: no "-0"
    return f'task pose: the tool turns {path.angle:.6g} rad about [{axis}] (base frame) ({error})'


def fill_error(response, exc: BaseException):
    """A failed response: success false, the error constant, what went wrong."""
    response.success = False
    response.error_code = error_code(exc, response)
    if isinstance(exc, PlanningError):
        response.message = str(exc)
    else:
        response.message = f'internal error: {type(exc).__name__}: {exc}'
    response.executable = False
    return response
