"""Write a :class:`~base_reaction_planner.core.plan.Plan` to JSON or CSV.

JSON (:func:`plan_to_dict`, :func:`write_json`): one object ::

    {"joint_names": [...], "base_frame": "base_link",
     "points": [{"t", "positions", "velocities", "accelerations"}, ...],
     "base_wrench": [{"t", "force": [x, y, z], "torque": [x, y, z]}, ...],
     "start_positions", "goal", "duration", "max_acceleration",
     "task", "goal_orientation", "max_angular_acceleration",
     "method", "cost", "timing", "summary": {...},
     "executable", "notes", "weights": {"force", "moment"},
     "jumps": [{"t", "velocity_before", "velocity_after", "impulse_force", "impulse_moment"}, ...],
     "momentum": [{"t", "linear": [x, y, z], "angular": [x, y, z]}, ...],
     "free_floating": null or {"base_position", "base_orientation", "tool_position", "line_deviation" (per sample),
                               "attitude_change", "attitude_axis", "position_drift", "max_line_deviation",
                               "goal_miss", "base": {"mass", "center_of_mass", "inertia"}}}

All values are plain floats, ints, strings, bools or lists of them; a
non-finite number (which a valid plan never contains) is written as
``null`` so that the file stays strict JSON. SI units, base frame: force [N],
torque = base moment N0 about the base origin [N m], impulses [N s] and
[N m s], positions [rad | m]. ``goal_orientation`` is the tool frame's goal
(x, y, z, w) in the base frame for task ``pose`` (the start's when it is
held), ``null`` for task ``position``. ``momentum`` is the arm's, base held:
linear [N s] and angular about the base origin [N m s], base axes.
``free_floating`` (with a base body) is what the base and the tool do if the
base floats free with zero momentum: positions [m] and orientations (x, y,
z, w) in the inertial frame, which is the base frame at t = 0.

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
    P_x[N s], P_y[N s], P_z[N s]           the arm's linear momentum, base held
    L_x[N m s], L_y[N m s], L_z[N m s]     its angular momentum about the base origin
    |P|[N s], |L|[N m s]

and for task ``pose`` four more pairs, the tool frame's orientation reached
and commanded as unit quaternions (x, y, z, w; w ≥ 0) in the base frame::

    ee_qx, ee_qy, ee_qz, ee_qw, target_qx, target_qy, target_qz, target_qw

and with a free-floating prediction, the base's pose and the tool point in the
inertial frame (the base frame at t = 0)::

    base_x[m], base_y[m], base_z[m], base_qx, base_qy, base_qz, base_qw,
    tool_x[m], tool_y[m], tool_z[m]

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

__all__ = ["plan_to_dict", "free_floating_to_dict", "write_json", "write_csv", "csv_header"]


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


def free_floating_to_dict(motion, base) -> dict:
    """A :class:`~base_reaction_planner.core.spacecraft.free_floating.FreeFloatingMotion` as JSON-ready values."""
    angle, axis = motion.attitude_change
    return {
        "base_position": _rows(motion.base_position),
        "base_orientation": _rows(matrix_quaternion(motion.base_rotation)),
        "tool_position": _rows(motion.tool_position),
        "line_deviation": _rows(motion.line_deviation),
        "attitude_change": _plain(angle),
        "attitude_axis": _vec(axis),
        "position_drift": _plain(motion.position_drift),
        "max_line_deviation": _plain(motion.max_line_deviation),
        "goal_miss": _plain(motion.goal_miss),
        "base": {"mass": _plain(base.mass), "center_of_mass": _vec(base.center_of_mass),
                 "inertia": _rows(base.inertia)},
    }


def plan_to_dict(plan, free_floating=None, base=None) -> dict:
    """The plan as a JSON-serialisable dict (shape in the module docstring); ``free_floating`` (with its
    ``base`` body): the free-floating prediction, if made."""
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
        "weights": {"force": _plain(plan.weights.force), "moment": _plain(plan.weights.moment),
                    "momentum": _plain(plan.weights.momentum)},
        "jumps": jumps,
        "momentum": [{"t": tk, "linear": p, "angular": ang}
                     for tk, p, ang in zip(t, _rows(plan.linear_momentum), _rows(plan.angular_momentum))],
        "free_floating": None if free_floating is None else free_floating_to_dict(free_floating, base),
    }


def write_json(plan, path, free_floating=None, base=None) -> Path:
    """Write :func:`plan_to_dict` of ``plan`` to ``path`` (strict JSON, no NaN); returns the path.

    One key per line, and one element per line of the per-sample lists (points, base_wrench, jumps, momentum): json's
    compiled encoder writes each line (with ``indent`` json encodes in Python, a second per 3,000 samples).
    """
    path = Path(path)
    dump = json.JSONEncoder(allow_nan=False, separators=(", ", ": ")).encode
    lines = []
    for key, value in plan_to_dict(plan, free_floating, base).items():
        if key in ("points", "base_wrench", "jumps", "momentum") and value:
            body = ",\n  ".join(dump(item) for item in value)
            lines.append(f"{dump(key)}: [\n  {body}\n ]")
        else:
            lines.append(f"{dump(key)}: {dump(value)}")
    path.write_text("{\n " + ",\n ".join(lines) + "\n}\n")
    return path


def _joint_units(plan) -> list[str]:
    revolute = plan.problem.chain.is_revolute
    return ["rad" if r else "m" for r in revolute]


def csv_header(plan, free_floating: bool = False) -> list[str]:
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
    header += [f"P_{a}[N s]" for a in "xyz"] + [f"L_{a}[N m s]" for a in "xyz"] + ["|P|[N s]", "|L|[N m s]"]
    if plan.problem.task == "pose":
        header += [f"{who}_q{a}" for who in ("ee", "target") for a in "xyzw"]
    if free_floating:
        header += [f"base_{a}[m]" for a in "xyz"] + [f"base_q{a}" for a in "xyzw"] + [f"tool_{a}[m]" for a in "xyz"]
    return header


def _orientations(plan) -> list[np.ndarray]:
    """Task pose: the tool's quaternions reached and commanded (N, 4) each; nothing for task position."""
    if plan.problem.task != "pose":
        return []
    reached = end_effector_pose(plan.problem.chain, plan.positions)[:, :3, :3]
    commanded = plan.problem.path().evaluate(plan.time)[0][:, 3:].reshape(-1, 3, 3)
    return [matrix_quaternion(reached), matrix_quaternion(commanded)]


def write_csv(plan, path, free_floating=None) -> Path:
    """Write one row per output sample (columns in the module docstring); returns the path."""
    path = Path(path)
    force = np.asarray(plan.base_force, dtype=float)
    moment = np.asarray(plan.base_moment, dtype=float)
    floating = [] if free_floating is None else [free_floating.base_position,
                                                 matrix_quaternion(free_floating.base_rotation),
                                                 free_floating.tool_position]
    table = np.column_stack([
        np.asarray(plan.time, dtype=float),
        plan.positions, plan.velocities, plan.accelerations,
        plan.ee_position, plan.ee_target,
        force, moment,
        np.linalg.norm(force, axis=1), np.linalg.norm(moment, axis=1),
        plan.linear_momentum, plan.angular_momentum,
        np.linalg.norm(plan.linear_momentum, axis=1), np.linalg.norm(plan.angular_momentum, axis=1),
        *_orientations(plan),
        *floating,
    ])
    with path.open("w", newline="") as stream:
        csv.writer(stream).writerow(csv_header(plan, free_floating is not None))
        # numbers need no quoting: one join per row (csv.writer's own line ending, \r\n)
        stream.write("".join(",".join(map(repr, row)) + "\r\n" for row in table.tolist()))
    return path
