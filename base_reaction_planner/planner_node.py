"""The ROS 2 node: planning service ``plan_point_to_point`` and the ``base_wrench`` topic.

A thin adapter around the ROS-free core (:mod:`base_reaction_planner.core`):

* service ``plan_point_to_point`` (base_reaction_planner_interfaces/srv/
  PlanPointToPoint, relative name): zero / empty request fields take the
  parameters' values; an empty ``start_positions`` takes the latest
  ``joint_states`` message (matched by joint name) if one arrived, else the
  ``start_positions`` parameter;
* subscription ``joint_states`` (sensor_msgs/JointState, sensor-data QoS, so
  reliable and best-effort publishers both match);
* topic ``base_wrench`` (geometry_msgs/WrenchStamped): the predicted base
  reaction of each successful plan, played back at the trajectory's own
  timing (``wrench_publish_mode: realtime``, stamps = plan time +
  time_from_start; a new plan stops the previous playback) or all at once
  (``burst``);
* every entry of :data:`base_reaction_planner.core.config.PARAMETERS` as a
  declared parameter with a descriptor, and for every joint of the chain the
  family ``joint_limits.<joint>.<field>`` (MoveIt's joint_limits.yaml layout;
  unset unless the params file or ``ros2 param set`` gives a value; setting
  one to "not set" removes the override); changes are validated as a whole
  (the would-be parameter set must build a chain, settings and a problem), a
  bad one is refused with the reason and the old value stays. The robot model
  is ``robot_description`` (URDF) if set, else the DH table.

Concurrency: the node runs on a MultiThreadedExecutor. The service has its own
MutuallyExclusiveCallbackGroup, so requests are **queued** and served one at a
time, in arrival order (planning is numpy-bound and holds the GIL for most of
its time; parallel service would not be faster). ``joint_states`` and the
playback timer each have their own group, so the latest joint state is taken
in, and a running playback continues, while a request is being planned.
Parameter changes are served by the node's default group; each request plans
with a consistent snapshot of the parameters taken when it starts.
"""

from __future__ import annotations

import sys
import threading
import time
import traceback
from dataclasses import dataclass

import rclpy
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from geometry_msgs.msg import WrenchStamped
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import JointState

from base_reaction_planner_interfaces.srv import PlanPointToPoint

from . import ros_conversions as conv
from .core import config, cost as cost_module, planner
from .core.errors import PlanningError
from .core.model import joint_limits
from .core.model.urdf import parse_urdf
from .core.problem import PlanningProblem
from .core.timing.planning import check_timing, cycloid_problem

SERVICE_NAME = 'plan_point_to_point'
WRENCH_TOPIC = 'base_wrench'
JOINT_STATES_TOPIC = 'joint_states'
WRENCH_QOS_DEPTH = 1000
"""History of ``base_wrench`` (reliable, volatile). A burst publishes a whole
plan at once (201 samples for the report's example): subscribers that want
every sample of a burst need a depth at least the number of samples."""
PLAYBACK_PERIOD = 0.005
"""Tick of the realtime playback timer [s]; each tick publishes every sample that is due."""

_PARAMETER_TYPES = {
    'float': ParameterType.PARAMETER_DOUBLE,
    'int': ParameterType.PARAMETER_INTEGER,
    'bool': ParameterType.PARAMETER_BOOL,
    'str': ParameterType.PARAMETER_STRING,
    'float[]': ParameterType.PARAMETER_DOUBLE_ARRAY,
    'str[]': ParameterType.PARAMETER_STRING_ARRAY,
}


def parameter_choices(spec: config.ParameterSpec) -> tuple[str, ...]:
    """Allowed values of a string parameter; ``method`` follows the core's method list."""
    if spec.name == 'method':
        return tuple(planner.METHODS)
    return tuple(spec.choices)


def parameter_descriptor(spec: config.ParameterSpec) -> ParameterDescriptor:
    """The ParameterDescriptor of one entry of ``config.PARAMETERS``."""
    descriptor = ParameterDescriptor(
        name=spec.name, type=_PARAMETER_TYPES[spec.kind], description=spec.description)
    if spec.low is not None and spec.high is not None:
        if spec.kind == 'float':
            descriptor.floating_point_range = [
                FloatingPointRange(from_value=float(spec.low), to_value=float(spec.high), step=0.0)]
        elif spec.kind == 'int':
            descriptor.integer_range = [
                IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=1)]
    constraints = []
    choices = parameter_choices(spec)
    if choices:
        each = 'each entry ' if spec.kind.endswith('[]') else ''
        constraints.append(f"{each}one of: {', '.join(choices)}")
    if spec.name.startswith('robot.') and spec.kind.endswith('[]') and spec.name != 'robot.joint_names':
        if spec.name in ('robot.base_xyz', 'robot.base_rpy', 'robot.tool_xyz', 'robot.gravity'):
            constraints.append('3 values')
        elif spec.name == 'robot.centers_of_mass':
            constraints.append('3 values per joint of robot.joint_names')
        elif spec.name == 'robot.inertias':
            constraints.append('6 values per joint of robot.joint_names')
        elif spec.name == 'robot.redundant_joints':
            constraints.append('names from robot.joint_names, (number of joints - 3) of them; task pose: '
                               '(number of joints - 6), or the first of the (number of joints - 3)')
        else:
            constraints.append('one value per joint of robot.joint_names')
    elif spec.name == 'start_positions':
        constraints.append('one value per joint of robot.joint_names')
    elif spec.name == 'goal':
        constraints.append('3 values')
    if constraints:
        descriptor.additional_constraints = '; '.join(constraints)
    return descriptor


