"""Write a :class:`~base_reaction_planner.core.plan.Plan` to JSON or CSV.

JSON (:func:`plan_to_dict`, :func:`write_json`): one object ::

    {"joint_names": [...], "base_frame": "base_link",
     "points": [{"t", "positions", "velocities", "accelerations"}, ...],
     "base_wrench": [{"t", "force": [x, y, z], "torque": [x, y, z]}, ...],
     "start_positions", "goal", "duration", "max_acceleration",
     "task", "goal_orientation", "max_angular_acceleration",
     "method", "cost", "timing", "summary": {...},
     "executable", "notes", "weights": {"force", "moment"},
     "jumps": [{"t", "velocity_before", "velocity_after", "impulse_force", "impulse_moment"}, ...]}

All values are plain floats, ints, strings, bools or lists of them; a
non-finite number (which a valid plan never contains) is written as
``null`` so that the file stays strict JSON. SI units, base frame: force [N],
torque = base moment N0 about the base origin [N m], impulses [N s] and
[N m s], positions [rad | m]. ``goal_orientation`` is the tool frame's goal
(x, y, z, w) in the base frame for task ``pose`` (the start's when it is
held), ``null`` for task ``position``.

CSV (:func:`write_csv`): one header row, then one row per output sample.
Columns, in this order (``<j>`` = each joint name, base outwards; units in
brackets, [rad] for revolute and [m] for prismatic joints)::

    t[s],
    q_<j>[rad], ...,  qd_<j>[rad/s], ...,  qdd_<j>[rad/s^2], ...,
    ee_x[m], ee_y[m], ee_z[m]              g(q): the end effector reached
    target_x[m], target_y[m], target_z[m]  r(t): the commanded straight line
    F0_x[N], F0_y[N], F0_z[N]              base force (arm on base)
    N0_x[N m], N0_y[N m], N0_z[N m]        base moment about the base origin
    |F0|[N], |N0|[N m]

and for task ``pose`` four more pairs, the tool frame's orientation reached
and commanded as unit quaternions (x, y, z, w; w ≥ 0) in the base frame::

    ee_qx, ee_qy, ee_qz, ee_qw, target_qx, target_qy, target_qz, target_qw

Numbers are written with ``repr`` (shortest round-trip form), so reading
them back with ``float`` gives the plan's values exactly.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from base_reaction_planner.core.model.kinematics import end_effector_pose
from base_reaction_planner.core.model.rotations import matrix_quaternion

__all__ = ["plan_to_dict", "write_json", "write_csv", "csv_header"]


def _plain(value):
    """``value`` as JSON-ready Python: numpy → float/int/list, non-finite → None."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    return value


def _vec(row) -> list[float]:
    return _plain(np.asarray(row, dtype=float))


def _rows(values) -> list:
    """An array as plain Python lists (:func:`_plain`), at once when every value is finite."""
    values = np.asarray(values, dtype=float)
    return values.tolist() if np.all(np.isfinite(values)) else _plain(values)


def plan_to_dict(plan) -> dict:
    """The plan as a JSON-serialisable dict (shape in the module docstring)."""
    problem = plan.problem
    t = _rows(plan.time)
    points = [{"t": tk, "positions": q, "velocities": qd, "accelerations": qdd}
              for tk, q, qd, qdd in zip(t, _rows(plan.positions), _rows(plan.velocities), _rows(plan.accelerations))]
    wrench = [{"t": tk, "force": f, "torque": n}
              for tk, f, n in zip(t, _rows(plan.base_force), _rows(plan.base_moment))]
    jumps = [
        {"t": _plain(j.time), "velocity_before": _vec(j.velocity_before), "velocity_after": _vec(j.velocity_after),
         "impulse_force": _vec(j.impulse_force), "impulse_moment": _vec(j.impulse_moment)}
        for j in plan.jumps
    ]
    return {
        "joint_names": [str(n) for n in plan.joint_names],
        "base_frame": str(plan.base_frame),
        "points": points,
        "base_wrench": wrench,
        "start_positions": _vec(problem.start_positions),
        "goal": _vec(problem.goal),
        "duration": _plain(problem.duration),
        "max_acceleration": _plain(problem.max_acceleration),
        "task": str(problem.task),
        "goal_orientation": _vec(matrix_quaternion(problem.goal_rotation)) if problem.task == "pose" else None,
        "max_angular_acceleration": _plain(problem.max_angular_acceleration),
        "method": str(plan.method),
        "cost": str(plan.cost),
        "timing": str(problem.settings.timing),
        "summary": _plain(plan.summary.as_dict()),
        "executable": bool(plan.executable),
        "notes": [str(n) for n in plan.notes],
        "weights": {"force": _plain(plan.weights.force), "moment": _plain(plan.weights.moment)},
        "jumps": jumps,
    }


