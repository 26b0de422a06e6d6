"""Time whole ``plan_point_to_point`` calls over ROS 2 (``make bench``): the default request, on the shipped arms.

The node (as ``planner_node`` runs it: MultiThreadedExecutor, with config/nasa_4dof.yaml, then
config/space_arm_7dof.yaml and config/station_arm_7dof.yaml with their URDFs as ``robot_description``) and a
client live in two rclpy contexts of this process and talk over Fast DDS on loopback. Each node has a
namespace of its own (this process's id in it), and every reply is checked to be its plan: the arm's joint
names and the request's number of samples. Another session's planner on the same ROS_DOMAIN_ID cannot
answer in its place.

Each call is an empty request, i.e. the configured defaults (method ``global``, cost ``combined``, which
plans the force and moment cases too (kept for a repeated request), plus the ``fixed`` baseline). Printed
per arm: how long the node took to load the compiled kernels in the background after it started; the
first call; then ``--calls`` calls (min, median, max): the wall time from send to reply, the reply's
``planning_time``, and the time outside planning (their difference), split into the node's own steps
measured in this process on the same request (reading the request, the ``fixed`` baseline, filling the
response) and the rest (executor and DDS).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # before rclpy: discovery stays on loopback
os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 101))

import rclpy  # noqa: E402
from rclpy.context import Context  # noqa: E402
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor  # noqa: E402
from rclpy.logging import LoggingSeverity  # noqa: E402

from base_reaction_planner.core import planner  # noqa: E402
from base_reaction_planner.ros import conversions as conv  # noqa: E402
from base_reaction_planner.ros.node import SERVICE_NAME, PlannerNode  # noqa: E402
from base_reaction_planner_interfaces.srv import PlanPointToPoint  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
from robot_description_params import params_text  # noqa: E402

CONFIG = Path(__file__).resolve().parents[1] / "config"
ARMS = {"report's arm (nasa_4dof.yaml)": ("nasa_4dof", False),
        "7-joint space arm (space_arm_7dof.yaml + .urdf)": ("space_arm_7dof", True),
        "heavy station arm (station_arm_7dof.yaml + .urdf)": ("station_arm_7dof", True)}
TIMEOUT = 120.0  # s per call


def _spin(executor):
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    return thread


def _any_node(params_file: Path, out: Path) -> Path:
    """The params file keyed for any node name ("/**"): the benchmark's node lives in its own namespace."""
    text = params_file.read_text(encoding="utf-8")
    out.write_text(text.replace("base_reaction_planner:\n  ros__parameters:", "/**:\n  ros__parameters:", 1),
                   encoding="utf-8")
    return out


def _spread(values) -> str:
    ms = [v * 1e3 for v in values]
    return f"{min(ms):.0f} / {statistics.median(ms):.0f} / {max(ms):.0f} ms"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=5, help="timed calls per arm after the first")
    parser.add_argument("--arm", action="append", choices=[name for name, _ in ARMS.values()],
                        help="only these arms (repeatable; default: all)")
    args = parser.parse_args()
    for index, (label, (name, urdf)) in enumerate(ARMS.items()):
        if args.arm and name not in args.arm:
            continue
        with tempfile.TemporaryDirectory() as tmp:
            cli_args = ["--ros-args", "--params-file", str(_any_node(CONFIG / f"{name}.yaml", Path(tmp) / "p.yaml"))]
            if urdf:
                extra = Path(tmp) / "robot_description.yaml"
                extra.write_text(params_text((CONFIG / f"{name}.urdf").read_text(encoding="utf-8")), encoding="utf-8")
                cli_args += ["--params-file", str(extra)]
            if bench(label, cli_args, f"/service_call_bench_{os.getpid()}_{index}", args.calls):
                return 1
    return 0


def _check_reply(reply, node) -> str:
    """'' if the reply is this node's plan of the default request (its arm's joints, from its start
    configuration, over its duration), else why not."""
    if not reply.success:
        return f"request failed: {reply.message}"
    configuration = node.configuration()
    names = list(configuration.chain.joint_names)
    if list(reply.trajectory.joint_names) != names:
        return (f"the reply is not from this benchmark's node: joints {list(reply.trajectory.joint_names)}, "
                f"the node's arm has {names}")
    problem = configuration.problem()
    first, last = reply.trajectory.points[0], reply.trajectory.points[-1]
    end = last.time_from_start.sec + 1e-9 * last.time_from_start.nanosec
    if abs(end - problem.duration) > 1e-6 or max(abs(a - b) for a, b in zip(first.positions,
                                                                           problem.start_positions)) > 1e-9:
        return f"the reply is not the default request's plan: it ends at {end:g} s, not {problem.duration:g} s"
    return ""


