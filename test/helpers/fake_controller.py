"""A stand-in for ros2_control's JointTrajectoryController, for the execution tests.

``FakeTrajectoryController(namespace, name, joint_names, positions)`` is a
node in a context of its own (its own DDS participant, a MultiThreadedExecutor,
as if it were another process) and:

* publishes ``<namespace>/joint_states`` (the arm's state: ``positions`` at
  first) every :data:`STATE_PERIOD`, as a joint_state_broadcaster would;
* subscribes to ``<namespace>/<name>/joint_trajectory`` (the topic interface)
  and, if control_msgs can be imported, serves
  ``<namespace>/<name>/follow_joint_trajectory`` (the action interface; its
  result is ``result_code`` / ``result_string``, after ``result_delay`` s);
* records every trajectory it gets (``received``: (interface, JointTrajectory))
  and "moves" the arm through it: publishes each point's positions in turn as
  joint_states (``visited``), ending at the last point, which becomes the
  arm's state.

It is a recorder, not a controller: no interpolation, no tolerances.
"""

from __future__ import annotations

import threading
import time

STATE_PERIOD = 0.05  # s


def control_msgs_action():
    """control_msgs/action/FollowJointTrajectory, or None (it is not among the PyPI wheels)."""
    try:
        from control_msgs.action import FollowJointTrajectory
    except ImportError:
        return None
    return FollowJointTrajectory


class FakeTrajectoryController:
    def __init__(self, namespace: str, name: str, joint_names, positions, result_code: int = 0,
                 result_string: str = '', result_delay: float = 0.0, serve_topic: bool = True,
                 serve_action: bool = True):
        from rclpy.callback_groups import ReentrantCallbackGroup
        from rclpy.executors import MultiThreadedExecutor
        from rclpy.node import Node
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import JointState
        from trajectory_msgs.msg import JointTrajectory

        from helpers.ros_rig import _Spinner

        self._spinner = _Spinner(lambda context: MultiThreadedExecutor(num_threads=3, context=context))
        node = self.node = Node(f'fake_{name}', context=self._spinner.context)
        self._spinner.executor.add_node(node)
        self.joint_names = list(joint_names)
        self.positions = [float(v) for v in positions]
        self.received: list[tuple[str, object]] = []
        self.visited: list[list[float]] = []
        self.goals = []  # action goals, as received
        self.cancelled = threading.Event()
        self.result_code, self.result_string, self.result_delay = result_code, result_string, result_delay
        self._lock = threading.Lock()
        self._JointState = JointState
        self.state_publisher = node.create_publisher(
            JointState, f'{namespace}/joint_states', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.subscription = None
        if serve_topic:
            self.subscription = node.create_subscription(
                JointTrajectory, f'{namespace}/{name}/joint_trajectory', self._on_trajectory,
                QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.action_server = None
        action_type = control_msgs_action()
        if serve_action and action_type is not None:
            from rclpy.action import ActionServer, CancelResponse

            self._action_type = action_type
            self.action_server = ActionServer(
                node, action_type, f'{namespace}/{name}/follow_joint_trajectory', execute_callback=self._on_goal,
                cancel_callback=lambda _goal: CancelResponse.ACCEPT, callback_group=ReentrantCallbackGroup())
        self.timer = node.create_timer(STATE_PERIOD, self._publish_state)

    # ------------------------------------------------------------ state

    def _publish_state(self, positions=None) -> None:
        msg = self._JointState(name=self.joint_names)
        with self._lock:
            msg.position = list(self.positions if positions is None else positions)
        msg.header.stamp = self.node.get_clock().now().to_msg()
        self.state_publisher.publish(msg)

    def _move_through(self, trajectory) -> None:
        index = [list(trajectory.joint_names).index(n) for n in self.joint_names]
        for point in trajectory.points:
            positions = [point.positions[i] for i in index]
            self.visited.append(positions)
            self._publish_state(positions)
        with self._lock:
            self.positions = [trajectory.points[-1].positions[i] for i in index]

    def _record(self, interface: str, trajectory) -> None:
        with self._lock:
            self.received.append((interface, trajectory))
        self._move_through(trajectory)

    # ------------------------------------------------------------ interfaces

    def _on_trajectory(self, msg) -> None:
        self._record('topic', msg)

    def _on_goal(self, goal_handle):
        self.goals.append(goal_handle.request)
        deadline = time.monotonic() + self.result_delay
        while time.monotonic() < deadline:
            if goal_handle.is_cancel_requested:
                self.cancelled.set()
                goal_handle.canceled()
                return self._action_type.Result(error_code=0, error_string='cancelled')
            time.sleep(0.01)
        self._record('action', goal_handle.request.trajectory)
        result = self._action_type.Result(error_code=self.result_code, error_string=self.result_string)
        if self.result_code == 0:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return result

    def count(self) -> int:
        with self._lock:
            return len(self.received)

    def close(self) -> None:
        self._spinner.executor.remove_node(self.node)
        if self.action_server is not None:
            self.action_server.destroy()
        self.node.destroy_node()
        self._spinner.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