def write_json(plan, path) -> Path:
    """Write :func:`plan_to_dict` of ``plan`` to ``path`` (strict JSON, no NaN); returns the path.

    One key per line, and one element per line of the per-sample lists (points, base_wrench, jumps): json's
    compiled encoder writes each line (with ``indent`` json encodes in Python, a second per 3,000 samples).
    """
    path = Path(path)
    dump = json.JSONEncoder(allow_nan=False, separators=(", ", ": ")).encode
    lines = []
    for key, value in plan_to_dict(plan).items():
        if key in ("points", "base_wrench", "jumps") and value:
            body = ",\n  ".join(dump(item) for item in value)
            lines.append(f"{dump(key)}: [\n  {body}\n ]")
        else:
            lines.append(f"{dump(key)}: {dump(value)}")
    path.write_text("{\n " + ",\n ".join(lines) + "\n}\n")
    return path


def _joint_units(plan) -> list[str]:
    revolute = plan.problem.chain.is_revolute
    return ["rad" if r else "m" for r in revolute]


def csv_header(plan) -> list[str]:
    """The CSV column names, units in brackets (see the module docstring)."""
    names, units = plan.joint_names, _joint_units(plan)
    header = ["t[s]"]
    header += [f"q_{n}[{u}]" for n, u in zip(names, units)]
    header += [f"qd_{n}[{u}/s]" for n, u in zip(names, units)]
    header += [f"qdd_{n}[{u}/s^2]" for n, u in zip(names, units)]
    header += [f"ee_{a}[m]" for a in "xyz"]
    header += [f"target_{a}[m]" for a in "xyz"]
    header += [f"F0_{a}[N]" for a in "xyz"]
    header += [f"N0_{a}[N m]" for a in "xyz"]
    header += ["|F0|[N]", "|N0|[N m]"]
    if plan.problem.task == "pose":
        header += [f"{who}_q{a}" for who in ("ee", "target") for a in "xyzw"]
    return header


def _orientations(plan) -> list[np.ndarray]:
    """Task pose: the tool's quaternions reached and commanded (N, 4) each; nothing for task position."""
    if plan.problem.task != "pose":
        return []
    reached = end_effector_pose(plan.problem.chain, plan.positions)[:, :3, :3]
    commanded = plan.problem.path().evaluate(plan.time)[0][:, 3:].reshape(-1, 3, 3)
    return [matrix_quaternion(reached), matrix_quaternion(commanded)]


def write_csv(plan, path) -> Path:
    """Write one row per output sample (columns in the module docstring); returns the path."""
    path = Path(path)
    force = np.asarray(plan.base_force, dtype=float)
    moment = np.asarray(plan.base_moment, dtype=float)
    table = np.column_stack([
        np.asarray(plan.time, dtype=float),
        plan.positions, plan.velocities, plan.accelerations,
        plan.ee_position, plan.ee_target,
        force, moment,
        np.linalg.norm(force, axis=1), np.linalg.norm(moment, axis=1),
        *_orientations(plan),
    ])
    with path.open("w", newline="") as stream:
        csv.writer(stream).writerow(csv_header(plan))
        # numbers need no quoting: one join per row (csv.writer's own line ending, \r\n)
        stream.write("".join(",".join(map(repr, row)) + "\r\n" for row in table.tolist()))
    return path
