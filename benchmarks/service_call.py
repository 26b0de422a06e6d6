"""Time whole ``plan_point_to_point`` calls over ROS 2 (``make bench``): the default request, on both shipped arms.

The node (as ``planner_node`` runs it: MultiThreadedExecutor, with
config/nasa_4dof.yaml, then config/space_arm_7dof.yaml and its URDF as
``robot_description``) and a client live in two rclpy contexts of this process
and talk over Fast DDS on loopback. Each call is an empty request, i.e. the
configured defaults (method ``global``, cost ``combined``, which plans the
force and moment cases too, plus the ``fixed`` baseline). Wall time from send
to reply, after one warm-up call.
"""

from __future__ import annotations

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

from base_reaction_planner.ros.node import PlannerNode  # noqa: E402
from base_reaction_planner_interfaces.srv import PlanPointToPoint  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
from robot_description_params import params_text  # noqa: E402

CONFIG = Path(__file__).resolve().parents[1] / "config"
ARMS = {"report's arm (nasa_4dof.yaml)": (CONFIG / "nasa_4dof.yaml", None),
        "7-joint space arm (space_arm_7dof.yaml + .urdf)": (CONFIG / "space_arm_7dof.yaml",
                                                            CONFIG / "space_arm_7dof.urdf")}
CALLS = 5


def _spin(executor):
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    return thread


def main() -> int:
    for label, (params, urdf) in ARMS.items():
        with tempfile.TemporaryDirectory() as tmp:
            cli_args = ["--ros-args", "--params-file", str(params)]
            if urdf is not None:
                extra = Path(tmp) / "robot_description.yaml"
                extra.write_text(params_text(urdf.read_text(encoding="utf-8")), encoding="utf-8")
                cli_args += ["--params-file", str(extra)]
            if bench(label, cli_args):
                return 1
    return 0


def bench(label: str, cli_args: list[str]) -> int:
    server_ctx, client_ctx = Context(), Context()
    rclpy.init(context=server_ctx)
    rclpy.init(context=client_ctx)
    node = PlannerNode(context=server_ctx, cli_args=cli_args)
    node.get_logger().set_level(LoggingSeverity.WARN)  # the table, not one log line per plan
    server = MultiThreadedExecutor(context=server_ctx)
    server.add_node(node)
    client_node = rclpy.create_node("service_call_bench", context=client_ctx)
    client_exec = SingleThreadedExecutor(context=client_ctx)
    client_exec.add_node(client_node)
    threads = [_spin(server), _spin(client_exec)]
    client = client_node.create_client(PlanPointToPoint, "plan_point_to_point")
    try:
        if not client.wait_for_service(timeout_sec=30.0):
            print("service did not appear", file=sys.stderr)
            return 1
        times = []
        for k in range(CALLS + 1):
            done = threading.Event()
            start = time.perf_counter()
            future = client.call_async(PlanPointToPoint.Request())
            future.add_done_callback(lambda _f: done.set())
            if not done.wait(60.0):
                print("no reply within 60 s", file=sys.stderr)
                return 1
            elapsed = time.perf_counter() - start
            reply = future.result()
            if not reply.success:
                print(f"request failed: {reply.message}", file=sys.stderr)
                return 1
            if k:
                times.append(elapsed)
        print(f"\n{label}: service call, default request (method {node.get_parameter('method').value}, "
              f"cost {node.get_parameter('cost').value}), {CALLS} calls over ROS 2 / Fast DDS (loopback): "
              f"min {min(times) * 1e3:.0f} ms, median {statistics.median(times) * 1e3:.0f} ms, "
              f"max {max(times) * 1e3:.0f} ms; planning_time of the last {reply.planning_time * 1e3:.0f} ms")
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
