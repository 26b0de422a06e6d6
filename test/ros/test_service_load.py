"""Load test: 4 concurrent clients, 200 mixed requests, one planner_node process.

benchmarks/service_load.py does the run (it is also a ``make bench`` row); here
every answer is checked: each good request equals the core's plan for the
same inputs (to 1e-12), each bad one has its error constant and a message.
The node's resident memory after the run is within a few MiB of its size
after the first 20 requests (both printed), no playback is still publishing
once the last one was due to end, and the node stops cleanly on SIGINT.
"""

from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest

from base_reaction_planner import parameters
from helpers.ros_rig import PARAMS_FILE, ROOT, assert_response_matches_plan, core_plan

spec = importlib.util.spec_from_file_location("service_load", ROOT / "benchmarks" / "service_load.py")
load = importlib.util.module_from_spec(spec)
sys.modules["service_load"] = load
spec.loader.exec_module(load)

GROWTH_KIB = 4 * 1024  # "within a few MiB"


@pytest.fixture(scope="module")
def result():
    return load.run()


def _expected(params):
    out = {}
    for kind in load.KINDS:
        if kind.expect != "SUCCESS":
            continue
        f = kind.fields
        out[kind.name] = core_plan(params, goal=f.get("goal"), duration=f.get("duration"),
                                   time_step=f.get("time_step"), method=f.get("method"), cost=f.get("cost"))
    return out


def test_every_request_is_answered_correctly(result):
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    assert result.rss_end_kib is not None and result.node_exit == 0, result.node_stderr[-4000:]  # it stayed up
    params = dict(parameters.read_params_file(PARAMS_FILE), **load.JOINT_4_LIMITS)
    expected = _expected(params)
    assert sum(k.name == "report" for k in result.sent) <= load.REPORT_AT_MOST
    assert {k.name for k in result.sent} == {k.name for k in load.KINDS}
    for kind, response in zip(result.sent, result.responses):
        assert response is not None, f"no reply to {kind.name}"
        assert response.error_code == getattr(PlanPointToPoint.Response, kind.expect), (kind.name, response.message)
        if kind.expect == "SUCCESS":
            assert_response_matches_plan(response, *expected[kind.name])
            assert ("zero-length motion" in response.message) == (kind.name == "at_rest"), response.message
        else:
            assert response.message and not response.trajectory.points


def test_memory_does_not_grow_and_no_playback_is_left_running(result):
    print(f"\nplanner_node VmRSS: {result.rss_warm_kib} KiB after {load.WARMUP} requests, "
          f"{result.rss_end_kib} KiB after {len(result.sent)}")
    assert result.node_exit == 0 and None not in (result.rss_warm_kib, result.rss_end_kib), result.node_stderr[-4000:]
    assert result.rss_end_kib - result.rss_warm_kib <= GROWTH_KIB
    assert result.quiet_after, "base_wrench still published after every playback should have ended"
    assert result.node_exit == 0, result.node_stderr
    # A reply to a priming request (load.prime) sent before Fast DDS matched the client's reader times out and
    # rclpy warns: expected, and harmless, since every request of the run itself is answered (checked above).
    stderr = "\n".join(line for line in result.node_stderr.splitlines()
                       if "failed to send response (timeout)" not in line
                       and line.strip() != "self.__service.service_send_response(response, header.request_id)")
    assert "Traceback" not in stderr and "Warning" not in stderr, result.node_stderr
    assert np.all(np.isfinite(result.latency))
