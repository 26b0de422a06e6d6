#!/usr/bin/env python3
"""`make demo`: the planner node end to end, on the report's example.

1. starts ``planner_node`` as a child process with config/nasa_4dof.yaml;
2. waits for its ``plan_point_to_point`` service;
3. calls it for the report's example (§8.1: r_i = FK(q0) -> r_f, T = 2 s,
   |a|max = 2 m/s^2, the configured method) with each cost case: force,
   moment, combined; and once with a bad request, to show an error reply;
4. prints a summary table (peak / RMS force and moment, cost integral, the
   ``fixed`` baseline's figures, planning time, executable);
5. listens on ``base_wrench`` and prints a few of the messages received;
6. writes plots of |F0|(t) and |N0|(t) of the three replies to out/demo/;
7. stops the node with SIGINT and checks that it exits with status 0.

The network rule holds here as everywhere: this process and the node run with
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (forced), and a ROS_DOMAIN_ID (the
Makefile's, or one picked from the process id).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

# Before rclpy is imported (by anything): DDS discovery on loopback only.
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_STATIC_PEERS', None)
os.environ.setdefault('ROS_DOMAIN_ID', str(1 + os.getpid() % 101))
if not os.environ.get('AMENT_PREFIX_PATH'):
    os.environ['AMENT_PREFIX_PATH'] = sys.prefix

ROOT = Path(__file__).resolve().parent.parent
PARAMS_FILE = ROOT / 'config' / 'nasa_4dof.yaml'
OUT_DIR = ROOT / 'out' / 'demo'
CASES = ('force', 'moment', 'combined')
TIMEOUT = 120.0  # s, per service call (and for the service to appear)


def _node_command() -> list[str]:
    script = Path(sys.executable).with_name('planner_node')
    command = [str(script)] if script.exists() else [sys.executable, '-m', 'base_reaction_planner.planner_node']
    return [*command, '--ros-args', '--params-file', str(PARAMS_FILE)]


def _call(client, request, timeout=TIMEOUT):
    future = client.call_async(request)
    done = threading.Event()
    future.add_done_callback(lambda _f: done.set())
    if not done.wait(timeout):
        raise RuntimeError(f'no reply from {client.srv_name} within {timeout:g} s')
    return future.result()


def _table(rows) -> str:
    header = ('cost', 'method', 'peak|F0| N', 'rms|F0| N', 'peak|N0| Nm', 'rms|N0| Nm', 'cost int.',
              'base peak|F0|', 'base peak|N0|', 'base cost int.', 'plan s', 'executable')
    lines = [header] + rows
    widths = [max(len(str(line[i])) for line in lines) for i in range(len(header))]
    out = []
    for k, line in enumerate(lines):
        out.append('  '.join(str(v).rjust(w) for v, w in zip(line, widths)))
        if k == 0:
            out.append('  '.join('-' * w for w in widths))
    return '\n'.join(out)


def _plot(responses: dict, method: str) -> list[Path]:
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    OUT_DIR.mkdir(parents=True, exist_ok=True)
    written = []
    colors = {'force': 'tab:blue', 'moment': 'tab:red', 'combined': 'tab:green'}
    for quantity, label, unit, attr in (('force', '|F0|', 'N', 'force'), ('moment', '|N0|', 'N m', 'torque')):
        fig = Figure(figsize=(9, 4.5), dpi=110)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(1, 1, 1)
        for case, res in responses.items():
            t = np.array([p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in res.trajectory.points])
            v = np.array([[getattr(w.wrench, attr).x, getattr(w.wrench, attr).y, getattr(w.wrench, attr).z]
                          for w in res.base_wrench])
            ax.plot(t, np.linalg.norm(v, axis=1), color=colors[case], label=f'cost = {case}')
        ax.set_xlabel('t [s]')
        ax.set_ylabel(f'{label} [{unit}]')
        ax.set_title(f'Base reaction {label} from the plan_point_to_point replies (method {method})')
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.subplots_adjust(bottom=0.16)
        fig.text(0.01, 0.01, "The report's NASA 4-DOF example; link lengths, masses and inertias are this "
                 "project's assumptions.", fontsize=7, color='0.4')
        path = OUT_DIR / f'base_{quantity}_by_cost.png'
        fig.savefig(path)
        written.append(path)
    return written


def main() -> int:
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from base_reaction_planner.core import config
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    params = config.read_params_file(PARAMS_FILE)
    print(f"demo: ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']} "
          f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}")
    print(f'demo: starting {" ".join(_node_command())}')
    node_proc = subprocess.Popen(_node_command(), env=dict(os.environ), stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True)
    node_log: list[str] = []
    reader = threading.Thread(target=lambda: node_log.extend(node_proc.stdout), daemon=True)
    reader.start()

    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node('planner_demo_client', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    received: list[tuple[float, WrenchStamped]] = []
    node.create_subscription(WrenchStamped, 'base_wrench', lambda m: received.append((time.monotonic(), m)),
                             QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    client = node.create_client(PlanPointToPoint, 'plan_point_to_point')
    status = 0
    try:
        started = time.monotonic()
        if not client.wait_for_service(timeout_sec=TIMEOUT):
            raise RuntimeError('the planner service did not appear')
        print(f'demo: service /plan_point_to_point is up after {time.monotonic() - started:.1f} s')
        deadline = time.monotonic() + 10.0
        while node.count_publishers('base_wrench') < 1 and time.monotonic() < deadline:
            time.sleep(0.05)

        method = params['method']
        print(f"demo: the report's example: q0 = {params['start_positions']}, r_f = {params['goal']} m, "
              f"T = {params['duration']:g} s, |a|max = {params['max_acceleration']:g} m/s^2, method {method}")
        responses, rows, counts = {}, [], {}
        for case in CASES:
            request = PlanPointToPoint.Request()  # zero / empty fields: the node's parameters
            request.cost = case
            before = len(received)
            res = _call(client, request)
            if not res.success:
                raise RuntimeError(f'cost {case}: error {res.error_code}: {res.message}')
            responses[case] = res
            rows.append((case, method, f'{res.peak_force:.3f}', f'{res.rms_force:.3f}', f'{res.peak_moment:.3f}',
                         f'{res.rms_moment:.3f}', f'{res.cost_integral:.5g}', f'{res.baseline_peak_force:.3f}',
                         f'{res.baseline_peak_moment:.3f}', f'{res.baseline_cost_integral:.5g}',
                         f'{res.planning_time:.2f}', 'yes' if res.executable else 'NO'))
            # realtime playback: wait for this plan's samples before the next request stops it
            n = len(res.base_wrench)
            wait_until = time.monotonic() + res.trajectory.points[-1].time_from_start.sec + 3.0
            while len(received) - before < n and time.monotonic() < wait_until:
                time.sleep(0.05)
            counts[case] = (len(received) - before, n)

        print()
        print(_table(rows))
        print('  (baseline = the fixed method on the same path; cost integrals in the case\'s own units: '
              'N^2 s, N^2 m^2 s, dimensionless s for combined)')
        print()
        for case, (got, n) in counts.items():
            print(f'demo: base_wrench: {got} of {n} samples received for cost {case}')
        print('demo: a few base_wrench messages (the last plan, realtime playback):')
        last = [m for _, m in received[-counts['combined'][0]:]] if counts['combined'][0] else []
        for msg in last[:3] + last[len(last) // 2:len(last) // 2 + 1] + last[-1:]:
            f, n = msg.wrench.force, msg.wrench.torque
            print(f'  stamp {msg.header.stamp.sec}.{msg.header.stamp.nanosec:09d} frame {msg.header.frame_id}: '
                  f'F0 = ({f.x:+.4f}, {f.y:+.4f}, {f.z:+.4f}) N, N0 = ({n.x:+.4f}, {n.y:+.4f}, {n.z:+.4f}) N m')
        if any(got == 0 for got, _ in counts.values()):
            status = 1
            print('demo: ERROR: no base_wrench messages received for some plan', file=sys.stderr)

        bad = PlanPointToPoint.Request()
        bad.max_acceleration = 0.1
        res = _call(client, bad)
        print(f'demo: a bad request (max_acceleration 0.1 m/s^2): success={res.success} '
              f'error_code={res.error_code}: {res.message}')
        if res.success or res.error_code != PlanPointToPoint.Response.INFEASIBLE_TIMING:
            status = 1

        for path in _plot(responses, method):
            print(f'demo: wrote {path.relative_to(ROOT)}')
    except Exception as exc:  # report, then still stop the node
        print(f'demo: ERROR: {exc}', file=sys.stderr)
        status = 1
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        if node_proc.poll() is None:
            node_proc.send_signal(signal.SIGINT)
        try:
            code = node_proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            node_proc.kill()
            code = node_proc.wait(timeout=10)
            print('demo: ERROR: the node did not stop on SIGINT; killed', file=sys.stderr)
            status = 1
        reader.join(timeout=5)
        print(f'demo: node stopped with SIGINT, exit code {code}')
        if code != 0:
            status = 1
            print('demo: node output:\n' + ''.join(node_log), file=sys.stderr)
    print('demo: OK' if status == 0 else 'demo: FAILED')
    return status


if __name__ == '__main__':
    sys.exit(main())
