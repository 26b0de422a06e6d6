"""Executing a plan: the request field ``execute``, the ``execute_last_plan`` service, a fake controller.

The planner runs in-process (helpers/ros_rig.py); the controller is
helpers/fake_controller.py, a node of its own that records what it gets and
moves its joint_states through the points. What is checked:

* topic interface: ``execute: true`` delivers, once, exactly the planned
  trajectory (names, every point's positions, velocities, accelerations and
  time_from_start, equal to the core's plan), the arm's joint_states then pass
  through every planned point and end at the last; the response and
  ``~/execution_result`` say SENT and that no result comes back;
* nothing is sent for a ``report`` plan (not executable), for a start that
  differs from joint_states, without any joint_states, or with ``controller.name``
  empty, each with its reason; a controller that is not there is a timeout
  (bounded), not a hang;
* ``execute_last_plan``: NO_PLAN before any plan, then sends the latest plan;
* the action interface (control_msgs FollowJointTrajectory): the goal carries
  the plan and the tolerances, the controller's result code and error string
  come back, a goal is cancelled on shutdown. control_msgs is not among the
  PyPI wheels: where it cannot be imported those tests skip (with the reason)
  and one checks that the node falls back to the topic and says so.
"""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from helpers.fake_controller import FakeTrajectoryController, control_msgs_action
from helpers.ros_rig import (
    PARAMS_FILE,
    TIMEOUT,
    call,
    core_plan,
    trajectory_arrays,
    wait_for,
)

CONTROLLER = 'fake_arm_controller'
NODE = 'base_reaction_planner'
NO_CONTROL_MSGS = ('control_msgs is not importable here (a normal ROS install has it; it is not among the PyPI '
                   'wheels): the FollowJointTrajectory action path cannot be exercised')
OVERRIDES = {
    'wrench_publish_mode': 'burst',
    'controller.name': CONTROLLER,
    'controller.interface': 'topic',
    'controller.connect_timeout': 5.0,
}


@pytest.fixture(scope='module')
def params():
    from base_reaction_planner import parameters

    return dict(parameters.read_params_file(PARAMS_FILE), **OVERRIDES)


@pytest.fixture(scope='module')
def planner(rig):
    return rig.start_planner(dict(OVERRIDES))


@pytest.fixture(scope='module')
def results(rig, planner):
    """ExecutionResult messages of the planner's ~/execution_result, as they arrive."""
    from base_reaction_planner_interfaces.msg import ExecutionResult

    received = []
    topic = planner.name(f'{NODE}/execution_result')
    rig.client_node.create_subscription(ExecutionResult, topic, received.append, 10)
    wait_for(lambda: rig.client_node.count_publishers(topic) >= 1, what='the execution_result publisher')
    return received


def _joint_state_is(planner, positions):
    state = planner.node.latest_joint_state()
    return state is not None and np.allclose(list(state.position), positions, rtol=0, atol=1e-12)


@pytest.fixture
def controller(planner, params):
    """A fake controller in the planner's namespace with the arm at the params' start, seen by the planner."""
    with FakeTrajectoryController(planner.namespace, CONTROLLER, params['robot.joint_names'],
                                  params['start_positions']) as fake:
        wait_for(lambda: _joint_state_is(planner, params['start_positions']), what='the fake arm\'s joint_states')
        yield fake


def _last_result(results, count):
    wait_for(lambda: len(results) >= count, what='an execution_result message')
    return results[count - 1]


def _assert_same_trajectory(got, want):
    assert list(got.joint_names) == list(want.joint_names)
    assert len(got.points) == len(want.points)
    for a, b in zip(got.points, want.points):
        assert (a.time_from_start.sec, a.time_from_start.nanosec) == (b.time_from_start.sec, b.time_from_start.nanosec)
        assert list(a.positions) == list(b.positions)
        assert list(a.velocities) == list(b.velocities)
        assert list(a.accelerations) == list(b.accelerations)
        assert list(a.effort) == list(b.effort)


# ------------------------------------------------------------ topic interface