def _node_steps(node) -> tuple[float, float, float]:
    """(reading the request, the fixed baseline, filling the response) [s] for the default request, in process
    (the response filled from the fixed plan: the same number of samples as the default method's)."""
    configuration = node.configuration()
    started = time.perf_counter()
    resolved = conv.resolve_request(PlanPointToPoint.Request(), configuration, None)
    read = time.perf_counter() - started
    weights = planner.plan(resolved.problem, "fixed", "force").weights
    started = time.perf_counter()
    fixed = planner.plan(resolved.problem, "fixed", resolved.cost, weights=weights)
    baseline = time.perf_counter() - started
    started = time.perf_counter()
    conv.fill_response(PlanPointToPoint.Response(), resolved, planner.PlanResult(fixed, fixed, "", baseline))
    return read, baseline, time.perf_counter() - started


def bench(label: str, cli_args: list[str], namespace: str, calls: int) -> int:
    server_ctx, client_ctx = Context(), Context()
    rclpy.init(context=server_ctx)
    rclpy.init(context=client_ctx)
    started = time.perf_counter()
    node = PlannerNode(context=server_ctx, cli_args=cli_args, namespace=namespace)
    node.get_logger().set_level(LoggingSeverity.WARN)  # the table, not one log line per plan
    server = MultiThreadedExecutor(context=server_ctx)
    server.add_node(node)
    client_node = rclpy.create_node("service_call_bench", context=client_ctx, namespace=namespace)
    client_exec = SingleThreadedExecutor(context=client_ctx)
    client_exec.add_node(client_node)
    threads = [_spin(server), _spin(client_exec)]
    client = client_node.create_client(PlanPointToPoint, f"{namespace}/{SERVICE_NAME}")
    try:
        if not client.wait_for_service(timeout_sec=30.0):
            print("service did not appear", file=sys.stderr)
            return 1
        node.kernels_loaded(timeout=60.0)
        warm = time.perf_counter() - started
        totals, planning = [], []
        for k in range(calls + 1):
            done = threading.Event()
            sent = time.perf_counter()
            future = client.call_async(PlanPointToPoint.Request())
            future.add_done_callback(lambda _f: done.set())
            if not done.wait(TIMEOUT):
                print(f"no reply within {TIMEOUT:g} s", file=sys.stderr)
                return 1
            elapsed = time.perf_counter() - sent
            reply = future.result()
            problem = _check_reply(reply, node)
            if problem:
                print(f"{label}: {problem}", file=sys.stderr)
                return 1
            if k == 0:
                first = elapsed
            else:
                totals.append(elapsed)
                planning.append(reply.planning_time)
        outside = [t - p for t, p in zip(totals, planning)]
        read, baseline, fill = _node_steps(node)
        rest = statistics.median(outside) - read - baseline - fill
        print(f"\n{label}: default request (method {node.get_parameter('method').value}, cost "
              f"{node.get_parameter('cost').value}, {len(reply.trajectory.points)} points) over ROS 2 / Fast DDS "
              f"(loopback), node {namespace}", flush=True)
        print(f"  node start to kernels loaded {warm:.2f} s; first call {first * 1e3:.0f} ms")
        print(f"  {calls} calls, min / median / max: reply {_spread(totals)}, planning_time {_spread(planning)}, "
              f"outside planning {_spread(outside)}")
        rest_text = f"{rest * 1e3:.1f} ms" if rest > 0 else "none left (within the spread)"
        print(f"  outside planning (median): reading the request {read * 1e3:.1f} ms, fixed baseline "
              f"{baseline * 1e3:.1f} ms, response {fill * 1e3:.1f} ms (timed apart, once); the rest, executor "
              f"and DDS: {rest_text}")
    finally:
        client.destroy()
        for executor, thread in zip((server, client_exec), threads):
            executor.shutdown()
            thread.join(timeout=5)
        node.destroy_node()
        client_node.destroy_node()
        rclpy.shutdown(context=server_ctx)
        rclpy.shutdown(context=client_ctx)
    return 0


if __name__ == "__main__":
    sys.exit(main())
