"""Handing a planned trajectory to the arm's controller (the ``controller.*`` parameters).

Two interfaces of ros2_control's JointTrajectoryController:

* ``action``: a ``control_msgs/action/FollowJointTrajectory`` goal on
  ``<controller.name>/follow_joint_trajectory`` with the goal tolerances of the
  parameters; the call waits for the controller's result up to the
  trajectory's duration + ``controller.goal_time_tolerance`` +
  ``controller.result_timeout`` and reports its result code and error string;
  a goal that outlives that is reported ``ACCEPTED`` and its result is
  published on ``~/execution_result`` when it comes. control_msgs is a normal
  ROS install's package but not among the PyPI wheels: where it cannot be
  imported the topic is used, and the outcome says so.
* ``topic``: the trajectory published once on ``<controller.name>/joint_trajectory``
  (reliable); no result comes back on that interface (``SENT``).

Nothing is sent when the plan is not executable, when ``controller.name`` is
empty, when the plan's first point differs from the latest ``joint_states``
by more than ``controller.start_tolerance`` (or no joint_states message named
the arm's joints), or when nobody serves the controller's action or
subscribes to its topic within ``controller.connect_timeout``: the outcome
(``base_reaction_planner_interfaces/msg/ExecutionResult``) says why. A running
goal is cancelled when the node shuts down (:meth:`TrajectoryExecution.cancel_all`)
or when the request that sent it is cancelled. Names resolve like any relative
ROS name: in the node's namespace (``/`` for a node started plainly).
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.qos import QoSProfile, ReliabilityPolicy
from trajectory_msgs.msg import JointTrajectory

from base_reaction_planner.core import cancellation
from base_reaction_planner.core.errors import InvalidStartState
from base_reaction_planner.parameters.schema import CONTROLLER_INTERFACES
from base_reaction_planner.ros import conversions as conv
from base_reaction_planner_interfaces.msg import ExecutionResult

ACTION, TOPIC = CONTROLLER_INTERFACES
ACTION_SUFFIX = 'follow_joint_trajectory'
TOPIC_SUFFIX = 'joint_trajectory'
CANCEL_WAIT = 1.0
"""Seconds a cancelled execution waits for the controller to confirm the cancel."""
POLL = 0.01
"""Seconds between two looks at a pending future / subscription count."""
SUCCEEDED_STATUS = 4  # action_msgs/GoalStatus.STATUS_SUCCEEDED
CANCELED_STATUS = 5  # action_msgs/GoalStatus.STATUS_CANCELED


def follow_joint_trajectory_type():
    """control_msgs/action/FollowJointTrajectory, or None where control_msgs cannot be imported."""
    try:
        from control_msgs.action import FollowJointTrajectory
    except ImportError:
        return None
    return FollowJointTrajectory


@dataclass(frozen=True)
class ControllerSettings:
    """The ``controller.*`` parameters (:mod:`base_reaction_planner.parameters.schema`)."""

    name: str = ''
    interface: str = ACTION
    start_tolerance: float = 0.01  # [rad | m]
    connect_timeout: float = 2.0  # [s]
    result_timeout: float = 5.0  # [s]
    goal_time_tolerance: float = 0.0  # [s], 0: the controller's
    goal_position_tolerance: float = 0.0  # [rad | m], 0: the controller's
    goal_velocity_tolerance: float = 0.0  # [rad/s | m/s], 0: the controller's

    @classmethod
    def from_params(cls, params: dict) -> 'ControllerSettings':
        return cls(**{field: params[f'controller.{field}'] for field in cls.__dataclass_fields__})


def outcome(code: int, message: str, controller: str = '', interface: str = '', error_code: int = 0,
            error_string: str = '') -> ExecutionResult:
    return ExecutionResult(code=int(code), message=message, controller=controller, interface=interface,
                           controller_error_code=int(error_code), controller_error_string=error_string)


def start_mismatch(trajectory: JointTrajectory, joint_state, tolerance: float) -> str | None:
    """Why ``trajectory`` may not start from the arm's state in ``joint_state`` (sensor_msgs/JointState), or None.

    Its first point must be within ``tolerance`` of the state, joint by joint
    (matched by name; extra joints in the message are ignored).
    """
    if joint_state is None:
        return ('no joint_states message has arrived: the plan\'s start cannot be checked against the arm '
                '(a controller\'s joint_state_broadcaster publishes them)')
    names = list(trajectory.joint_names)
    try:
        current = conv.start_from_joint_state(joint_state, names)
    except InvalidStartState as exc:
        return str(exc)
    start = list(trajectory.points[0].positions)
    deviations = [abs(a - b) for a, b in zip(start, current)]
    worst = max(range(len(names)), key=deviations.__getitem__)
    if not deviations[worst] <= tolerance:  # NaN too
        return (f'the plan starts {deviations[worst]:.6g} away from the latest joint_states at {names[worst]} '
                f'(planned {start[worst]:.6g}, now {current[worst]:.6g}); controller.start_tolerance is '
                f'{tolerance:g}: plan again from the current state')
    return None


def trajectory_duration(trajectory: JointTrajectory) -> float:
    """time_from_start of the last point [s]."""
    return conv.seconds_of(trajectory.points[-1].time_from_start) if trajectory.points else 0.0


def follow_goal(action_type, trajectory: JointTrajectory, settings: ControllerSettings):
    """The FollowJointTrajectory goal: the trajectory, the parameters' goal tolerances (none given: the controller's)."""
    from control_msgs.msg import JointTolerance

    goal = action_type.Goal()
    goal.trajectory = trajectory
    if settings.goal_position_tolerance > 0.0 or settings.goal_velocity_tolerance > 0.0:
        goal.goal_tolerance = [
            JointTolerance(name=name, position=float(settings.goal_position_tolerance),
                           velocity=float(settings.goal_velocity_tolerance), acceleration=0.0)
            for name in trajectory.joint_names]
    goal.goal_time_tolerance = conv.duration_msg(settings.goal_time_tolerance)
    return goal


def _why_cancelled(token: cancellation.CancellationToken | None) -> str:
    return token.reason if token is not None and token.cancelled else 'the node is shutting down'


def _wait(future, timeout: float, token: cancellation.CancellationToken | None) -> bool:
    """Wait for an rclpy future up to ``timeout`` s, or until ``token`` is cancelled; whether it is done."""
    done = threading.Event()
    future.add_done_callback(lambda _f: done.set())
    deadline = time.monotonic() + timeout
    while not done.wait(POLL):
        if (token is not None and token.cancelled) or time.monotonic() > deadline:
            return future.done()
    return True


class TrajectoryExecution:
    """Sends trajectories to the configured controller for ``node``; results also on ``result_publisher``.

    Publishers and action clients are made on first use per controller
    name and kept. Safe to call from the node's service threads; one
    trajectory is sent at a time.
    """

    def __init__(self, node, result_publisher):
        self._node = node
        self._results = result_publisher
        self._group = ReentrantCallbackGroup()  # action client responses while a service thread waits
        self._lock = threading.Lock()  # one send at a time
        self._publishers: dict[str, object] = {}
        self._clients: dict[str, object] = {}
        self._active: set = set()  # goal handles of goals still running on a controller
        self._active_lock = threading.Lock()
        self._stopping = False
        self.action_type = follow_joint_trajectory_type()

    def interface(self, settings: ControllerSettings) -> tuple[str, str]:
        """(the interface used, a note if it is not the one asked for)."""
        if settings.interface == ACTION and self.action_type is None:
            return TOPIC, ('controller.interface is action but control_msgs cannot be imported: '
                           'the trajectory goes on the topic')
        return settings.interface, ''

    def execute(self, trajectory: JointTrajectory, executable: bool, reasons: str, settings: ControllerSettings,
                joint_state, token: cancellation.CancellationToken | None = None) -> ExecutionResult:
        """Send ``trajectory`` if it may be sent; what became of it (also published)."""
        result = self._execute(trajectory, executable, reasons, settings, joint_state, token)
        self._publish(result)
        return result

    def _execute(self, trajectory, executable, reasons, settings, joint_state, token) -> ExecutionResult:
        if trajectory is None:
            return outcome(ExecutionResult.NOT_EXECUTABLE, f'not sent: {reasons}')
        if not executable:
            return outcome(ExecutionResult.NOT_EXECUTABLE, f'not sent: the plan is not executable ({reasons})')
        if not settings.name:
            return outcome(ExecutionResult.NO_CONTROLLER, 'not sent: controller.name is empty (execution is off)')
        if self._stopping or (token is not None and token.cancelled):
            return outcome(ExecutionResult.CANCELLED, f'not sent: {_why_cancelled(token)}')
        interface, note = self.interface(settings)
        try:
            base = self._node.resolve_topic_name(settings.name)
        except Exception as exc:  # rclpy's InvalidTopicNameException, ...
            return outcome(ExecutionResult.NO_CONTROLLER, f'not sent: controller.name {settings.name!r}: {exc}')
        mismatch = start_mismatch(trajectory, joint_state, settings.start_tolerance)
        if mismatch:
            return outcome(ExecutionResult.START_MISMATCH, f'not sent: {mismatch}', base, interface)
        with self._lock:
            if interface == TOPIC:
                result = self._publish_trajectory(trajectory, base, settings)
            else:
                result = self._send_goal(trajectory, base, settings, token)
        if note:
            result.message = f'{result.message} ({note})'
        return result

    # ------------------------------------------------------------ topic

    def _publish_trajectory(self, trajectory, base: str, settings: ControllerSettings) -> ExecutionResult:
        topic = f'{base}/{TOPIC_SUFFIX}'
        publisher = self._publishers.get(topic)
        if publisher is None:
            publisher = self._node.create_publisher(
                JointTrajectory, topic, QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
            self._publishers[topic] = publisher
        deadline = time.monotonic() + settings.connect_timeout
        while publisher.get_subscription_count() == 0:
            if time.monotonic() > deadline:
                return outcome(ExecutionResult.NO_CONTROLLER,
                               f'not sent: nothing subscribes to {topic} (waited {settings.connect_timeout:g} s): '
                               'is the controller running, and is controller.name its name?', base, TOPIC)
            time.sleep(POLL)
        publisher.publish(trajectory)
        return outcome(ExecutionResult.SENT,
                       f'sent on {topic} ({len(trajectory.points)} points, {trajectory_duration(trajectory):g} s); '
                       'no result comes back on the topic interface: watch joint_states', base, TOPIC)

    # ------------------------------------------------------------ action

    def _client(self, name: str):
        client = self._clients.get(name)
        if client is None:
            from rclpy.action import ActionClient

            client = ActionClient(self._node, self.action_type, name, callback_group=self._group)
            self._clients[name] = client
        return client

    def _send_goal(self, trajectory, base: str, settings: ControllerSettings, token) -> ExecutionResult:
        name = f'{base}/{ACTION_SUFFIX}'

        def result_of(code, message, error_code=0, error_string=''):
            return outcome(code, message, base, ACTION, error_code, error_string)

        client = self._client(name)
        deadline = time.monotonic() + settings.connect_timeout
        while not client.server_is_ready():
            if time.monotonic() > deadline:
                return result_of(ExecutionResult.NO_CONTROLLER,
                                 f'not sent: no action server {name} (waited {settings.connect_timeout:g} s): is the '
                                 'controller running, and is controller.name its name?')
            time.sleep(POLL)
        sent = client.send_goal_async(follow_goal(self.action_type, trajectory, settings))
        if not _wait(sent, settings.connect_timeout, token) and token is not None and token.cancelled:
            sent.add_done_callback(lambda f: f.result() is not None and f.result().accepted
                                   and f.result().cancel_goal_async())
            return result_of(ExecutionResult.CANCELLED, f'the goal sent to {name} was cancelled: '
                             f'{_why_cancelled(token)}')
        if not sent.done() or sent.result() is None:
            return result_of(ExecutionResult.FAILED,
                             f'the goal sent to {name} was not answered within {settings.connect_timeout:g} s')
        handle = sent.result()
        if not handle.accepted:
            return result_of(ExecutionResult.REJECTED, f'{name} rejected the goal (see the controller\'s log)')
        with self._active_lock:
            self._active.add(handle)
        finished = handle.get_result_async()
        wait = trajectory_duration(trajectory) + settings.goal_time_tolerance + settings.result_timeout
        if _wait(finished, wait, token) and finished.result() is not None:
            self._forget(handle)
            return self._final(finished.result(), name, base)
        if (token is not None and token.cancelled) or self._stopping:
            self._cancel(handle)
            return result_of(ExecutionResult.CANCELLED, f'the goal on {name} was cancelled: {_why_cancelled(token)}')

        def later(future):  # the result outlived the call: published when it comes
            self._forget(handle)
            if future.result() is not None:
                self._publish(self._final(future.result(), name, base))

        finished.add_done_callback(later)
        return result_of(ExecutionResult.ACCEPTED,
                         f'accepted by {name}, still running after {wait:g} s; its result will be published on '
                         f'{self._results.topic_name}')

    def _final(self, response, name: str, base: str) -> ExecutionResult:
        """The outcome of a FollowJointTrajectory GetResult response."""
        result, status = response.result, response.status
        error_code, error_string = int(result.error_code), str(result.error_string)
        detail = f'error_code {error_code}' + (f', "{error_string}"' if error_string else '')
        if status == SUCCEEDED_STATUS and error_code == 0:
            return outcome(ExecutionResult.SUCCEEDED, f'{name} succeeded ({detail})', base, ACTION, error_code,
                           error_string)
        if status == CANCELED_STATUS:
            return outcome(ExecutionResult.CANCELLED, f'{name} cancelled the goal ({detail})', base, ACTION,
                           error_code, error_string)
        return outcome(ExecutionResult.FAILED, f'{name} did not complete the goal (status {status}, {detail})', base,
                       ACTION, error_code, error_string)

    def _forget(self, handle) -> None:
        with self._active_lock:
            self._active.discard(handle)

    def _cancel(self, handle) -> None:
        """Ask the controller to stop a goal; wait a moment for it to confirm."""
        self._forget(handle)
        try:
            _wait(handle.cancel_goal_async(), CANCEL_WAIT, None)
        except Exception as exc:  # the node is going away: report, go on
            self._node.get_logger().warning(f'cancelling the controller goal failed: {exc}')

    def cancel_all(self) -> None:
        """Node shutdown: send nothing more, cancel every goal still running on a controller."""
        self._stopping = True
        with self._active_lock:
            handles = list(self._active)
        for handle in handles:
            self._cancel(handle)

    def _publish(self, result: ExecutionResult) -> None:
        try:
            self._results.publish(result)
        except Exception as exc:  # context already shut down
            self._node.get_logger().debug(f'execution result not published: {exc}')


def describe(result: ExecutionResult) -> str:
    """The outcome as the planning response's message tells it."""
    return f'execution: {result.message}'


def succeeded(result: ExecutionResult) -> bool:
    """Sent and not failed (SUCCEEDED, SENT, ACCEPTED)."""
    return result.code > 0

