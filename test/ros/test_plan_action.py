"""The ``plan_point_to_point`` action over DDS: the service as an action, with feedback and cancel.

What is checked: a goal's result equals the service's response to the same
request, field by field (but the wall-clock planning_time), and it ends
SUCCEEDED; a bad goal ends ABORTED with the service's error code; during the
7-joint arm's default request (a global plan of several seconds here) feedback
arrives while it plans — method global, refinement levels counting up from
1, elapsed time growing — and a cancel sent then ends the goal CANCELED with
CANCELLED within a bound (the figure is printed), after which the node
serves goals and service requests as before.
"""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
import yaml

from base_reaction_planner import parameters
from helpers.paths import ROOT
from helpers.ros_rig import TIMEOUT, compile_kernels, make_request, wait_for

ARM_PARAMS = ROOT / 'config' / 'space_arm_7dof.yaml'
ARM_URDF = ROOT / 'config' / 'space_arm_7dof.urdf'
CANCEL_BOUND = 3.0  # s from the cancel request to the result: generous for a loaded machine (printed)
STATUS_SUCCEEDED, STATUS_CANCELED, STATUS_ABORTED = 4, 5, 6  # action_msgs/GoalStatus


@pytest.fixture(scope='module')
def action_type():
    from base_reaction_planner_interfaces.action import PlanPointToPoint

    return PlanPointToPoint


def _wait(future, timeout=TIMEOUT, what='the action'):
    done = threading.Event()
    future.add_done_callback(lambda _f: done.set())
    assert done.wait(timeout), f'no answer from {what} within {timeout:g} s'
    return future.result()


class _Client:
    """An action client of a planner, in the rig's client context; feedback recorded with arrival times."""

    def __init__(self, rig, planner, action_type):
        from rclpy.action import ActionClient

        self.action_type = action_type
        self.client = ActionClient(rig.client_node, action_type, planner.name('plan_point_to_point'))
        assert self.client.wait_for_server(timeout_sec=TIMEOUT), 'action server not discovered'
        self.feedback = []

    def send(self, **fields):
        goal = self.action_type.Goal()
        request = make_request(**fields)
        for name in goal.get_fields_and_field_types():
            setattr(goal, name, getattr(request, name))
        self.feedback = []
        handle = _wait(self.client.send_goal_async(
            goal, feedback_callback=lambda msg: self.feedback.append((time.monotonic(), msg.feedback))),
            what='the goal request')
        assert handle.accepted
        return handle

    def run(self, **fields):
        return _wait(self.send(**fields).get_result_async(), what='the goal result')

    def close(self):
        self.client.destroy()


def test_a_goal_s_result_is_the_service_s_response(rig, action_type):
    compile_kernels()  # a first compilation (a fresh machine) outlasts the goal's timeout
    planner = rig.start_planner({'wrench_publish_mode': 'burst'})
    client = _Client(rig, planner, action_type)
    try:
        fields = dict(method='local', cost='moment', goal=(1.25, -0.45, 0.25), duration=1.8)
        answer = client.run(**fields)
        response = planner.call(**fields)
        assert answer.status == STATUS_SUCCEEDED and response.success, response.message
        result = answer.result
        for name in response.get_fields_and_field_types():
            if name != 'planning_time':
                assert getattr(result, name) == getattr(response, name), name
        assert result.planning_time > 0.0
        assert result.execution.code == result.execution.NOT_REQUESTED
        assert client.feedback, 'a stepwise plan gives feedback too'
        steps = [f.step for _, f in client.feedback if f.stage == 'step']
        assert steps == sorted(steps) and all(f.method in ('local', 'fixed') for _, f in client.feedback)

        bad = client.run(cost='torque')
        assert bad.status == STATUS_ABORTED
        assert (bad.result.success, bad.result.error_code) == (False, action_type.Result.INVALID_REQUEST)
        assert bad.result.message == planner.call(cost='torque').message
    finally:
        client.close()
        planner.close()


@pytest.fixture(scope='module')
def space_arm_params(tmp_path_factory):
    path = tmp_path_factory.mktemp('arm') / 'space_arm_7dof.yaml'
    path.write_text(yaml.safe_dump({'/**': yaml.safe_load(ARM_PARAMS.read_text())[parameters.NODE_NAME]}))
    return path


def test_feedback_during_a_long_plan_and_cancel(rig, action_type, space_arm_params):
    compile_kernels()  # loading them is not cancellable: not inside the measured plan
    planner = rig.start_planner({'robot_description': ARM_URDF.read_text(encoding='utf-8'),
                                 'wrench_publish_mode': 'burst'}, params_file=space_arm_params)
    client = _Client(rig, planner, action_type)
    try:
        handle = client.send()  # the default request: global, several seconds
        started = time.monotonic()
        wait_for(lambda: any(f.level >= 2 for _, f in client.feedback), timeout=60.0,
                 what='feedback from the second refinement level')
        seen = list(client.feedback)
        print(f'{len(seen)} feedback messages in the first {time.monotonic() - started:.2f} s')
        assert {f.method for _, f in seen} == {'global'}
        levels = [f.level for _, f in seen]
        assert levels[0] == 1 and levels == sorted(levels)
        elapsed = [f.elapsed for _, f in seen]
        assert all(b > a for a, b in zip(elapsed, elapsed[1:])) and elapsed[0] >= 0.0
        assert {f.stage for _, f in seen} >= {'refinement level', 'sqp iteration'}
        at_level_2 = next(f for _, f in seen if f.level == 2)
        assert np.isfinite(at_level_2.cost) and at_level_2.cost > 0.0  # level 1's J
        assert at_level_2.intervals > next(f for _, f in seen if f.level == 1).intervals

        asked = time.monotonic()
        cancel = _wait(handle.cancel_goal_async(), what='the cancel request')
        assert len(cancel.goals_canceling) == 1
        answer = _wait(handle.get_result_async(), what='the cancelled goal\'s result')
        took = time.monotonic() - asked
        print(f'cancelled goal answered {took:.3f} s after the cancel request')
        assert answer.status == STATUS_CANCELED
        assert (answer.result.success, answer.result.error_code) == (False, action_type.Result.CANCELLED)
        assert answer.result.message == 'the goal was cancelled by its client'
        assert took < CANCEL_BOUND

        again = client.run(method='fixed', cost='force')  # still serving: the action ...
        assert again.status == STATUS_SUCCEEDED and again.result.success, again.result.message
        assert planner.call(method='fixed', cost='force').success  # ... and the service
    finally:
        client.close()
        planner.close()


def test_node_shutdown_during_a_goal_aborts_it_cancelled(rig, action_type, space_arm_params):
    compile_kernels()
    planner = rig.start_planner({'robot_description': ARM_URDF.read_text(encoding='utf-8'),
                                 'wrench_publish_mode': 'burst'}, params_file=space_arm_params)
    client = _Client(rig, planner, action_type)
    try:
        handle = client.send()
        wait_for(lambda: client.feedback, timeout=60.0, what='the first feedback')
        assert planner.node.stop_serving()
        answer = _wait(handle.get_result_async(), what='the goal\'s result')
        assert answer.status == STATUS_ABORTED
        assert (answer.result.error_code, answer.result.message) == (
            action_type.Result.CANCELLED, 'node shutting down: the plan was cancelled')
    finally:
        client.close()
        planner.close()
