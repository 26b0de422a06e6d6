#!/usr/bin/env python3
"""`make demo`: the planner node end to end, on the report's arm and on the 7-joint space arm.

For each arm:

1. starts ``planner_node`` as a child process with the arm's params file
   (and, for the space arm, its URDF as ``robot_description``);
2. waits for its ``plan_point_to_point`` service;
3. calls it: the report's example (§8.1: r_i = FK(q0) -> r_f, T = 2 s,
   |a|max = 2 m/s^2, the configured method) for each cost case (force,
   moment, combined); the space arm's default motion with `fixed`, `pinv`
   and `global` (cost force);
4. prints a summary table (peak / RMS force and moment, cost integral, the
   ``fixed`` baseline's figures, planning time, executable);
5. listens on ``base_wrench`` and prints a few of the messages received;
6. sends a bad request (the report's arm: an infeasible acceleration bound;
   the space arm: the same motion in 1 s, which breaks its joint limits) and
   shows the error reply;
7. writes plots of |F0|(t) and |N0|(t) of the replies to out/demo/<arm>/;
8. stops the node with SIGINT and checks that it exits with status 0.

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
from dataclasses import dataclass
from pathlib import Path

# Before rclpy is imported (by anything): DDS discovery on loopback only.
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_STATIC_PEERS', None)
os.environ.setdefault('ROS_DOMAIN_ID', str(1 + os.getpid() % 101))
if not os.environ.get('AMENT_PREFIX_PATH'):
    os.environ['AMENT_PREFIX_PATH'] = sys.prefix

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / 'config'
OUT_DIR = ROOT / 'out' / 'demo'
CASES = ('force', 'moment', 'combined')
TIMEOUT = 300.0  # s, per service call (and for the service to appear)


@dataclass(frozen=True)
class Arm:
    """One arm of the demo: its files, the requests (method, cost; '' = the node's parameter), a bad one."""

    name: str
    params_file: Path
    urdf: Path | None
    requests: tuple[tuple[str, str], ...]
    bad_request: dict
    bad_code: str
    note: str


ARMS = (
    Arm('nasa_4dof', CONFIG / 'nasa_4dof.yaml', None, tuple(('', case) for case in CASES),
        {'max_acceleration': 0.1}, 'INFEASIBLE_TIMING',
        "The report's NASA 4-DOF example; link lengths, masses and inertias are this project's assumptions."),
    Arm('space_arm_7dof', CONFIG / 'space_arm_7dof.yaml', CONFIG / 'space_arm_7dof.urdf',
        tuple((method, 'force') for method in ('fixed', 'pinv', 'global')),
        {'method': 'fixed', 'duration': 1.0, 'max_acceleration': 6.0}, 'JOINT_LIMITS',
        "The 7-joint space arm of config/space_arm_7dof.urdf (this project's design), within its joint limits."),
)


def _node_command(arm: Arm) -> list[str]:
    script = Path(sys.executable).with_name('planner_node')
    command = [str(script)] if script.exists() else [sys.executable, '-m', 'base_reaction_planner.ros.node']
    command += ['--ros-args', '--params-file', str(arm.params_file)]
    if arm.urdf is not None:
        from robot_description_params import params_text  # noqa: PLC0415 - tools/, next to this script

        path = OUT_DIR / arm.name / 'robot_description.yaml'
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(params_text(arm.urdf.read_text()))
        command += ['--params-file', str(path)]
    return command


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


def _plot(responses: dict, arm: Arm, by: str) -> list[Path]:
    """|F0|(t) and |N0|(t) of the replies; ``responses`` maps a label (a cost or a method) to a reply."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    out = OUT_DIR / arm.name
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for quantity, label, unit, attr in (('force', '|F0|', 'N', 'force'), ('moment', '|N0|', 'N m', 'torque')):
        fig = Figure(figsize=(9, 4.5), dpi=110)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(1, 1, 1)
        for name, res in responses.items():
            t = np.array([p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in res.trajectory.points])
            v = np.array([[getattr(w.wrench, attr).x, getattr(w.wrench, attr).y, getattr(w.wrench, attr).z]
                          for w in res.base_wrench])
            ax.plot(t, np.linalg.norm(v, axis=1), label=name)
        ax.set_xlabel('t [s]')
        ax.set_ylabel(f'{label} [{unit}]')
        ax.set_title(f'{arm.name}: base reaction {label} from the plan_point_to_point replies')
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.subplots_adjust(bottom=0.16)
        fig.text(0.01, 0.01, arm.note, fontsize=7, color='0.4')
        path = out / f'base_{quantity}_by_{by}.png'
        fig.savefig(path)
        written.append(path)
    return written


def _run_arm(arm: Arm) -> int:
    """Steps 1-8 for one arm; 0 if everything behaved as described."""
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from base_reaction_planner import parameters
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    overrides = {'robot_description': arm.urdf.read_text()} if arm.urdf is not None else None
    params = parameters.read_params_file(arm.params_file, overrides=overrides)
    command = _node_command(arm)
    print(f'\ndemo: === {arm.name} ===')
    print(f'demo: starting {" ".join(str(c) for c in command)}')
    node_proc = subprocess.Popen(command, env=dict(os.environ), stdout=subprocess.PIPE,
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

        print(f"demo: q0 = {params['start_positions']}, r_f = {params['goal']} m, T = {params['duration']:g} s, "
              f"|a|max = {params['max_acceleration']:g} m/s^2")
        responses, rows, counts = {}, [], {}
        by_method = len({method for method, _ in arm.requests}) > 1
        for method, case in arm.requests:
            request = PlanPointToPoint.Request()  # zero / empty fields: the node's parameters
            request.method, request.cost = method, case
            label = method if by_method else case
            print(f"demo: planning {method or params['method']} / {case or params['cost']} ...", flush=True)
            before = len(received)
            res = _call(client, request)
            if not res.success:
                raise RuntimeError(f'{method or params["method"]}/{case}: error {res.error_code}: {res.message}')
            responses[label] = res
            rows.append((case, method or params['method'], f'{res.peak_force:.3f}', f'{res.rms_force:.3f}',
                         f'{res.peak_moment:.3f}', f'{res.rms_moment:.3f}', f'{res.cost_integral:.5g}',
                         f'{res.baseline_peak_force:.3f}', f'{res.baseline_peak_moment:.3f}',
                         f'{res.baseline_cost_integral:.5g}', f'{res.planning_time:.2f}',
                         'yes' if res.executable else 'NO'))
            # realtime playback: wait for this plan's samples before the next request stops it
            n = len(res.base_wrench)
            wait_until = time.monotonic() + res.trajectory.points[-1].time_from_start.sec + 3.0
            while len(received) - before < n and time.monotonic() < wait_until:
                time.sleep(0.05)
            counts[label] = (len(received) - before, n)

        print()
        print(_table(rows))
        print('  (baseline = the fixed method on the same path; cost integrals in the case\'s own units: '
              'N^2 s, N^2 m^2 s, dimensionless s for combined)')
        print()
        for label, (got, n) in counts.items():
            print(f'demo: base_wrench: {got} of {n} samples received for {label}')
        print('demo: a few base_wrench messages (the last plan, realtime playback):')
        last_count = list(counts.values())[-1][0]
        last = [m for _, m in received[-last_count:]] if last_count else []
        for msg in last[:3] + last[len(last) // 2:len(last) // 2 + 1] + last[-1:]:
            f, n = msg.wrench.force, msg.wrench.torque
            print(f'  stamp {msg.header.stamp.sec}.{msg.header.stamp.nanosec:09d} frame {msg.header.frame_id}: '
                  f'F0 = ({f.x:+.4f}, {f.y:+.4f}, {f.z:+.4f}) N, N0 = ({n.x:+.4f}, {n.y:+.4f}, {n.z:+.4f}) N m')
        if any(got == 0 for got, _ in counts.values()):
            status = 1
            print('demo: ERROR: no base_wrench messages received for some plan', file=sys.stderr)

        bad = PlanPointToPoint.Request()
        for name, value in arm.bad_request.items():
            setattr(bad, name, value)
        res = _call(client, bad)
        shown = ', '.join(f'{k} {v:g}' if isinstance(v, float) else f'{k} {v}' for k, v in arm.bad_request.items())
        print(f'demo: a bad request ({shown}): success={res.success} error_code={res.error_code}: {res.message}')
        if res.success or res.error_code != getattr(PlanPointToPoint.Response, arm.bad_code):
            status = 1

        for path in _plot(responses, arm, 'method' if by_method else 'cost'):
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
    return status


def main() -> int:
    print(f"demo: ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']} "
          f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}")
    status = 0
    for arm in ARMS:
        status |= _run_arm(arm)
    print('demo: OK' if status == 0 else 'demo: FAILED')
    return status


if __name__ == '__main__':
    sys.exit(main())
