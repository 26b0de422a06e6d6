"""One source per default: the parameter table's defaults are the core's, for every entry that has one."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from base_reaction_planner import parameters
from base_reaction_planner.core import PlanningProblem, nasa_4dof
from base_reaction_planner.core.methods.registry import DEFAULT_METHOD, METHODS
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from base_reaction_planner.core.model import reference_arm
from base_reaction_planner.core.model.chain import NO_LIMIT
from base_reaction_planner.core.settings import REQUEST_DEFAULTS, PlannerSettings


def test_the_settings_built_from_default_parameters_are_the_core_s_defaults():
    assert parameters.build_settings(parameters.defaults()) == PlannerSettings()


@pytest.mark.parametrize("field", [f.name for f in dataclasses.fields(REQUEST_DEFAULTS)])
def test_every_request_default_is_the_parameter_default(field):
    assert parameters.SPECS[field].default == getattr(REQUEST_DEFAULTS, field)


def test_a_problem_without_an_angular_bound_gets_the_parameters_default():
    problem = PlanningProblem(nasa_4dof(), reference_arm.START_POSITIONS, reference_arm.GOAL_POINT, 2.0, 2.0)
    assert problem.max_angular_acceleration == parameters.SPECS["max_angular_acceleration"].default


def test_the_default_method_is_a_method():
    assert DEFAULT_METHOD in METHODS and parameters.SPECS["method"].choices == METHODS


def test_the_default_dh_table_is_the_reference_arm():
    """Same kinematics and dynamics on random states as the core's reference arm, and the same example."""
    params = parameters.defaults()
    ours, ref = parameters.build_chain(params), nasa_4dof()
    rng = np.random.default_rng(11)
    q, qd, qdd = (rng.uniform(-2, 2, (10, 4)) for _ in range(3))
    np.testing.assert_allclose(kin.end_effector_pose(ours, q), kin.end_effector_pose(ref, q), rtol=0, atol=1e-15)
    a, b = ne.inverse_dynamics(ours, q, qd, qdd), ne.inverse_dynamics(ref, q, qd, qdd)
    for field in ("base_force", "base_moment", "joint_efforts"):
        np.testing.assert_allclose(getattr(a, field), getattr(b, field), rtol=0, atol=1e-12)
    assert params["start_positions"] == list(reference_arm.START_POSITIONS)
    assert params["goal"] == list(reference_arm.GOAL_POINT)


def test_no_limit_is_one_value_in_the_table_and_infinite_in_the_model():
    params = parameters.defaults()
    assert set(params["robot.velocity_limits"]) == {NO_LIMIT}
    assert set(params["robot.position_upper"]) == {NO_LIMIT} and set(params["robot.position_lower"]) == {-NO_LIMIT}
    chain = parameters.build_chain(params)
    assert np.all(np.isposinf(chain.velocity_limits)) and np.all(np.isneginf(chain.lower_limits))
    limited = parameters.build_chain(dict(params, **{"robot.velocity_limits": [0.999 * NO_LIMIT] * 4}))
    assert np.all(np.isfinite(limited.velocity_limits))  # just below it is a limit


def test_every_entry_says_what_it_is():
    for spec in parameters.PARAMETERS:
        assert spec.description and spec.kind in ("float", "int", "bool", "str", "float[]", "str[]"), spec.name
        if spec.kind.endswith("[]") and spec.name != "robot.joint_names":
            assert spec.size, spec.name  # array sizes are part of the schema