def joint_limit_descriptor(name: str) -> ParameterDescriptor:
    """The descriptor of ``joint_limits.<joint>.<field>`` (dynamically typed: MoveIt files write ``0`` for 0.0)."""
    _, field = joint_limits.split_name(name)
    kind = 'true or false' if field in joint_limits.FLAGS else 'a number'
    return ParameterDescriptor(
        name=name, dynamic_typing=True,
        description=f'joint limit override, MoveIt joint_limits.yaml layout ({field}); not set: the model\'s limit',
        additional_constraints=f'{kind}; max_* > 0, min_position <= max_position; has_*_limits false removes the '
                               'limit; unset (ros2 param delete): the robot model\'s limit')


def model_summary(params: dict, chain) -> str:
    """One line on where the robot model comes from."""
    if params['robot_description'].strip():
        model = parse_urdf(params['robot_description'])
        source = f"URDF {model.name!r}, chain {params['robot.base_link'] or model.root} -> {params['robot.tip_link']}"
    else:
        source = 'DH table'
    return (f"robot model: {source}, {chain.dof} joints ({', '.join(chain.joint_names)}), "
            f"{chain.total_mass:g} kg, base frame {chain.base_frame}")


def validate_parameters(params: dict) -> None:
    """Check a whole parameter set; :class:`config.ConfigError` says what is wrong.

    Parameters depend on each other (the per-joint arrays on
    ``robot.joint_names``, the start on the joint limits ...), so the set is
    checked by building what a request would need from it.
    """
    for spec in config.PARAMETERS:
        config.check_value(spec.name, params[spec.name])
    chain = config.build_chain(params)
    if params['method'] not in planner.METHODS:
        raise config.ConfigError(
            f"parameter 'method' must be one of {', '.join(planner.METHODS)}, got {params['method']!r}")
    if params['cost'] not in cost_module.COST_CASES:
        raise config.ConfigError(
            f"parameter 'cost' must be one of {', '.join(cost_module.COST_CASES)}, got {params['cost']!r}")
    if len(params['goal']) != 3:
        raise config.ConfigError(f"parameter 'goal' needs 3 values, got {len(params['goal'])}")
    try:
        check_timing(params['method'], params['timing'])
    except PlanningError as exc:
        raise config.ConfigError(f"parameters 'method' and 'timing': {exc}") from None
    if len(params['start_positions']) != chain.dof:
        raise config.ConfigError(
            f"parameter 'start_positions' needs {chain.dof} values (one per joint of robot.joint_names: "
            f"{', '.join(chain.joint_names)}), got {len(params['start_positions'])}")
    try:
        PlanningProblem(chain, params['start_positions'], params['goal'], params['duration'],
                        params['max_acceleration'], tuple(params['robot.redundant_joints']),
                        config.build_settings(params), task=params['task'],
                        max_angular_acceleration=params['max_angular_acceleration']).split()
    except PlanningError as exc:
        raise config.ConfigError(str(exc)) from None


@dataclass
class _Playback:
    """A realtime playback of one plan's wrench samples."""

    messages: list
    offsets_ns: list
    start_ns: int
    index: int = 0


