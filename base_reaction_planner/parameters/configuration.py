"""A checked parameter set and the arm it describes: what the node and the command line plan with.

:meth:`Configuration.from_parameters` checks a whole parameter set (values
depend on each other: the per-joint arrays on ``robot.joint_names``, the
start on the joint limits ...) by building what a request needs from it;
the arm is built once there, and every request of that configuration
reuses it. :meth:`Configuration.problem` is the one place a
:class:`~base_reaction_planner.core.problem.PlanningProblem` is made from
parameters: a request's fields override them, ``None`` keeps them.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

from base_reaction_planner.core.cost import COST_CASES
from base_reaction_planner.core.errors import PlanningError
from base_reaction_planner.core.model import joint_limits
from base_reaction_planner.core.model.chain import SerialChain
from base_reaction_planner.core.planner import METHODS
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import HookeJeevesOptions, PlannerSettings
from base_reaction_planner.core.spacecraft.base_body import BaseBody
from base_reaction_planner.core.timing.timed_plan import check_timing
from base_reaction_planner.parameters.params_file import check_value, read_params_file
from base_reaction_planner.parameters.robot_model import build_chain
from base_reaction_planner.parameters.schema import (
    MODEL_PARAMETERS,
    NODE_NAME,
    PARAMETERS,
    ConfigError,
)


def build_settings(params: dict, time_step: float | None = None) -> PlannerSettings:
    """The :class:`PlannerSettings` of the parameters: each field from the parameter of its name
    (``hooke_jeeves.*`` for the direct search's options); ``time_step`` overrides the parameter."""
    search = HookeJeevesOptions(**{f.name: params[f"hooke_jeeves.{f.name}"] for f in fields(HookeJeevesOptions)})
    values = {f.name: params[f.name] for f in fields(PlannerSettings) if f.name != "hooke_jeeves"}
    values["time_step"] = float(time_step if time_step else params["time_step"])
    return PlannerSettings(hooke_jeeves=search, **values)


def _model_entries(params: dict) -> dict:
    """The entries the arm is built from."""
    return {k: v for k, v in params.items() if k in MODEL_PARAMETERS or joint_limits.is_joint_limit(k)}


@dataclass(frozen=True)
class Configuration:
    """A parameter set (flat dict of :data:`~.schema.PARAMETERS` names and ``joint_limits.*`` entries) known to
    plan, with the arm it builds."""

    params: dict
    chain: SerialChain

    @classmethod
    def from_parameters(cls, params: dict, chain: SerialChain | None = None) -> "Configuration":
        """Check every value and build the arm; :class:`ConfigError` says what is wrong. ``chain``: the arm
        already built from these parameters' model entries (else it is built here)."""
        for spec in PARAMETERS:
            check_value(spec.name, params[spec.name])
        chain = build_chain(params) if chain is None else chain
        if len(params["goal"]) != 3:
            raise ConfigError(f"parameter 'goal' needs 3 values, got {len(params['goal'])}")
        for name, known in (("method", METHODS), ("cost", COST_CASES)):
            if params[name] not in known:
                raise ConfigError(f"parameter {name!r} must be one of {', '.join(known)}, got {params[name]!r}")
        configuration = cls(dict(params), chain)
        try:
            configuration.base_body()
        except PlanningError as exc:
            raise ConfigError(f"parameters 'base.*': {exc}") from None
        return configuration

    def base_body(self) -> BaseBody | None:
        """The spacecraft body of ``base.*``, or None (``base.mass`` 0: a held base, no free-floating prediction)."""
        p = self.params
        if p["base.mass"] == 0.0:
            return None
        return BaseBody(p["base.mass"], p["base.center_of_mass"], p["base.inertia"])

    def check_defaults(self) -> "Configuration":
        """Also check that a request that leaves every field empty can be planned as far as its fields go
        (method and timing agree, the start fits the arm and its limits, the redundant joints fit the task):
        the node holds its parameters to this. Returns itself."""
        params, chain = self.params, self.chain
        try:
            check_timing(params["method"], params["timing"])
        except PlanningError as exc:
            raise ConfigError(f"parameters 'method' and 'timing': {exc}") from None
        if len(params["start_positions"]) != chain.dof:
            raise ConfigError(
                f"parameter 'start_positions' needs {chain.dof} values (one per joint of the arm: "
                f"{', '.join(chain.joint_names)}), got {len(params['start_positions'])}")
        try:
            self.problem().split()
        except PlanningError as exc:
            raise ConfigError(str(exc)) from None
        return self

    @classmethod
    def from_file(cls, path, node_name: str = NODE_NAME, overrides: dict | None = None) -> "Configuration":
        """The configuration of a params file (``overrides``, e.g. ``robot_description``, on top of it)."""
        params = read_params_file(path, node_name, overrides)
        try:
            return cls.from_parameters(params, build_chain(params))
        except ConfigError as exc:
            raise ConfigError(f"config {Path(path)}: {exc}") from None

    def with_parameters(self, params: dict) -> "Configuration":
        """Another parameter set, checked; the arm is rebuilt only if one of its parameters changed."""
        same_model = _model_entries(params) == _model_entries(self.params)
        return Configuration.from_parameters(params, self.chain if same_model else None)

    def settings(self, time_step: float | None = None) -> PlannerSettings:
        return build_settings(self.params, time_step)

    def problem(self, start_positions=None, goal=None, *, duration: float | None = None,
                max_acceleration: float | None = None, time_step: float | None = None, timing: str | None = None,
                max_base_force: float | None = None, max_base_moment: float | None = None,
                max_base_angular_momentum: float | None = None, task: str | None = None, goal_orientation=None,
                max_angular_acceleration: float | None = None) -> PlanningProblem:
        """The planning problem of a request: every field given overrides its parameter, ``None`` keeps it (and
        an acceleration bound kept so is one of the problem's ``default_bounds``: not the caller's own)."""
        p = self.params

        def pick(value, name):
            return p[name] if value is None else value

        settings = replace(self.settings(time_step), timing=pick(timing, "timing"),
                           max_base_force=pick(max_base_force, "max_base_force"),
                           max_base_moment=pick(max_base_moment, "max_base_moment"),
                           max_base_angular_momentum=pick(max_base_angular_momentum, "max_base_angular_momentum"))
        return PlanningProblem(
            self.chain, np.asarray(pick(start_positions, "start_positions"), dtype=float),
            np.asarray(pick(goal, "goal"), dtype=float), pick(duration, "duration"),
            pick(max_acceleration, "max_acceleration"), tuple(p["robot.redundant_joints"]), settings,
            task=pick(task, "task"), goal_orientation=goal_orientation,
            max_angular_acceleration=pick(max_angular_acceleration, "max_angular_acceleration"),
            default_bounds=frozenset(name for name, value in (("max_acceleration", max_acceleration),
                                                              ("max_angular_acceleration", max_angular_acceleration))
                                     if value is None))
