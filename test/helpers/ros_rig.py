"""In-process ROS rig for the node tests.

The planner node runs in its own rclpy Context (its own DDS participant) on a
MultiThreadedExecutor in a background thread, as ``planner_node`` runs it;
the test's clients, subscribers and publishers live in a second Context with
its own (single-threaded) executor thread, so every call and message crosses Fast DDS on
loopback (conftest.py has set ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a
per-run ROS_DOMAIN_ID before rclpy was imported). Each planner gets its own
namespace, which also shows that its service and topics are relative names.
"""

from __future__ import annotations

import itertools
import os
import threading
import time
from pathlib import Path

import numpy as np

from helpers.paths import ROOT

PARAMS_FILE = ROOT / 'config' / 'nasa_4dof.yaml'
TIMEOUT = 30.0  # s: discovery, and each service call
_counter = itertools.count()


def wait_for(predicate, timeout: float = TIMEOUT, interval: float = 0.01, what: str = 'condition'):
    """Poll ``predicate`` until it is truthy; its value, or AssertionError after ``timeout``."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f'timed out after {timeout:g} s waiting for {what}')
        time.sleep(interval)


def call(client, request, timeout: float = TIMEOUT):
    """Send a request from a client whose node is spun elsewhere; the response."""
    future = client.call_async(request)
    done = threading.Event()
    future.add_done_callback(lambda _f: done.set())
    assert done.wait(timeout), f'no response from {client.srv_name} within {timeout:g} s'
    return future.result()


def call_fresh(client, request, attempts: int = 3, timeout: float = TIMEOUT / 3):
    """``call`` to a server in a process that has just started: the request is sent again when no answer came.

    Fast DDS may announce a new process's service before that process has
    matched the client's reply reader; a reply sent then is lost (the server
    saw the request). Planning requests are idempotent, so resending is safe.
    """
    for attempt in range(attempts):
        try:
            return call(client, request, timeout)
        except AssertionError:
            if attempt == attempts - 1:
                raise


def compile_kernels() -> None:
    """Have the compiled kernels on disk before a ``planner_node`` process starts: it loads them before it serves,
    and compiling them (once per installation, tens of seconds) would otherwise happen in the child."""
    from base_reaction_planner.core.warm_up import warm_up

    warm_up()


def unique_namespace(prefix: str = 'brp') -> str:
    return f'/{prefix}_{os.getpid()}_{next(_counter)}'


class _Spinner:
    """A Context with an executor spinning in a daemon thread."""

    def __init__(self, executor_type):
        import rclpy
        from rclpy.context import Context

        self.context = Context()
        rclpy.init(context=self.context)
        self.executor = executor_type(context=self.context)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        from rclpy.executors import ExternalShutdownException

        try:
            self.executor.spin()
        except ExternalShutdownException:
            pass

    def close(self):
        import rclpy

        self.executor.shutdown(timeout_sec=5.0)
        self.thread.join(timeout=10.0)
        if self.context.ok():
            rclpy.shutdown(context=self.context)


class Planner:
    """A PlannerNode under test plus a client of its service in the test context."""

    def __init__(self, rig: 'RosRig', node, namespace: str):
        from base_reaction_planner_interfaces.srv import PlanPointToPoint

        self.rig = rig
        self.node = node
        self.namespace = namespace
        self.client = rig.client_node.create_client(PlanPointToPoint, self.name('plan_point_to_point'))
        assert self.client.wait_for_service(timeout_sec=TIMEOUT), 'planner service not discovered'

    def name(self, relative: str) -> str:
        return f'{self.namespace}/{relative}'

    def call(self, request=None, timeout: float = TIMEOUT, **fields):
        """Call the service with ``request`` (default: an empty one) and ``fields`` set on it."""
        request = make_request(request, **fields)
        return call(self.client, request, timeout)

    def set_parameters(self, **values):
        """Set parameters on the node in-process (dots in names as '__'); the results."""
        from rclpy.parameter import Parameter

        return self.node.set_parameters(
            [Parameter(name.replace('__', '.'), value=value) for name, value in values.items()])

    def close(self):
        self.rig.client_node.destroy_client(self.client)
        self.rig.server.executor.remove_node(self.node)
        self.node.destroy_node()


class RosRig:
    """Two contexts: ``server`` runs planner nodes, ``client_node`` talks to them."""

    def __init__(self):
        from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
        from rclpy.node import Node

        # The planner as planner_node runs it; the test side single-threaded: its callbacks
        # are trivial, and rclpy's MultiThreadedExecutor (7.1.6) re-submits queued tasks in a
        # hot loop under GIL contention, which in one process starves the planner's playback
        # timer for hundreds of ms (the node alone in its own process is not affected).
        self.server = _Spinner(MultiThreadedExecutor)
        self.client_side = _Spinner(SingleThreadedExecutor)
        self.client_node = Node(f'test_client_{os.getpid()}', context=self.client_side.context)
        self.client_side.executor.add_node(self.client_node)
        self._extra_nodes = []
        self._planners = []

    @property
    def client_context(self):
        return self.client_side.context

    def node(self, name: str):
        """Another node in the client context, spun with the client (e.g. one more client)."""
        from rclpy.node import Node

        node = Node(name, context=self.client_side.context)
        self.client_side.executor.add_node(node)
        self._extra_nodes.append(node)
        return node

    def start_planner(self, overrides: dict | None = None, params_file: Path | None = PARAMS_FILE,
                      namespace: str | None = None, **node_kwargs) -> Planner:
        """A PlannerNode (params file, then ``overrides``) in a fresh namespace, discovered."""
        from rclpy.parameter import Parameter

        from base_reaction_planner.ros.node import PlannerNode

        namespace = namespace or unique_namespace()
        cli_args = ['--ros-args', '--params-file', str(params_file)] if params_file else None
        parameter_overrides = [Parameter(k, value=v) for k, v in (overrides or {}).items()]
        node = PlannerNode(context=self.server.context, namespace=namespace, cli_args=cli_args,
                           parameter_overrides=parameter_overrides, **node_kwargs)
        self.server.executor.add_node(node)
        planner = Planner(self, node, namespace)
        self._planners.append(planner)
        return planner

    def close(self):
        for planner in self._planners:
            try:
                planner.close()
            except Exception:  # already closed by its test
                pass
        for node in self._extra_nodes:
            self.client_side.executor.remove_node(node)
            node.destroy_node()
        self.client_side.executor.remove_node(self.client_node)
        self.client_node.destroy_node()
        self.client_side.close()
        self.server.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def make_request(request=None, **fields):
    """A PlanPointToPoint request (copy of ``request`` or empty) with ``fields`` set.

    ``goal`` may be given as a 3-sequence.
    """
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    out = PlanPointToPoint.Request()
    if request is not None:
        for name in out.get_fields_and_field_types():
            setattr(out, name, getattr(request, name))
    for name, value in fields.items():
        if name == 'goal':
            out.goal.x, out.goal.y, out.goal.z = (float(v) for v in value)
        elif name == 'start_positions':
            out.start_positions = [float(v) for v in value]
        else:
            setattr(out, name, value)
    return out


def core_plan(params: dict, start=None, goal=None, duration=None, max_acceleration=None, time_step=None,
              method=None, cost=None):
    """The core's plan and its fixed baseline for the same inputs, built without the node's code."""
    from base_reaction_planner import parameters
    from base_reaction_planner.core import planner
    from base_reaction_planner.core.problem import PlanningProblem

    chain = parameters.build_chain(params)
    problem = PlanningProblem(
        chain,
        np.asarray(params['start_positions'] if start is None else start, dtype=float),
        np.asarray(params['goal'] if goal is None else goal, dtype=float),
        params['duration'] if duration is None else duration,
        params['max_acceleration'] if max_acceleration is None else max_acceleration,
        tuple(params['robot.redundant_joints']),
        parameters.build_settings(params, time_step),
    )
    method = method or params['method']
    cost = cost or params['cost']
    plan = planner.plan(problem, method, cost)
    baseline = plan if method == 'fixed' else planner.plan(problem, 'fixed', cost, weights=plan.weights)
    return plan, baseline


def trajectory_arrays(trajectory):
    """(t, q, qd, qdd) of a JointTrajectory as numpy arrays."""
    t = np.array([p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in trajectory.points])
    q = np.array([list(p.positions) for p in trajectory.points])
    qd = np.array([list(p.velocities) for p in trajectory.points])
    qdd = np.array([list(p.accelerations) for p in trajectory.points])
    return t, q, qd, qdd


def stamps_ns(wrenches) -> np.ndarray:
    """Header stamps of a WrenchStamped sequence as integer nanoseconds (exact)."""
    return np.array([w.header.stamp.sec * 10**9 + w.header.stamp.nanosec for w in wrenches], dtype=np.int64)


def times_ns(trajectory) -> np.ndarray:
    """time_from_start of a JointTrajectory's points as integer nanoseconds."""
    return np.array([p.time_from_start.sec * 10**9 + p.time_from_start.nanosec for p in trajectory.points],
                    dtype=np.int64)