class PlannerNode(Node):
    """The planner node; ``kwargs`` go to :class:`rclpy.node.Node` (context, namespace, cli_args, ...)."""

    def __init__(self, node_name: str = config.NODE_NAME, **kwargs):
        super().__init__(node_name, **kwargs)
        self._params_lock = threading.Lock()
        self._state_lock = threading.Lock()
        self._playback_lock = threading.Lock()
        self._latest_joint_state = None
        self._playback: _Playback | None = None

        try:
            self._declare_parameters()
            chain = config.build_chain(self._read_parameters())
            self._declare_joint_limits(chain)
            self._check_no_unknown_overrides(chain)
            self._params = self._read_parameters()
            validate_parameters(self._params)
        except config.ConfigError:
            self.destroy_node()
            raise
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._after_set_parameters)

        self._service_group = MutuallyExclusiveCallbackGroup()
        self._joint_state_group = MutuallyExclusiveCallbackGroup()
        self._playback_group = MutuallyExclusiveCallbackGroup()
        self._wrench_publisher = self.create_publisher(
            WrenchStamped, WRENCH_TOPIC,
            QoSProfile(depth=WRENCH_QOS_DEPTH, reliability=ReliabilityPolicy.RELIABLE))
        self._joint_state_subscription = self.create_subscription(
            JointState, JOINT_STATES_TOPIC, self._on_joint_state, qos_profile_sensor_data,
            callback_group=self._joint_state_group)
        self._playback_timer = self.create_timer(
            PLAYBACK_PERIOD, self._on_playback_tick, callback_group=self._playback_group, autostart=False)
        self._service = self.create_service(
            PlanPointToPoint, SERVICE_NAME, self._serve, callback_group=self._service_group)
        self.get_logger().info(model_summary(self._params, config.build_chain(self._params)))
        self.get_logger().info(
            f"ready: service {self.resolve_service_name(SERVICE_NAME)}, topic {self.resolve_topic_name(WRENCH_TOPIC)} "
            f"({self._params['wrench_publish_mode']}), methods {', '.join(planner.METHODS)}, "
            f"default {self._params['method']}/{self._params['cost']}; requests are queued")

    # ------------------------------------------------------------ parameters

    def _declare_parameters(self) -> None:
        for spec in config.PARAMETERS:
            default = list(spec.default) if isinstance(spec.default, list) else spec.default
            try:
                self.declare_parameter(spec.name, default, parameter_descriptor(spec))
            except Exception as exc:  # rclpy's InvalidParameterTypeException / ValueException
                raise config.ConfigError(f'parameter {spec.name!r}: {exc}') from None

    def _declare_joint_limits(self, chain, use_overrides: bool = True) -> None:
        """Declare ``joint_limits.<joint>.<field>`` for each joint of ``chain`` not declared yet.

        At start a params-file value (override) is taken; later (a new chain,
        or an entry unset at run time, which rclpy undeclares) they are unset.
        """
        for joint in chain.joint_names:
            for field in joint_limits.FIELDS:
                name = f'{joint_limits.PREFIX}{joint}.{field}'
                if not self.has_parameter(name):
                    self.declare_parameter(name, None, joint_limit_descriptor(name), ignore_override=not use_overrides)

    def _check_no_unknown_overrides(self, chain) -> None:
        """A params-file key (or override) that no parameter declares is an error, not ignored."""
        overrides = getattr(self, '_parameter_overrides', {}) or {}
        unknown = sorted(name for name in overrides if not self.has_parameter(name))
        limits = [name for name in unknown if joint_limits.is_joint_limit(name)]
        if limits:
            try:
                joint, _ = joint_limits.split_name(limits[0])
            except joint_limits.JointLimitsError as exc:
                raise config.ConfigError(str(exc)) from None
            raise config.ConfigError(
                f"parameter {limits[0]!r}: the chain has no joint {joint!r} (its joints: {', '.join(chain.joint_names)})")
        if unknown:
            raise config.ConfigError(
                f"unknown parameter(s) {', '.join(unknown)} for node {self.get_fully_qualified_name()}; "
                f"known: {', '.join(spec.name for spec in config.PARAMETERS)} and "
                f"joint_limits.<joint>.<field> ({', '.join(joint_limits.FIELDS)})")

    def _read_parameters(self) -> dict:
        params = {}
        for spec in config.PARAMETERS:
            params[spec.name] = config.check_value(spec.name, self.get_parameter(spec.name).value)
        for suffix, param in self.get_parameters_by_prefix(joint_limits.PREFIX.rstrip('.')).items():
            if param.value is not None:
                name = joint_limits.PREFIX + suffix
                params[name] = config.check_value(name, param.value)
        return params

    def parameters_snapshot(self) -> dict:
        """A consistent copy of the current parameter values (flat dict)."""
        with self._params_lock:
            return {k: (list(v) if isinstance(v, list) else v) for k, v in self._params.items()}

    @staticmethod
    def _apply(params: dict, changes) -> None:
        """Put parameter changes into a flat dict; an unset joint_limits entry leaves it."""
        for param in changes:
            if param.name in config.SPECS:
                params[param.name] = config.check_value(param.name, param.value)
            elif joint_limits.is_joint_limit(param.name):
                if param.value is None:
                    params.pop(param.name, None)
                else:
                    params[param.name] = config.check_value(param.name, param.value)

    def _on_set_parameters(self, changes) -> SetParametersResult:
        candidate = self.parameters_snapshot()
        try:
            self._apply(candidate, changes)
            validate_parameters(candidate)
        except config.ConfigError as exc:
            names = ', '.join(p.name for p in changes)
            self.get_logger().warning(f'refused parameter change ({names}): {exc}')
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _after_set_parameters(self, changes) -> None:
        with self._params_lock:
            self._apply(self._params, changes)
            params = dict(self._params)
        model = {'robot_description', *config.URDF_PARAMETERS, *config.DH_TABLE_PARAMETERS}
        if any(p.name in model for p in changes):
            chain = config.build_chain(params)
            self.get_logger().info(model_summary(params, chain))
        elif any(joint_limits.is_joint_limit(p.name) and p.value is None for p in changes):
            chain = config.build_chain(params)  # an unset entry is undeclared by rclpy: declared again below
        else:
            return
        self._declare_joint_limits(chain, use_overrides=False)  # outside the lock: declaring runs the callbacks

    # ------------------------------------------------------------ joint_states

    def _on_joint_state(self, msg: JointState) -> None:
        with self._state_lock:
            self._latest_joint_state = msg

    def latest_joint_state(self) -> JointState | None:
        with self._state_lock:
            return self._latest_joint_state

    # ------------------------------------------------------------ service

    def _serve(self, request, response):
        params = self.parameters_snapshot()
        joint_state = self.latest_joint_state()
        try:
            resolved = conv.resolve_request(request, params, joint_state)
            started = time.perf_counter()
            plan = planner.plan(resolved.problem, resolved.method, resolved.cost)
            planning_time = time.perf_counter() - started
            baseline, baseline_error = plan, ''
            if resolved.method != 'fixed' or resolved.problem.settings.timing != 'cycloid':
                try:  # the cycloid `fixed` plan of the same duration, without base-wrench limits
                    baseline = planner.plan(cycloid_problem(resolved.problem, plan.time[-1]), 'fixed', resolved.cost,
                                            weights=plan.weights)
                except PlanningError as exc:
                    baseline, baseline_error = None, str(exc)
            conv.fill_response(response, resolved, plan, baseline, planning_time, baseline_error)
        except PlanningError as exc:
            conv.fill_error(response, exc)
            self.get_logger().info(f'request refused ({exc.code}): {exc}')
            return response
        except Exception as exc:  # the node keeps serving: an internal-error response
            response = PlanPointToPoint.Response()
            conv.fill_error(response, exc)
            self.get_logger().error(f'internal error while planning: {exc}\n{traceback.format_exc()}')
            return response
        self.get_logger().info(response.message)
        self._publish_wrenches(response.base_wrench, params['wrench_publish_mode'])
        return response

    # ------------------------------------------------------------ base_wrench

    def _publish_wrenches(self, wrenches, mode: str) -> None:
        """Publish a plan's wrench samples (stamped from zero) from now on.

        The playback timer is cancelled only by its own tick: cancelling it from
        this (the service's) thread races with the executor, which may already
        have taken the timer as ready, and rclpy then raises "timer is canceled"
        out of spin, which ends the node. A new plan replaces the playback under
        the lock; the next tick of the old one finds the new one, or nothing and
        cancels itself.
        """
        with self._playback_lock:
            self._playback = None  # a new plan stops the previous playback
            # taken under the lock: no sample of the old playback is stamped after it
            start_ns = self.get_clock().now().nanoseconds
            messages = conv.restamp(wrenches, start_ns)
            if mode == 'burst':
                for msg in messages:
                    self._wrench_publisher.publish(msg)
                return
            offsets = [conv.nanoseconds_of(w.header.stamp) for w in wrenches]
            self._playback = _Playback(messages, offsets, start_ns)
            self._playback_timer.reset()
        self._publish_due(from_tick=False)
        executor = self.executor
        if executor is not None:
            executor.wake()  # a reset timer is not in the executor's current wait

    def _publish_due(self, from_tick: bool) -> None:
        """Publish the samples that are due; the tick (only it) cancels the timer once none are left."""
        with self._playback_lock:
            playback = self._playback
            if playback is not None:
                elapsed = self.get_clock().now().nanoseconds - playback.start_ns
                while playback.index < len(playback.messages) and playback.offsets_ns[playback.index] <= elapsed:
                    self._wrench_publisher.publish(playback.messages[playback.index])
                    playback.index += 1
                if playback.index >= len(playback.messages):
                    self._playback = None
            if self._playback is None and from_tick:
                self._playback_timer.cancel()

    def _on_playback_tick(self) -> None:
        self._publish_due(from_tick=True)

    def playback_active(self) -> bool:
        with self._playback_lock:
            return self._playback is not None


def main(args=None) -> int:
    """Console script ``planner_node``: spin the node until Ctrl-C / shutdown."""
    rclpy.init(args=args)
    node = None
    executor = None
    try:
        try:
            node = PlannerNode()
        except config.ConfigError as exc:
            get_logger(config.NODE_NAME).error(f'cannot start: {exc}')
            return 1
        executor = MultiThreadedExecutor()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if executor is not None:
            executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
