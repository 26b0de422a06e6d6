"""The shipped 7-joint space arm (config/space_arm_7dof.*) as the tests use it: its parameters, chain and
default problem, and cached plans shared by several test modules (position and pose tasks)."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from scipy.spatial.transform import Rotation

from base_reaction_planner import parameters
from base_reaction_planner.core import planner
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.problem import PlanningProblem
from helpers.paths import ROOT

URDF = (ROOT / "config" / "space_arm_7dof.urdf").read_text()


PARAMS = parameters.read_params_file(ROOT / "config" / "space_arm_7dof.yaml", overrides={"robot_description": URDF})


CHAIN = parameters.build_chain(PARAMS)
START = np.array(PARAMS["start_positions"])


def problem(chain=CHAIN, **settings) -> PlanningProblem:
    s = dataclasses.replace(parameters.build_settings(PARAMS), **settings)
    return PlanningProblem(chain, PARAMS["start_positions"], PARAMS["goal"], PARAMS["duration"],
                           PARAMS["max_acceleration"], tuple(PARAMS["robot.redundant_joints"]), s)


@functools.cache
def limited_plan(method: str):
    return planner.plan(problem(), method, "force")


def quaternion_turned(chain, q0, rotvec) -> np.ndarray:
    """The tool's start orientation turned by ``rotvec`` [rad] about base-frame axes, as (x, y, z, w)."""
    start = Rotation.from_matrix(kin.end_effector_pose(chain, q0)[:3, :3])
    return (Rotation.from_rotvec(rotvec) * start).as_quat()


def arm_problem(offset=(0.0, 0.0, 0.0), turn=(0.0, 0.0, 0.0), chain=CHAIN, q0=START, goal=None, **kw):
    """A pose problem on the space arm's defaults: goal = the yaml's (or start + offset), the tool turned by ``turn``."""
    settings = dataclasses.replace(parameters.build_settings(PARAMS), **kw.pop("settings", {}))
    if goal is None:
        goal = kin.forward_kinematics(chain, q0) + np.asarray(offset) if any(offset) else PARAMS["goal"]
    orientation = quaternion_turned(chain, q0, turn) if any(turn) else None
    fields = dict(duration=PARAMS["duration"], max_acceleration=PARAMS["max_acceleration"],
                  redundant_joints=tuple(PARAMS["robot.redundant_joints"]), task="pose",
                  goal_orientation=orientation, max_angular_acceleration=1.0)
    fields.update(kw)
    return PlanningProblem(chain, q0, goal, settings=settings, **fields)


HOLD = {}


TURN = {"turn": (0.2, -0.3, 0.25)}


@functools.cache
def arm_plan(move: str, method: str, cost: str = "force"):
    return planner.plan(arm_problem(**(TURN if move == "turn" else HOLD)), method, cost)
