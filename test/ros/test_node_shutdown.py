"""Shutting the node down during a long plan: the plan is cancelled, the client answered, the process gone.

What these tests prove:

* In-process: :meth:`PlannerNode.stop_serving` during the 7-joint arm's
  default request (a global plan of several seconds) answers it CANCELLED,
  "node shutting down: the plan was cancelled", well before the plan would
  have ended; a request after that is answered at once, CANCELLED, "... the
  request was not planned".
* The ``planner_node`` console script, sent SIGINT (once, twice as ``ros2
  launch`` delivers Ctrl-C, or SIGTERM) during that plan: the client gets
  the CANCELLED answer, a request queued behind it gets one too, the process
  exits 0 within a few seconds of the signal (the measured figure is
  printed; the aim is under a second, the bound here is generous for a
  loaded machine), and stderr has no traceback and no "never retrieved".
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from base_reaction_planner import parameters
from helpers.paths import ROOT
from helpers.ros_rig import (
    TIMEOUT,
    call_fresh,
    compile_kernels,
    make_request,
    unique_namespace,
    wait_for,
)

ARM_PARAMS = ROOT / 'config' / 'space_arm_7dof.yaml'
ARM_URDF = ROOT / 'config' / 'space_arm_7dof.urdf'
NODE = parameters.NODE_NAME
EXIT_BOUND = 3.0  # s from the signal to the exit: generous (the aim is < 1 s; printed)
PLAN_RUNNING = 2.0  # s after the request: inside the plan (which takes 9-15 s here)


@pytest.fixture(scope='module')
def srv():
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    return PlanPointToPoint


@pytest.fixture(scope='module')
def arm_files(tmp_path_factory):
    """The space arm's params keyed for any node name, and a params file with its URDF as robot_description."""
    directory = tmp_path_factory.mktemp('arm')
    params = directory / 'space_arm_7dof.yaml'
    params.write_text(yaml.safe_dump({'/**': yaml.safe_load(ARM_PARAMS.read_text())[NODE]}))
    description = directory / 'robot_description.yaml'
    subprocess.run([sys.executable, str(ROOT / 'tools' / 'robot_description_params.py'), str(ARM_URDF),
                    str(description)], check=True, timeout=60)
    return params, description


@pytest.fixture(scope='module')
def compiled_kernels():
    """The global method's compiled kernels loaded (and on disk for the child processes): not cancellable."""
    compile_kernels()


def _responses(futures):
    return [f.result() if f.done() else None for f in futures]


def test_stop_serving_cancels_the_running_plan_and_refuses_the_next(rig, arm_files, srv, compiled_kernels):
    params, _ = arm_files
    planner = rig.start_planner({'robot_description': ARM_URDF.read_text(encoding='utf-8')}, params_file=params)
    try:
        assert planner.call(method='fixed', cost='force').success  # the 7-joint arm, served
        future = planner.client.call_async(make_request())  # its default request: global, several seconds
        wait_for(lambda: planner.node.requests_in_progress() == 1, what='the plan to start')
        time.sleep(PLAN_RUNNING)
        assert not future.done()
        started = time.monotonic()
        assert planner.node.stop_serving()
        stopped = time.monotonic() - started
        wait_for(future.done, what='the answer of the cancelled plan')
        response = future.result()
        print(f'stop_serving returned {stopped:.3f} s after it was called')
        assert (response.success, response.error_code) == (False, srv.Response.CANCELLED)
        assert response.message == 'node shutting down: the plan was cancelled'
        assert not response.executable and len(response.trajectory.points) == 0
        assert stopped < EXIT_BOUND
        later = planner.call(method='fixed', cost='force')
        assert (later.success, later.error_code) == (False, srv.Response.CANCELLED)
        assert later.message == 'node shutting down: the request was not planned'
    finally:
        planner.close()


def _planner_node_command():
    script = Path(sys.executable).with_name('planner_node')
    return [str(script)] if script.exists() else [sys.executable, '-m', 'base_reaction_planner.ros.node']


@pytest.mark.parametrize('signals', [('SIGINT',), ('SIGINT', 'SIGINT'), ('SIGTERM',)],
                         ids=['sigint', 'double_sigint', 'sigterm'])
def test_console_script_answers_and_exits_on_a_signal_during_a_long_plan(rig, arm_files, srv, compiled_kernels,
                                                                         signals):
    params, description = arm_files
    namespace = unique_namespace('brp_stop')
    env = dict(os.environ, PYTHONUNBUFFERED='1')
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST' and 1 <= int(env['ROS_DOMAIN_ID']) <= 101
    child = subprocess.Popen(
        [*_planner_node_command(), '--ros-args', '--params-file', str(params), '--params-file', str(description),
         '-r', f'__ns:={namespace}'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    client = rig.client_node.create_client(srv, f'{namespace}/plan_point_to_point')
    try:
        assert client.wait_for_service(timeout_sec=TIMEOUT), 'the child node never offered its service'
        warm = call_fresh(client, make_request(method='fixed', cost='force'))  # both ways matched
        assert warm.success, warm.message
        long_plan = client.call_async(make_request())  # the default request: global, several seconds
        queued = client.call_async(make_request(method='fixed', cost='force'))  # waits behind it
        time.sleep(PLAN_RUNNING)
        assert child.poll() is None and not long_plan.done() and not queued.done()
        sent = time.monotonic()
        for name in signals:
            child.send_signal(getattr(signal, name))
            time.sleep(0.05)
        code = child.wait(timeout=30)
        exited = time.monotonic() - sent
        out, err = child.communicate(timeout=10)
        print(f'{"+".join(signals)}: exit code {code} {exited:.3f} s after the signal')
        assert code == 0, err
        assert 'Traceback' not in err and 'never retrieved' not in err, err
        assert exited < EXIT_BOUND, (exited, err)
        wait_for(lambda: long_plan.done() and queued.done(), timeout=5.0, what='both answers')
        first, second = _responses([long_plan, queued])
        assert (first.success, first.error_code, first.message) == (
            False, srv.Response.CANCELLED, 'node shutting down: the plan was cancelled')
        assert (second.success, second.error_code, second.message) == (
            False, srv.Response.CANCELLED, 'node shutting down: the request was not planned')
        assert 'request cancelled: node shutting down' in err + out
    finally:
        rig.client_node.destroy_client(client)
        if child.poll() is None:
            child.kill()
            child.communicate(timeout=10)


def test_stop_serving_says_so_when_the_plan_does_not_stop_in_time(rig, srv, monkeypatch):
    """A plan that does not check (here: one second of sleep) is waited for up to the timeout, then reported."""
    from base_reaction_planner.core import planner as core_planner

    def uncancellable(*args, **kwargs):
        time.sleep(1.0)
        raise RuntimeError('done sleeping')

    planner = rig.start_planner()
    try:
        monkeypatch.setattr(core_planner, 'plan_with_baseline', uncancellable)
        future = planner.client.call_async(make_request(method='fixed'))
        wait_for(lambda: planner.node.requests_in_progress() == 1, what='the plan to start')
        started = time.monotonic()
        assert planner.node.stop_serving(timeout=0.2) is False
        assert 0.2 <= time.monotonic() - started < 0.9
        wait_for(future.done, what='the answer')
        assert future.result().error_code == srv.Response.INTERNAL_ERROR
        assert planner.node.stop_serving(timeout=1.0) is True
    finally:
        planner.close()
