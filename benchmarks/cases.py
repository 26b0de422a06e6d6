"""The problems the speed benchmarks plan (targets.py, scaling.py), built as the node builds them, and timing.

* the report's arm from config/nasa_4dof.yaml (4 joints, 1 redundant);
* the shipped 7-joint space arm (config/space_arm_7dof.*, 4 redundant);
* a 6-joint arm: the space arm with its shoulder yaw locked in the URDF (as test/core/test_pose_task.py
  does), position task, 3 redundant (the wrist);
* the heavy station arm (config/station_arm_7dof.*): its default request is the long motion, 1.5 m in 30 s.

Any of them can be asked for another duration T: the line stays, and |a|max keeps the default request's
ratio to the cycloid's least feasible value for that T (so the speed law keeps its shape).
"""

from __future__ import annotations

import dataclasses
import os
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from base_reaction_planner import parameters
from base_reaction_planner.core.model.kinematics import forward_kinematics
from base_reaction_planner.core.model.urdf import chain_from_urdf
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.cycloid import minimum_acceleration

CONFIG = Path(__file__).resolve().parents[1] / "config"
ARMS = ("report", "six", "space", "station")
JOINTS = {"report": 4, "six": 6, "space": 7, "station": 7}
LABELS = {"report": "report's arm (4 joints)", "six": "space arm, shoulder yaw locked (6 joints)",
          "space": "space arm (7 joints)", "station": "station arm (7 joints, 1800 kg)"}


WITH_URDF = ("space_arm_7dof", "station_arm_7dof")
"""The params files whose robot model is their URDF (config/<name>.urdf); nasa_4dof.yaml has its DH table."""


def params(name: str, urdf: str | None = None) -> dict:
    """The params file config/<name>.yaml, with its URDF (or ``urdf``) as robot_description, as the node reads it."""
    overrides = {}
    if urdf is not None or name in WITH_URDF:
        overrides["robot_description"] = urdf if urdf is not None else (CONFIG / f"{name}.urdf").read_text(
            encoding="utf-8")
    return parameters.read_params_file(CONFIG / f"{name}.yaml", overrides=overrides)


def _problem(p: dict, duration: float | None, max_acceleration: float | None, **settings) -> PlanningProblem:
    s = dataclasses.replace(parameters.build_settings(p), **settings)
    base = PlanningProblem(parameters.build_chain(p), p["start_positions"], p["goal"], p["duration"],
                           p["max_acceleration"], tuple(p["robot.redundant_joints"]), s)
    return _retimed(base, p, duration, max_acceleration)


def _retimed(base: PlanningProblem, p: dict, duration: float | None, max_acceleration: float | None
             ) -> PlanningProblem:
    """``base`` over ``duration``, |a|max at the params file's ratio to the cycloid's minimum (or as given)."""
    if duration is None:
        return base if max_acceleration is None else dataclasses.replace(base, max_acceleration=max_acceleration)
    ratio = p["max_acceleration"] / minimum_acceleration(base.distance, p["duration"])
    accel = ratio * minimum_acceleration(base.distance, duration) if max_acceleration is None else max_acceleration
    return dataclasses.replace(base, duration=float(duration), max_acceleration=float(accel))


def problem(arm: str, duration: float | None = None, max_acceleration: float | None = None,
            **settings) -> PlanningProblem:
    """The default request of ``arm`` (one of :data:`ARMS`), at another duration [s] if given."""
    if arm == "report":
        return _problem(params("nasa_4dof"), duration, max_acceleration, **settings)
    if arm in ("space", "station"):
        return _problem(params("space_arm_7dof" if arm == "space" else "station_arm_7dof"), duration,
                        max_acceleration, **settings)
    if arm == "six":
        full = params("space_arm_7dof")
        seven = parameters.build_chain(full)
        text = (CONFIG / "space_arm_7dof.urdf").read_text(encoding="utf-8")
        locked = text.replace('<joint name="shoulder_yaw_joint" type="revolute">',
                              '<joint name="shoulder_yaw_joint" type="fixed">')
        six = chain_from_urdf(locked, full["robot.base_link"], full["robot.tip_link"], tool_xyz=full["robot.tool_xyz"])
        limits = {link.name: link.limits for link in seven.links}  # with the params file's acceleration limits
        six = dataclasses.replace(six, links=tuple(dataclasses.replace(link, limits=limits[link.name])
                                                   for link in six.links))
        start = np.delete(np.asarray(full["start_positions"], dtype=float), 1)
        offset = np.asarray(full["goal"]) - forward_kinematics(seven, full["start_positions"])
        redundant = tuple(n for n in full["robot.redundant_joints"] if n != "shoulder_yaw_joint")
        base = PlanningProblem(six, start, forward_kinematics(six, start) + offset, full["duration"],
                               full["max_acceleration"], redundant,
                               dataclasses.replace(parameters.build_settings(full), **settings))
        return _retimed(base, full, duration, max_acceleration)
    raise ValueError(f"unknown arm {arm!r}; known: {', '.join(ARMS)}")


class Runs(list):
    """Wall times [s] of repeated calls, with the process's CPU time of each in ``cpu`` (on a shared machine
    the wall time of a call can be twice its CPU time)."""

    def __init__(self, wall=(), cpu=()):
        super().__init__(wall)
        self.cpu = list(cpu)


def times(func, repeat: int) -> Runs:
    """Wall (and CPU) times [s] of ``repeat`` calls of ``func``."""
    out = Runs()
    for _ in range(repeat):
        started, cpu = time.perf_counter(), time.process_time()
        func()
        out.append(time.perf_counter() - started)
        out.cpu.append(time.process_time() - cpu)
    return out


def spread(values: list[float], unit: float = 1.0, digits: int = 3) -> str:
    """'min–max' (or the one value) in ``unit`` seconds."""
    low, high = min(values) / unit, max(values) / unit
    fmt = f"{{:.{digits}g}}"
    return fmt.format(low) if len(values) == 1 or fmt.format(low) == fmt.format(high) else \
        f"{fmt.format(low)}–{fmt.format(high)}"


def median(values: list[float]) -> float:
    return statistics.median(values)


def machine() -> str:
    """CPU model, cores, Python and numpy versions."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as handle:
            for line in handle:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}"


def load() -> str:
    """The 1-minute load average (the machine may be shared)."""
    try:
        return f"{os.getloadavg()[0]:.1f}"
    except OSError:
        return "?"