def wrench_arrays(wrenches):
    """(stamps [s], force (N,3), torque (N,3)) of a WrenchStamped sequence."""
    stamps = np.array([w.header.stamp.sec + w.header.stamp.nanosec * 1e-9 for w in wrenches])
    force = np.array([[w.wrench.force.x, w.wrench.force.y, w.wrench.force.z] for w in wrenches])
    torque = np.array([[w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z] for w in wrenches])
    return stamps, force, torque


def assert_response_matches_plan(response, plan, baseline, tol: float = 1e-12):
    """The service's trajectory, wrenches and figures equal the core's plan to ``tol``."""
    assert response.success, response.message
    t, q, qd, qdd = trajectory_arrays(response.trajectory)
    assert list(response.trajectory.joint_names) == list(plan.joint_names)
    assert t.shape == plan.time.shape
    np.testing.assert_allclose(t, plan.time, rtol=0, atol=tol)
    np.testing.assert_allclose(q, plan.positions, rtol=tol, atol=tol)
    np.testing.assert_allclose(qd, plan.velocities, rtol=tol, atol=tol)
    np.testing.assert_allclose(qdd, plan.accelerations, rtol=tol, atol=tol)
    stamps, force, torque = wrench_arrays(response.base_wrench)
    np.testing.assert_allclose(stamps, plan.time, rtol=0, atol=tol)
    np.testing.assert_allclose(force, plan.base_force, rtol=tol, atol=tol)
    np.testing.assert_allclose(torque, plan.base_moment, rtol=tol, atol=tol)
    assert {w.header.frame_id for w in response.base_wrench} == {plan.base_frame}
    s, b = plan.summary, baseline.summary
    for name, got, want in (
        ('peak_force', response.peak_force, s.peak_force),
        ('peak_moment', response.peak_moment, s.peak_moment),
        ('rms_force', response.rms_force, s.rms_force),
        ('rms_moment', response.rms_moment, s.rms_moment),
        ('cost_integral', response.cost_integral, s.cost_integral),
        ('baseline_peak_force', response.baseline_peak_force, b.peak_force),
        ('baseline_peak_moment', response.baseline_peak_moment, b.peak_moment),
        ('baseline_cost_integral', response.baseline_cost_integral, b.cost_integral),
    ):
        assert abs(got - want) <= tol * max(1.0, abs(want)), (name, got, want)


def configured(params: dict):
    """The node's configuration of a parameter dict (the arm built once, the defaults checked)."""
    from base_reaction_planner import parameters

    return parameters.Configuration.from_parameters(params).check_defaults()
