"""The shipped heavy station arm (config/station_arm_7dof.*) as the tests use it: its parameters, chain and
default problem, and cached plans."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from base_reaction_planner import parameters
from base_reaction_planner.core import planner
from base_reaction_planner.core.problem import PlanningProblem
from helpers.paths import CONFIG

URDF = (CONFIG / "station_arm_7dof.urdf").read_text()
PARAMS = parameters.read_params_file(CONFIG / "station_arm_7dof.yaml", overrides={"robot_description": URDF})
CHAIN = parameters.build_chain(PARAMS)
START = np.array(PARAMS["start_positions"])


def problem(**settings) -> PlanningProblem:
    """The params file's default request, as the node builds it."""
    s = dataclasses.replace(parameters.build_settings(PARAMS), **settings)
    return PlanningProblem(CHAIN, PARAMS["start_positions"], PARAMS["goal"], PARAMS["duration"],
                           PARAMS["max_acceleration"], tuple(PARAMS["robot.redundant_joints"]), s)


@functools.cache
def plan(method: str, cost: str = "force"):
    return planner.plan(problem(), method, cost)
