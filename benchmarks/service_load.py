"""Stress the planning service (``make bench``; test/ros/test_service_load.py runs it with checks).

One ``planner_node`` process (config/nasa_4dof.yaml, realtime playback, as
``make run`` starts it) and ``CLIENTS`` clients in this process, each its own
rclpy node, send ``REQUESTS`` mixed requests at once: good ones of every
method (``report`` a few times, with few steps), malformed ones, goals out of
reach, timing too tight, a singular line, a goal at the start. The node
queues them (one at a time). Prints the node's resident memory after the
first ``WARMUP`` requests and after all of them, requests per second, and the
latency (send to reply) per request kind: p50 and p99.

Every process runs with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # before rclpy: discovery stays on loopback
os.environ.pop("ROS_STATIC_PEERS", None)
os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 101))

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PARAMS = ROOT / "config" / "nasa_4dof.yaml"
JOINT_4_LIMITS = {"joint_limits.joint_4.has_position_limits": True, "joint_limits.joint_4.min_position": -6.5,
                  "joint_limits.joint_4.max_position": 6.5}
"""The report arm has no joint limits: joint_4 gets wide ones (never reached), so a start can lie outside them."""
REQUESTS, CLIENTS, WARMUP = 200, 4, 20
REPORT_AT_MOST = 3
NAN = float("nan")
SHOULDER = (0.5, 0.0, 0.0)
START_POINT = (1.5000000001541625, 0.49999999836775894, 0.500000005713545)  # FK of the default start


@dataclass(frozen=True)
class Kind:
    """One kind of request: its fields and the answer it must get (``SUCCESS`` or an error constant)."""

    name: str
    fields: dict
    expect: str


KINDS = (
    Kind("fixed", dict(method="fixed", cost="force"), "SUCCESS"),
    Kind("fixed_other_goal", dict(method="fixed", cost="moment", goal=(1.3, -0.4, 0.3), duration=2.5), "SUCCESS"),
    Kind("pinv", dict(method="pinv", cost="force"), "SUCCESS"),
    Kind("local", dict(method="local", cost="force", time_step=0.25), "SUCCESS"),
    Kind("local_combined", dict(method="local", cost="combined", goal=(1.25, -0.45, 0.25), time_step=0.25),
         "SUCCESS"),
    Kind("global", dict(method="global", cost="force"), "SUCCESS"),
    Kind("report", dict(method="report", cost="force", time_step=1.0), "SUCCESS"),
    Kind("at_rest", dict(method="global", goal=START_POINT), "SUCCESS"),
    Kind("nan_duration", dict(duration=NAN), "INVALID_REQUEST"),
    Kind("unknown_method", dict(method="bogus"), "INVALID_REQUEST"),
    Kind("three_start_positions", dict(start_positions=[0.0, 0.37, -1.1]), "INVALID_REQUEST"),
    Kind("start_outside_limits", dict(start_positions=[0.0, 0.37183426, -1.10714872, 2e9]), "INVALID_START_STATE"),
    Kind("out_of_reach", dict(goal=(5.0, 0.0, 0.0)), "GOAL_UNREACHABLE"),
    Kind("too_slow", dict(method="fixed", max_acceleration=0.1), "INFEASIBLE_TIMING"),
    Kind("through_the_shoulder", dict(method="fixed", goal=tuple(2 * s - p for s, p in zip(SHOULDER, START_POINT)),
                                      max_acceleration=10.0), "SINGULAR_PATH"),
)


def schedule(count: int = REQUESTS, seed: int = 8) -> list[Kind]:
    """``count`` kinds in a fixed random order: one of each first (within the warm-up, so the memory after it
    has seen every code path), then random ones; ``report`` at most REPORT_AT_MOST times."""
    rng = random.Random(seed)
    first = list(KINDS)
    rng.shuffle(first)
    others = [k for k in KINDS if k.name != "report"]
    rest = [KINDS[6]] * (REPORT_AT_MOST - 1) + [rng.choice(others) for _ in range(count - len(first) - 2)]
    rng.shuffle(rest)
    return first + rest


def make_request(fields: dict):
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    req = PlanPointToPoint.Request()
    for name, value in fields.items():
        if name == "goal":
            req.goal.x, req.goal.y, req.goal.z = (float(v) for v in value)
        elif name == "start_positions":
            req.start_positions = [float(v) for v in value]
        else:
            setattr(req, name, value)
    return req


def resident_kib(pid: int) -> int | None:
    """VmRSS of a process [KiB]; None once it has exited (a zombie has none)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def start_node(namespace: str) -> subprocess.Popen:
    script = Path(sys.executable).with_name("planner_node")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "base_reaction_planner.ros.node"]
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    limits = [arg for name, value in JOINT_4_LIMITS.items() for arg in ("-p", f"{name}:={str(value).lower()}")]
    return subprocess.Popen([*command, "--ros-args", "--params-file", str(PARAMS), *limits, "-r", f"__ns:={namespace}",
                             "--log-level", "warn"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def prime(client, attempts: int = 10, timeout: float = 3.0) -> None:
    """One answered (malformed, so cheap) request per client before the run.

    Fast DDS may announce a new process's service before the server has
    matched this client's reply reader; a reply sent in that window is lost.
    Resending until one answer arrives closes the window, so every request
    of the run itself gets its answer or counts as a failure.
    """
    for _ in range(attempts):
        done = threading.Event()
        future = client.call_async(make_request({"method": "no_such_method"}))
        future.add_done_callback(lambda _f, d=done: d.set())
        if done.wait(timeout):
            return
    raise RuntimeError(f"no answer from {client.srv_name} after {attempts} tries")


@dataclass
class LoadResult:
    sent: list  # Kind per request, in send order per client
    responses: list  # the response of each request (None: none came)
    latency: list  # [s] send → reply
    rss_warm_kib: int | None  # after the first WARMUP requests (None: the node had exited)
    rss_end_kib: int | None
    wall: float  # [s] the whole run after the warm-up
    quiet_after: bool  # no base_wrench message once the last playback was due to end
    node_exit: int
    node_stderr: str
    failures: list = field(default_factory=list)


def run(count: int = REQUESTS, clients: int = CLIENTS, warmup: int = WARMUP, timeout: float = 120.0) -> LoadResult:
    """Run the load against a fresh planner_node process; see the module doc."""
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    namespace = f"/load_{os.getpid()}"
    child = start_node(namespace)
    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    nodes = [rclpy.create_node(f"load_client_{os.getpid()}_{i}", context=context) for i in range(clients)]
    for node in nodes:
        executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    last_wrench = [0.0]
    sub = nodes[0].create_subscription(WrenchStamped, f"{namespace}/base_wrench",
                                       lambda _m: last_wrench.__setitem__(0, time.monotonic()),
                                       QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    kinds = schedule(count)
    responses, latency = [None] * count, [float("nan")] * count
    try:
        cli = [node.create_client(PlanPointToPoint, f"{namespace}/plan_point_to_point") for node in nodes]
        for c in cli:
            if not c.wait_for_service(timeout_sec=30.0):
                raise RuntimeError("the planner_node service did not appear")
            prime(c)

        def serve(indices):
            threads = []
            for i in range(clients):
                mine = indices[i::clients]

                def work(mine=mine, client=cli[i]):
                    for k in mine:
                        done = threading.Event()
                        sent = time.perf_counter()
                        future = client.call_async(make_request(kinds[k].fields))
                        future.add_done_callback(lambda _f, d=done: d.set())
                        if done.wait(timeout):
                            latency[k] = time.perf_counter() - sent
                            responses[k] = future.result()

                threads.append(threading.Thread(target=work))
            for t in threads:
                t.start()
            for t in threads:
                t.join()

        serve(list(range(warmup)))
        rss_warm = resident_kib(child.pid)
        started = time.perf_counter()
        serve(list(range(warmup, count)))
        wall = time.perf_counter() - started
        rss_end = resident_kib(child.pid)
        # The last playback (realtime) ends at most the longest duration after the last reply.
        longest = max(k.fields.get("duration", 2.0) for k in KINDS)
        time.sleep(longest + 0.5)
        quiet_since = time.monotonic()
        time.sleep(1.0)
        quiet = last_wrench[0] < quiet_since
    finally:
        nodes[0].destroy_subscription(sub)
        executor.shutdown(timeout_sec=5.0)
        spinner.join(timeout=10.0)
        for node in nodes:
            node.destroy_node()
        rclpy.shutdown(context=context)
        if child.poll() is None:
            child.send_signal(signal.SIGINT)
        try:
            _, err = child.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            child.kill()
            _, err = child.communicate()
    return LoadResult(kinds, responses, latency, rss_warm, rss_end, wall, quiet, child.returncode, err)


def table(result: LoadResult) -> str:
    lines = [f"service load: {len(result.sent)} requests from {CLIENTS} clients to one planner_node "
             f"(queued, one at a time), {len(result.sent) - WARMUP} after a warm-up of {WARMUP}: "
             f"{(len(result.sent) - WARMUP) / result.wall:.1f} requests/s",
             f"node resident memory: {result.rss_warm_kib / 1024:.1f} MiB after {WARMUP} requests, "
             f"{result.rss_end_kib / 1024:.1f} MiB after {len(result.sent)}",
             "", f"{'request':<22} {'count':>5} {'p50 [ms]':>9} {'p99 [ms]':>9} {'plan p50':>9}  answer"]
    for kind in KINDS:
        lat = [t for k, t in zip(result.sent, result.latency) if k.name == kind.name]
        plan = [r.planning_time for k, r in zip(result.sent, result.responses) if k.name == kind.name and r]
        if lat:
            p50, p99 = np.percentile(lat, [50, 99]) * 1e3
            planned = f"{np.median(plan) * 1e3:9.0f}" if kind.expect == "SUCCESS" and plan else f"{'-':>9}"
            lines.append(f"{kind.name:<22} {len(lat):>5} {p50:>9.0f} {p99:>9.0f} {planned}  {kind.expect}")
    lines.append("latency: send to reply, including the wait behind requests queued before it; plan p50: the "
                 "service's planning_time (main plan, without the fixed baseline)")
    return "\n".join(lines)


def main() -> int:
    result = run()
    if result.rss_warm_kib is None or result.rss_end_kib is None or result.node_exit != 0:
        print(f"planner_node exited ({result.node_exit}) during the run; its stderr ends:\n"
              f"{result.node_stderr[-4000:]}", file=sys.stderr)
        return 1
    print(table(result))
    missing = sum(r is None for r in result.responses)
    if missing:
        print(f"{missing} requests got no reply", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