def test_execute_sends_the_plan_and_the_arm_moves_through_its_points(planner, params, controller, results):
    from base_reaction_planner_interfaces.msg import ExecutionResult

    before = len(results)
    response = planner.call(method='fixed', cost='force', execute=True)
    assert response.success and response.executable, response.message
    topic = planner.name(f'{CONTROLLER}/joint_trajectory')
    assert f'execution: sent on {topic}' in response.message
    assert 'no result comes back on the topic interface' in response.message
    wait_for(lambda: controller.count() == 1, what='the trajectory at the controller')
    interface, received = controller.received[0]
    assert interface == 'topic'
    _assert_same_trajectory(received, response.trajectory)
    plan, _ = core_plan(params, method='fixed', cost='force')  # the core's plan, from the same start
    t, q, qd, qdd = trajectory_arrays(received)
    np.testing.assert_allclose(t, plan.time, rtol=0, atol=1e-9)
    np.testing.assert_allclose(q, plan.positions, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(qd, plan.velocities, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(np.array(controller.visited), q)  # the arm went through every point
    wait_for(lambda: _joint_state_is(planner, q[-1]), what='joint_states at the last point')
    result = _last_result(results, before + 1)
    assert result.code == ExecutionResult.SENT and result.interface == 'topic'
    assert result.controller == planner.name(CONTROLLER)
    time.sleep(0.5)
    assert controller.count() == 1, 'sent once'


def test_a_report_plan_is_never_sent(planner, controller, results):
    from base_reaction_planner_interfaces.msg import ExecutionResult

    before = len(results)
    response = planner.call(method='report', cost='force', time_step=1.0, execute=True)
    assert response.success and not response.executable, response.message
    assert 'execution: not sent: the plan is not executable' in response.message
    result = _last_result(results, before + 1)
    assert result.code == ExecutionResult.NOT_EXECUTABLE and 'velocity jump' in result.message.lower()
    good = planner.call(method='fixed', cost='force', execute=True)  # the next one is sent, and is the only one
    assert 'execution: sent on' in good.message, good.message
    wait_for(lambda: controller.count() >= 1, what='the executable plan at the controller')
    time.sleep(0.3)
    assert controller.count() == 1
    _assert_same_trajectory(controller.received[0][1], good.trajectory)


def test_a_start_away_from_joint_states_is_never_sent(planner, params, controller, results):
    from base_reaction_planner_interfaces.msg import ExecutionResult

    start = list(params['start_positions'])
    start[1] += 0.05  # 0.05 rad off what the arm reports: more than controller.start_tolerance (0.01)
    before = len(results)
    response = planner.call(method='fixed', cost='force', start_positions=start, execute=True)
    assert response.success and response.executable, response.message
    assert 'execution: not sent: the plan starts 0.05 away from the latest joint_states at joint_2' in response.message
    assert _last_result(results, before + 1).code == ExecutionResult.START_MISMATCH
    close = list(params['start_positions'])
    close[1] += 0.005  # within the tolerance: sent
    response = planner.call(method='fixed', cost='force', start_positions=close, execute=True)
    assert 'execution: sent on' in response.message, response.message
    wait_for(lambda: controller.count() == 1, what='the plan within the tolerance')
    assert list(controller.received[0][1].points[0].positions) == pytest.approx(close, abs=0)


def test_no_joint_states_no_controller_name_and_no_controller_are_refusals_with_reasons(rig, params):
    from base_reaction_planner_interfaces.msg import ExecutionResult

    planner = rig.start_planner(dict(OVERRIDES, **{'controller.connect_timeout': 0.5}))
    try:
        response = planner.call(method='fixed', cost='force', execute=True)  # no joint_states at all
        assert response.success, response.message
        assert 'execution: not sent: no joint_states message has arrived' in response.message
        with FakeTrajectoryController(planner.namespace, 'other_controller', params['robot.joint_names'],
                                      params['start_positions'], serve_topic=False):
            wait_for(lambda: _joint_state_is(planner, params['start_positions']), what='joint_states')
            sent = time.monotonic()
            response = planner.call(method='fixed', cost='force', execute=True, timeout=TIMEOUT)
            waited = time.monotonic() - sent
            topic = planner.name(f'{CONTROLLER}/joint_trajectory')
            assert (f'execution: not sent: nothing subscribes to {topic} (waited 0.5 s): is the controller '
                    'running') in response.message
            print(f'no controller: answered {waited:.2f} s after the call')
            assert planner.set_parameters(controller__name='')[0].successful
            response = planner.call(method='fixed', cost='force', execute=True)
            assert response.message.endswith('execution: not sent: controller.name is empty (execution is off)')
        from base_reaction_planner_interfaces.srv import ExecuteLastPlan

        client = rig.client_node.create_client(ExecuteLastPlan, planner.name('execute_last_plan'))
        assert client.wait_for_service(timeout_sec=TIMEOUT)
        answer = call(client, ExecuteLastPlan.Request())
        assert not answer.success and answer.execution.code == ExecutionResult.NO_CONTROLLER
    finally:
        planner.close()


def test_execute_last_plan(rig, planner, params, controller, results):
    from base_reaction_planner_interfaces.msg import ExecutionResult
    from base_reaction_planner_interfaces.srv import ExecuteLastPlan

    fresh = rig.start_planner(dict(OVERRIDES))
    try:
        client = rig.client_node.create_client(ExecuteLastPlan, fresh.name('execute_last_plan'))
        assert client.wait_for_service(timeout_sec=TIMEOUT)
        nothing = call(client, ExecuteLastPlan.Request())
        assert (nothing.success, nothing.execution.code) == (False, ExecutionResult.NO_PLAN)
        assert nothing.message == 'nothing to execute: no plan has succeeded on this node yet'
    finally:
        fresh.close()
    response = planner.call(method='local', cost='force')  # plan only
    assert response.success and response.executable and 'execution' not in response.message
    time.sleep(0.3)
    assert controller.count() == 0
    client = rig.client_node.create_client(ExecuteLastPlan, planner.name('execute_last_plan'))
    assert client.wait_for_service(timeout_sec=TIMEOUT)
    before = len(results)
    answer = call(client, ExecuteLastPlan.Request())
    assert answer.success and answer.execution.code == ExecutionResult.SENT, answer.message
    assert answer.message == answer.execution.message
    wait_for(lambda: controller.count() == 1, what='the last plan at the controller')
    _assert_same_trajectory(controller.received[0][1], response.trajectory)
    assert _last_result(results, before + 1).code == ExecutionResult.SENT
    # the arm is now at the goal: the same plan again starts away from it
    wait_for(lambda: _joint_state_is(planner, list(response.trajectory.points[-1].positions)), what='the arm moved')
    again = call(client, ExecuteLastPlan.Request())
    assert not again.success and again.execution.code == ExecutionResult.START_MISMATCH, again.message


# ------------------------------------------------------------ action interface


@pytest.mark.skipif(control_msgs_action() is not None, reason='control_msgs is importable: the action is used')
def test_without_control_msgs_the_action_interface_falls_back_to_the_topic(rig, params):
    planner = rig.start_planner(dict(OVERRIDES, **{'controller.interface': 'action'}))
    try:
        with FakeTrajectoryController(planner.namespace, CONTROLLER, params['robot.joint_names'],
                                      params['start_positions']) as fake:
            wait_for(lambda: _joint_state_is(planner, params['start_positions']), what='joint_states')
            response = planner.call(method='fixed', cost='force', execute=True)
            assert ('(controller.interface is action but control_msgs cannot be imported: the trajectory goes on '
                    'the topic)') in response.message, response.message
            wait_for(lambda: fake.count() == 1, what='the trajectory on the topic')
            assert fake.received[0][0] == 'topic'
    finally:
        planner.close()


needs_control_msgs = pytest.mark.skipif(control_msgs_action() is None, reason=NO_CONTROL_MSGS)


def _action_planner(rig, **overrides):
    return rig.start_planner(dict(OVERRIDES, **{'controller.interface': 'action'}, **overrides))


@needs_control_msgs
def test_action_goal_carries_the_plan_and_the_tolerances_and_the_result_comes_back(rig, params):
    from base_reaction_planner_interfaces.msg import ExecutionResult

    planner = _action_planner(rig, **{'controller.goal_position_tolerance': 0.002,
                                      'controller.goal_velocity_tolerance': 0.01,
                                      'controller.goal_time_tolerance': 0.25})
    try:
        with FakeTrajectoryController(planner.namespace, CONTROLLER, params['robot.joint_names'],
                                      params['start_positions']) as fake:
            wait_for(lambda: _joint_state_is(planner, params['start_positions']), what='joint_states')
            response = planner.call(method='fixed', cost='force', execute=True)
            name = planner.name(f'{CONTROLLER}/follow_joint_trajectory')
            assert f'execution: {name} succeeded (error_code 0)' in response.message, response.message
            assert len(fake.goals) == 1 and fake.received[0][0] == 'action'
            goal = fake.goals[0]
            _assert_same_trajectory(goal.trajectory, response.trajectory)
            assert [t.name for t in goal.goal_tolerance] == list(params['robot.joint_names'])
            assert {(t.position, t.velocity, t.acceleration) for t in goal.goal_tolerance} == {(0.002, 0.01, 0.0)}
            assert (goal.goal_time_tolerance.sec, goal.goal_time_tolerance.nanosec) == (0, 250_000_000)
            fake.result_code, fake.result_string = -5, 'goal tolerance violated at joint_3'
            wait_for(lambda: _joint_state_is(planner, list(response.trajectory.points[-1].positions)),
                     what='the arm at the goal')
            back = planner.call(method='fixed', cost='force', goal=list(params['goal'][:2]) + [0.1], execute=True)
            assert 'error_code -5, "goal tolerance violated at joint_3"' in back.message, back.message
    finally:
        planner.close()
    assert ExecutionResult.FAILED < 0


@needs_control_msgs
def test_action_result_that_outlives_the_call_is_published_and_shutdown_cancels_the_goal(rig, params):
    from base_reaction_planner_interfaces.msg import ExecutionResult

    planner = _action_planner(rig, **{'controller.result_timeout': 0.0})
    received = []
    rig.client_node.create_subscription(ExecutionResult, planner.name(f'{NODE}/execution_result'),
                                        received.append, 10)
    try:
        with FakeTrajectoryController(planner.namespace, CONTROLLER, params['robot.joint_names'],
                                      params['start_positions'], result_delay=30.0) as fake:
            wait_for(lambda: _joint_state_is(planner, params['start_positions']), what='joint_states')
            response = planner.call(method='fixed', cost='force', execute=True)
            assert 'still running after' in response.message, response.message
            stopped = threading.Event()
            threading.Thread(target=lambda: (planner.node.stop_serving(), stopped.set()), daemon=True).start()
            assert fake.cancelled.wait(10.0), 'the controller goal was not cancelled on shutdown'
            assert stopped.wait(10.0)
            wait_for(lambda: any(r.code == ExecutionResult.CANCELLED for r in received),
                     what='the cancelled result on execution_result')
    finally:
        planner.close()
