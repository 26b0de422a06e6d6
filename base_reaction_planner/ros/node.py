"""The ROS 2 node: planning service and action ``plan_point_to_point``, the ``base_wrench`` topic, execution.

A thin adapter around the ROS-free core (:mod:`base_reaction_planner.core`):

* service ``plan_point_to_point`` (base_reaction_planner_interfaces/srv/
  PlanPointToPoint, relative name): zero / empty request fields take the
  parameters' values; an empty ``start_positions`` takes the latest
  ``joint_states`` message (matched by joint name) if one arrived, else the
  ``start_positions`` parameter;
* action ``plan_point_to_point`` (base_reaction_planner_interfaces/action/
  PlanPointToPoint): the service's request as goal, its response (plus
  ``execution``) as result, feedback while planning, cancel
  (:mod:`base_reaction_planner.ros.plan_action`);
* request field ``execute`` and service ``execute_last_plan``: the plan to the
  arm's controller (``controller.*``; :mod:`base_reaction_planner.ros.execution`),
  what became of it on ``~/execution_result``;
* topic ``~/plan_markers`` (visualization_msgs/MarkerArray, transient local): the
  last plan for RViz (:mod:`base_reaction_planner.ros.markers`);
* subscription ``joint_states`` (sensor_msgs/JointState, sensor-data QoS, so
  reliable and best-effort publishers both match);
* topic ``base_wrench`` (geometry_msgs/WrenchStamped): the predicted base
  reaction of each successful plan, played back at the trajectory's own
  timing (``wrench_publish_mode: realtime``, stamps = plan time +
  time_from_start; a new plan stops the previous playback) or all at once
  (``burst``);
* every entry of the parameter table (:mod:`base_reaction_planner.parameters.schema`)
  as a declared parameter with a descriptor, and for every joint of the chain the
  family ``joint_limits.<joint>.<field>`` (MoveIt's joint_limits.yaml layout;
  unset unless the params file or ``ros2 param set`` gives a value; setting
  one to "not set" removes the override); changes are validated as a whole
  (the would-be parameter set must build a chain, settings and a problem), a
  bad one is refused with the reason and the old value stays. Values as the ROS 2
  tools deliver them (``ros2 param load`` / ``set`` re-parse a value's text:
  ``1e-10`` comes as a string, a dumped ``null`` as 'None'; rcl reads a ``null``
  at start-up as 'null') are first put back in their kind
  (:mod:`base_reaction_planner.parameters.cli_values`), so what ``ros2 param
  dump`` writes loads back, at run time and as ``--params-file``. The robot model
  is ``robot_description`` (URDF) if set, else the DH table; it is built when
  the model's parameters change, not per request.

Concurrency: the node runs on a MultiThreadedExecutor (:data:`EXECUTOR_THREADS`).
The services have their own MutuallyExclusiveCallbackGroup and share one planner
with the action's goals, so requests are **queued** and served one at a
time, in arrival order (planning is numpy-bound and holds the GIL for most of
its time; parallel service would not be faster). ``joint_states`` and the
playback timer each have their own group, so the latest joint state is taken
in, and a running playback continues, while a request is being planned.
Parameter changes are served by the node's default group; each request plans
with the configuration (parameters and arm) in force when it starts.

Shutdown (``planner_node`` on SIGINT or SIGTERM, e.g. Ctrl-C or ``ros2 launch``
stopping it): the node stops serving (:meth:`PlannerNode.stop_serving`): the
running plan is cancelled (:mod:`base_reaction_planner.core.cancellation`) and
answered ``CANCELLED``, "node shutting down: the plan was cancelled", a request
taken after that is answered at once the same way ("... the request was not
planned"); then the executor, the node and the ROS context are shut down, in
that order, and the process exits 0, within about a second of the signal.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
import traceback
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass

import rclpy
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from base_reaction_planner import parameters
from base_reaction_planner.core import cancellation, planner, progress
from base_reaction_planner.core.errors import PlanningCancelled, PlanningError
from base_reaction_planner.core.model import joint_limits
from base_reaction_planner.core.warm_up import warm_up
from base_reaction_planner.ros import conversions as conv
from base_reaction_planner.ros import execution, markers
from base_reaction_planner.ros.parameter_declarations import (
    joint_limit_descriptor,
    parameter_descriptor,
    retyped,
)
from base_reaction_planner.ros.plan_action import PlanActionServer
from base_reaction_planner_interfaces.msg import ExecutionResult
from base_reaction_planner_interfaces.srv import ExecuteLastPlan, PlanPointToPoint

SERVICE_NAME = 'plan_point_to_point'
WRENCH_TOPIC = 'base_wrench'
JOINT_STATES_TOPIC = 'joint_states'
WRENCH_QOS_DEPTH = 1000
"""History of ``base_wrench`` (reliable, volatile). A burst publishes a whole
plan at once (201 samples for the report's example): subscribers that want
every sample of a burst need a depth at least the number of samples."""
PLAYBACK_PERIOD = 0.005
"""Tick of the realtime playback timer [s]; each tick publishes every sample that is due."""
SHUTDOWN_GRACE = 2.0
"""Seconds a shutdown gives the running plan to stop and its answer to be handed to rclpy."""
SHUTDOWN_DRAIN = 0.1
"""After that, the executor spins on until no request was answered for this long [s] (at most
:data:`SHUTDOWN_GRACE` more): the answers leave, and requests already received are answered."""
CANCELLED_PLAN = 'node shutting down: the plan was cancelled'
CANCELLED_REQUEST = 'node shutting down: the request was not planned'
EXECUTE_SERVICE = 'execute_last_plan'
MARKERS_TOPIC = '~/plan_markers'
EXECUTION_TOPIC = '~/execution_result'
EXECUTOR_THREADS = 4
"""Worker threads of the node's MultiThreadedExecutor: a service request and an action goal may each hold one
for a whole plan (and its execution) while joint_states, the playback, cancel requests and the controller's
answers are served by the others. rclpy's default is the number of cores (2 here)."""


@dataclass(frozen=True)
class _LastPlan:
    """The latest successful plan, for ``execute_last_plan``."""

    trajectory: object  # trajectory_msgs/JointTrajectory
    executable: bool
    reasons: str  # why not executable ('' if it is)


@dataclass
class _Playback:
    """A realtime playback of one plan's wrench samples."""

    messages: list
    offsets_ns: list
    start_ns: int
    index: int = 0


class PlannerNode(Node):
    """The planner node; ``kwargs`` go to :class:`rclpy.node.Node` (context, namespace, cli_args, ...)."""

    def __init__(self, node_name: str = parameters.NODE_NAME, **kwargs):
        super().__init__(node_name, **kwargs)
        self._configuration_lock = threading.Lock()
        self._state_lock = threading.Lock()
        self._playback_lock = threading.Lock()
        self._latest_joint_state = None
        self._playback: _Playback | None = None
        self._requests = threading.Condition()  # guards the two below
        self._running: set[cancellation.CancellationToken] = set()  # one per request being served
        self._answered = 0  # requests served so far
        self._stopping = False
        self._planning_lock = threading.Lock()  # one plan (and its execution) at a time: service and action
        self._last_plan: _LastPlan | None = None

        self._candidate: parameters.Configuration | None = None  # checked by the last parameter change
        self._retype_overrides()
        try:
            self._declare_parameters()
            chain = parameters.build_chain(self._read_parameters())
            self._declare_joint_limits(chain)
            self._check_no_unknown_overrides(chain)
            # built again: the joint_limits.* overrides, declared above, now apply
            self._configuration = parameters.Configuration.from_parameters(self._read_parameters()).check_defaults()
        except parameters.ConfigError:
            self.destroy_node()
            raise
        self.add_pre_set_parameters_callback(self._before_set_parameters)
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
        self._warm_up_thread = threading.Thread(target=self._warm_up, name='warm_up', daemon=True)
        self._warm_up_thread.start()
        self._markers_publisher = self.create_publisher(
            MarkerArray, MARKERS_TOPIC,
            QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self._execution = execution.TrajectoryExecution(
            self, self.create_publisher(ExecutionResult, EXECUTION_TOPIC,
                                        QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)))
        self._execute_service = self.create_service(
            ExecuteLastPlan, EXECUTE_SERVICE, self._serve_execute_last_plan, callback_group=self._service_group)
        self._plan_action = PlanActionServer(self, self.handle_request, lambda: self.configuration().params['method'])
        params = self._configuration.params
        self.get_logger().info(parameters.model_summary(params, self._configuration.chain))
        self.get_logger().info(
            f"ready: service {self.resolve_service_name(SERVICE_NAME)}, topic {self.resolve_topic_name(WRENCH_TOPIC)} "
            f"({params['wrench_publish_mode']}), methods {', '.join(planner.METHODS)}, "
            f"default {params['method']}/{params['cost']}; requests are queued")
        self._log_execution_setup(params)

    def kernels_loaded(self, timeout: float | None = None) -> bool:
        """Whether the background loading of the compiled kernels has ended (waiting up to ``timeout`` s)."""
        self._warm_up_thread.join(timeout)
        return not self._warm_up_thread.is_alive()

    def _warm_up(self) -> None:
        """Load the compiled kernels (core.warm_up) in the background, so that the first request does not."""
        try:
            seconds = warm_up()
            if seconds:
                self.get_logger().debug(f'compiled kernels loaded in {seconds:.2f} s')
        except Exception as exc:  # noqa: BLE001 - never fatal: the first request then loads them itself
            try:
                self.get_logger().warning(f'loading the compiled kernels failed: {exc}')
            except Exception:  # noqa: BLE001 - the node may be gone already
                pass

    # ------------------------------------------------------------ parameters

    def _retype_overrides(self) -> None:
        """Start-up values (params files, ``-p``) as their parameters' kinds: rcl reads a dumped ``null`` as the
        string 'null' (a ``joint_limits.*`` entry not set), ``-p duration:=2`` as an integer (a float)."""
        overrides = getattr(self, '_parameter_overrides', None)
        if overrides:
            for name, parameter in list(overrides.items()):
                overrides[name] = retyped(parameter)

    def _declare_parameters(self) -> None:
        for spec in parameters.PARAMETERS:
            default = list(spec.default) if isinstance(spec.default, list) else spec.default
            try:
                self.declare_parameter(spec.name, default, parameter_descriptor(spec))
            except Exception as exc:  # rclpy's InvalidParameterTypeException / ValueException
                raise parameters.ConfigError(f'parameter {spec.name!r}: {exc}') from None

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
        unknown = sorted(name for name, parameter in overrides.items() if not self.has_parameter(name)
                         and not (joint_limits.is_joint_limit(name) and parameter.value is None))  # not set: nothing
        limits = [name for name in unknown if joint_limits.is_joint_limit(name)]
        if limits:
            try:
                joint, _ = joint_limits.split_name(limits[0])
            except joint_limits.JointLimitsError as exc:
                raise parameters.ConfigError(str(exc)) from None
            raise parameters.ConfigError(
                f"parameter {limits[0]!r}: the chain has no joint {joint!r} (its joints: {', '.join(chain.joint_names)})")
        if unknown:
            raise parameters.ConfigError(
                f"unknown parameter(s) {', '.join(unknown)} for node {self.get_fully_qualified_name()}; "
                f"known: {', '.join(spec.name for spec in parameters.PARAMETERS)} and "
                f"joint_limits.<joint>.<field> ({', '.join(joint_limits.FIELDS)})")

    def _read_parameters(self) -> dict:
        params = {}
        for spec in parameters.PARAMETERS:
            params[spec.name] = parameters.check_value(spec.name, self.get_parameter(spec.name).value)
        for suffix, param in self.get_parameters_by_prefix(joint_limits.PREFIX.rstrip('.')).items():
            if param.value is not None:
                name = joint_limits.PREFIX + suffix
                params[name] = parameters.check_value(name, param.value)
        return params

    def configuration(self) -> parameters.Configuration:
        """The parameters and arm in force (immutable: a change replaces it)."""
        with self._configuration_lock:
            return self._configuration

    def parameters_snapshot(self) -> dict:
        """A copy of the current parameter values (flat dict)."""
        return {k: (list(v) if isinstance(v, list) else v) for k, v in self.configuration().params.items()}

    @staticmethod
    def _apply(params: dict, changes) -> None:
        """Put parameter changes into a flat dict; an unset joint_limits entry leaves it."""
        for param in changes:
            if param.name in parameters.SPECS:
                params[param.name] = parameters.check_value(param.name, param.value)
            elif joint_limits.is_joint_limit(param.name):
                if param.value is None:
                    params.pop(param.name, None)
                else:
                    params[param.name] = parameters.check_value(param.name, param.value)

    def _before_set_parameters(self, changes) -> list:
        """Changes as the ROS 2 tools meant them, before rclpy checks their types (every set from outside).

        ``ros2 param load`` / ``set`` re-parse values as text: ``1e-10`` (a
        dumped float) arrives as a string, a dumped null as 'None'
        (:func:`~base_reaction_planner.ros.parameter_declarations.retyped`). And the
        ``joint_limits.*`` entries of the arm the changes build are declared, so that
        one atomic set can carry a new arm with its limits; entries of joints it
        lacks stay undeclared (rclpy refuses them). If the changes build no arm,
        those entries are left out: the set is refused for the arm's reason.
        """
        changes = [retyped(p) for p in changes]
        new = [p.name for p in changes
               if joint_limits.is_joint_limit(p.name) and p.value is not None and not self.has_parameter(p.name)]
        if not new:
            return changes
        joints = self._joints_after(changes)
        if joints is None:
            return [p for p in changes if p.name not in new]
        for name in new:
            try:
                joint, _ = joint_limits.split_name(name)
            except joint_limits.JointLimitsError:
                continue
            if joint in joints:
                self.declare_parameter(name, None, joint_limit_descriptor(name), ignore_override=True)
        return changes

    def _joints_after(self, changes) -> tuple[str, ...] | None:
        """The joints of the arm the model entries among ``changes`` build; None if they build none."""
        params = self.parameters_snapshot()
        model = [p for p in changes if p.name in parameters.MODEL_PARAMETERS]
        try:
            self._apply(params, model)
            return parameters.build_chain({k: v for k, v in params.items()
                                           if not joint_limits.is_joint_limit(k)}).joint_names
        except parameters.ConfigError:
            return None

    def _on_set_parameters(self, changes) -> SetParametersResult:
        """Check the parameter set the changes would make (the arm rebuilt only if a model entry changes)."""
        current = self.configuration()
        params = self.parameters_snapshot()
        try:
            self._apply(params, changes)
            self._candidate = current.with_parameters(params).check_defaults()
        except parameters.ConfigError as exc:
            names = ', '.join(p.name for p in changes)
            self.get_logger().warning(f'refused parameter change ({names}): {exc}')
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _after_set_parameters(self, changes) -> None:
        """Put the changed configuration in force (the one checked by :meth:`_on_set_parameters`)."""
        current = self.configuration()
        params = self.parameters_snapshot()
        self._apply(params, changes)
        candidate, self._candidate = self._candidate, None
        if candidate is None or candidate.params != params:
            candidate = current.with_parameters(params)
        with self._configuration_lock:
            self._configuration = candidate
        if candidate.chain is not current.chain:
            self.get_logger().info(parameters.model_summary(params, candidate.chain))
            self._undeclare_joint_limits_of_other_joints(candidate.chain)
        elif not any(joint_limits.is_joint_limit(p.name) and p.value is None for p in changes):
            return  # an unset entry is undeclared by rclpy: declared again below
        self._declare_joint_limits(candidate.chain, use_overrides=False)  # declaring runs the callbacks

    def _undeclare_joint_limits_of_other_joints(self, chain) -> None:
        """Unset ``joint_limits.*`` entries of joints ``chain`` lacks (the previous arm's) are no parameters of it."""
        for suffix, param in self.get_parameters_by_prefix(joint_limits.PREFIX.rstrip('.')).items():
            name = joint_limits.PREFIX + suffix
            if param.value is None and joint_limits.split_name(name)[0] not in chain.joint_names:
                self.undeclare_parameter(name)

    # ------------------------------------------------------------ joint_states

    def _on_joint_state(self, msg: JointState) -> None:
        with self._state_lock:
            self._latest_joint_state = msg

    def latest_joint_state(self) -> JointState | None:
        with self._state_lock:
            return self._latest_joint_state

    # ------------------------------------------------------------ service

    def _serve(self, request, response):
        return self.handle_request(request, response)[0]

    @contextmanager
    def _request_scope(self, token: cancellation.CancellationToken | None = None):
        """A request being served: its token is cancelled by :meth:`stop_serving`, and it counts as answered after."""
        token = token or cancellation.CancellationToken()
        with self._requests:
            if self._stopping:
                token.cancel(CANCELLED_REQUEST)
            self._running.add(token)
        try:
            yield token
        finally:
            with self._requests:
                self._running.discard(token)
                self._answered += 1
                self._requests.notify_all()

    def handle_request(self, request, response, token: cancellation.CancellationToken | None = None,
                       listener: progress.Listener | None = None):
        """Plan one PlanPointToPoint request (service or action goal) and, with ``execute``, send the plan;
        (the response, the ExecutionResult). One at a time; ``listener`` hears the core's progress."""
        with self._request_scope(token) as token, self._planning_lock:
            response = self._plan(request, response, token, listener)
            if not request.execute:
                return response, ExecutionResult()
            if response.success:
                last = self._last_plan
                result = self._execute(last.trajectory, last.executable, last.reasons, token)
            else:
                result = self._execute(None, False, f'the request was not planned: error_code {response.error_code}',
                                       token)
            response.message = f'{response.message}. {execution.describe(result)}'
            return response, result

    def _serve_execute_last_plan(self, _request, response):
        with self._request_scope() as token, self._planning_lock:
            last = self._last_plan
            if last is None:
                result = execution.outcome(ExecutionResult.NO_PLAN,
                                           'nothing to execute: no plan has succeeded on this node yet')
            else:
                result = self._execute(last.trajectory, last.executable, last.reasons, token)
        response.execution = result
        response.success = execution.succeeded(result)
        response.message = result.message
        return response

    def _execute(self, trajectory, executable: bool, reasons: str, token) -> ExecutionResult:
        settings = execution.ControllerSettings.from_params(self.configuration().params)
        result = self._execution.execute(trajectory, executable, reasons, settings, self.latest_joint_state(), token)
        if execution.succeeded(result):  # (rclpy: one severity per call site)
            self.get_logger().info(execution.describe(result))
        else:
            self.get_logger().warning(execution.describe(result))
        return result

    def _log_execution_setup(self, params: dict) -> None:
        settings = execution.ControllerSettings.from_params(params)
        if not settings.name:
            return
        interface, note = self._execution.interface(settings)
        self.get_logger().info(f'execution: controller {settings.name!r} over the {interface}'
                               + (f' ({note})' if note else ''))
        if note:
            self.get_logger().warning(note)

    def requests_in_progress(self) -> int:
        """How many requests (service calls, action goals) are being served or waiting for the planner now."""
        with self._requests:
            return len(self._running)

    def requests_answered(self) -> int:
        """How many requests were served since the node started."""
        with self._requests:
            return self._answered

    def stop_serving(self, timeout: float = SHUTDOWN_GRACE) -> bool:
        """Cancel the running plan and refuse new requests (CANCELLED, "node shutting down ...").

        Returns once the running request's answer is handed to rclpy (its
        callback returned and rclpy sent the response), True; False if that
        did not happen within ``timeout`` seconds. Not undone: the node is
        going away.
        """
        deadline = time.monotonic() + timeout
        with self._requests:
            self._stopping = True
            for token in self._running:
                token.cancel(CANCELLED_PLAN)
        self._execution.cancel_all()
        with self._requests:
            if not self._requests.wait_for(lambda: not self._running, timeout):
                return False
        # rclpy sends the response after the callback returned, and only then frees the callback group
        while not self._service_group.can_execute(self._service):
            if time.monotonic() > deadline:
                return False
            time.sleep(0.002)
        return True

    def _plan(self, request, response, token: cancellation.CancellationToken, listener=None):
        configuration = self.configuration()
        joint_state = self.latest_joint_state()
        try:
            token.check()
            with cancellation.scope(token), progress.listening(listener) if listener else nullcontext():
                resolved = conv.resolve_request(request, configuration, joint_state)
                result = planner.plan_with_baseline(resolved.problem, resolved.method, resolved.cost,
                                                    configuration.base_body())
            conv.fill_response(response, resolved, result)
            executable, reasons = conv.executability(result.plan, resolved.problem.start_positions)
            self._last_plan = _LastPlan(response.trajectory, executable, '; '.join(reasons))
        except PlanningCancelled as exc:
            conv.fill_error(response, exc)
            self.get_logger().info(f'request cancelled: {exc}')
            return response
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
        self._publish_wrenches(response.base_wrench, configuration.params['wrench_publish_mode'])
        self._markers_publisher.publish(markers.plan_markers(
            result.plan, result.baseline.summary if result.baseline is not None else None,
            markers.MarkerSettings.from_params(configuration.params)))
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
            if mode == 'burst':
                for msg in conv.restamp(wrenches, start_ns):
                    self._wrench_publisher.publish(msg)
                return
            offsets = [conv.nanoseconds_of(w.header.stamp) for w in wrenches]
            self._playback = _Playback(list(wrenches), offsets, start_ns)  # each stamped when it is due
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
                    self._wrench_publisher.publish(conv.restamp([playback.messages[playback.index]],
                                                                playback.start_ns)[0])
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
    """Console script ``planner_node``: serve until SIGINT / SIGTERM, then stop in order (module doc).

    The node, not rclpy, handles both signals, so the context stays valid
    while the node winds down (the answer to the cancelled request can still
    be sent, rosout still works) and a second signal (``ros2 launch``
    forwards Ctrl-C to a process that the terminal has already sent it to)
    changes nothing. 0 after a signal or an external shutdown; 1 if the node
    cannot start, the executor failed, or the running plan did not stop
    within :data:`SHUTDOWN_GRACE` (then the process ends at once, without
    waiting for it).
    """
    stop = threading.Event()
    previous = {}
    if threading.current_thread() is threading.main_thread():
        previous = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        return _serve_until(stop)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _drain(node: PlannerNode) -> bool:
    """Spin on (the executor's thread does) until no request was answered for SHUTDOWN_DRAIN s; False if one
    taken meanwhile was still not answered after SHUTDOWN_GRACE s."""
    deadline = time.monotonic() + SHUTDOWN_GRACE
    answered = node.requests_answered()
    while True:
        time.sleep(SHUTDOWN_DRAIN)
        if node.requests_answered() == answered and node.requests_in_progress() == 0:
            return True
        if not node.stop_serving(max(deadline - time.monotonic(), 0.0)):
            return False
        answered = node.requests_answered()


def _serve_until(stop: threading.Event) -> int:
    logger = get_logger(parameters.NODE_NAME)
    node = None
    executor = None
    spinner = None
    failure: list[BaseException] = []

    def spin():
        try:
            executor.spin()
        except ExternalShutdownException:
            pass
        except BaseException as exc:  # noqa: BLE001 - reported by the main thread
            failure.append(exc)

    try:
        started = time.monotonic()
        if not stop.is_set() and warm_up() > 0.0:  # the first plan would load them: not cancellable
            logger.info(f'compiled kernels loaded ({time.monotonic() - started:.2f} s)')
        if stop.is_set():
            return 0
        try:
            node = PlannerNode()
        except parameters.ConfigError as exc:
            logger.error(f'cannot start: {exc}')
            return 1
        logger = node.get_logger()
        executor = MultiThreadedExecutor(num_threads=EXECUTOR_THREADS)
        executor.add_node(node)
        spinner = threading.Thread(target=spin, name='executor', daemon=True)
        spinner.start()
        while not stop.wait(0.25) and spinner.is_alive():
            pass
        if not stop.is_set():  # the executor ended by itself: the context was shut down, or it failed
            if failure:
                exc = failure[0]
                logger.error('executor failed: ' + ''.join(traceback.format_exception(exc)).rstrip())
                return 1
            return 0
        logger.info('shutting down: stop serving, cancel the running plan')
        if not node.stop_serving(SHUTDOWN_GRACE) or not _drain(node):
            logger.error(f'the running plan did not stop within {SHUTDOWN_GRACE:g} s: exiting without answering it')
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(1)  # the plan's worker thread would keep the interpreter alive until the plan ends
        return 0
    finally:
        if executor is not None:
            executor.shutdown()
        if spinner is not None:
            spinner.join(SHUTDOWN_GRACE)  # out of its wait set before the node goes (else: std::terminate)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
