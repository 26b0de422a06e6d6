"""The parameter table and the params-file reader (config/nasa_4dof.yaml, ROS 2 params format)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from base_reaction_planner import parameters
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.settings import PlannerSettings
from base_reaction_planner.parameters import ConfigError
from helpers.paths import ROOT  # noqa: E402

CONFIG = ROOT / "config" / "nasa_4dof.yaml"


def _write(tmp_path, parameters: dict, node: str = "base_reaction_planner") -> Path:
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump({node: {"ros__parameters": parameters}}))
    return path


def _nest(dotted: str, value) -> dict:
    head, _, rest = dotted.partition(".")
    return {head: _nest(rest, value) if rest else value}


# --- the shipped file -------------------------------------------------------------------------


def test_shipped_config_equals_the_defaults():
    assert parameters.read_params_file(CONFIG) == parameters.defaults()


def test_defaults_cover_every_parameter_once():
    names = [spec.name for spec in parameters.PARAMETERS]
    assert len(names) == len(set(names))
    assert set(parameters.defaults()) == set(names)


def test_shipped_config_is_the_report_s_example():
    """docs/reference-arm.md §"The motion of §8.1"."""
    params = parameters.read_params_file(CONFIG)
    np.testing.assert_allclose(params["start_positions"], [0.0, 0.37183426, -1.10714872, 2.1639961], rtol=0, atol=0)
    np.testing.assert_allclose(params["goal"], [1.2, -0.5, 0.2], rtol=0, atol=0)
    assert params["duration"] == 2.0 and params["max_acceleration"] == 2.0 and params["time_step"] == 0.1
    assert params["robot.redundant_joints"] == ["joint_1"]
    assert parameters.build_chain(params).base_frame == "base_link"  # robot.base_frame '' means base_link for DH
    assert params["method"] == "global"
    np.testing.assert_allclose(params["robot.gravity"], [0.0, 0.0, 0.0])


def test_shipped_chain_is_the_reference_arm():
    chain = parameters.build_chain(parameters.read_params_file(CONFIG))
    arm = ref.nasa_4dof()
    assert chain.joint_names == arm.joint_names
    assert chain.base_frame == arm.base_frame
    assert list(chain.is_revolute) == list(arm.is_revolute)
    assert np.all(chain.lower_limits <= -1e9) and np.all(chain.upper_limits >= 1e9)
    rng = np.random.default_rng(29)
    q = rng.uniform(-np.pi, np.pi, (50, 4))
    qd = rng.normal(size=(50, 4))
    qdd = rng.normal(size=(50, 4))
    np.testing.assert_allclose(kin.forward_kinematics(chain, q), kin.forward_kinematics(arm, q), rtol=0, atol=1e-14)
    ours, theirs = ne.inverse_dynamics(chain, q, qd, qdd), ne.inverse_dynamics(arm, q, qd, qdd)
    for name in ("base_force", "base_moment", "joint_efforts"):
        a, b = getattr(ours, name), getattr(theirs, name)
        assert np.max(np.abs(a - b)) <= 1e-12 * max(1.0, np.max(np.abs(b))), name
    np.testing.assert_allclose(kin.forward_kinematics(chain, ref.START_POSITIONS), [1.5, 0.5, 0.5], atol=1e-7)


def test_default_settings_are_the_planner_defaults():
    assert parameters.build_settings(parameters.defaults()) == PlannerSettings()
    assert parameters.build_settings(parameters.defaults(), time_step=0.25).time_step == 0.25


# --- files that override ------------------------------------------------------------------------


def test_partial_file_overrides_only_what_it_names(tmp_path):
    params = parameters.read_params_file(_write(tmp_path, {"duration": 3.5, "robot": {"gravity": [0.0, 0.0, -1.62]},
                                                       "hooke_jeeves": {"max_evaluations": 500}}))
    expected = parameters.defaults()
    expected.update({"duration": 3.5, "robot.gravity": [0.0, 0.0, -1.62], "hooke_jeeves.max_evaluations": 500})
    assert params == expected
    assert isinstance(params["hooke_jeeves.max_evaluations"], int)
    np.testing.assert_allclose(parameters.build_chain(params).gravity, [0.0, 0.0, -1.62])


def test_integers_are_accepted_for_floats(tmp_path):
    params = parameters.read_params_file(_write(tmp_path, {"duration": 3, "goal": [1, 0, 0]}))
    assert params["duration"] == 3.0 and isinstance(params["duration"], float)
    assert params["goal"] == [1.0, 0.0, 0.0]


def test_wildcard_node_section_is_read(tmp_path):
    params = parameters.read_params_file(_write(tmp_path, {"duration": 4.0}, node="/**"))
    assert params["duration"] == 4.0


def test_a_seven_joint_chain_from_a_file(tmp_path):
    m = 7
    chain_params = {
        "joint_names": [f"j{i}" for i in range(m)],
        "joint_types": ["revolute"] * 3 + ["prismatic"] + ["revolute"] * 3,
        "dh_a": [0.1] * m, "dh_alpha": [0.5] * m, "dh_d": [0.05] * m, "dh_theta": [0.0] * m,
        "masses": [1.0] * m, "centers_of_mass": [0.0, 0.0, -0.05] * m, "inertias": [0.01, 0, 0, 0.01, 0, 0.01] * m,
        "position_lower": [-3.0] * m, "position_upper": [3.0] * m, "velocity_limits": [2.0] * m,
        "redundant_joints": ["j0", "j2", "j5", "j6"],
    }
    params = parameters.read_params_file(_write(tmp_path, {"robot": chain_params, "start_positions": [0.1] * m}))
    chain = parameters.build_chain(params)
    assert chain.dof == 7 and chain.joint_names == chain_params["joint_names"]
    assert list(chain.is_revolute) == [True, True, True, False, True, True, True]
    np.testing.assert_allclose(chain.velocity_limits, 2.0)
    np.testing.assert_allclose(chain.lower_limits, -3.0)


# --- errors -------------------------------------------------------------------------------------


def test_config_error_is_a_value_error():
    assert issubclass(ConfigError, ValueError)


@pytest.mark.parametrize("key", ["bogus", "robot.bogus", "hooke_jeeves.bogus", "robot.dh.a"])
def test_unknown_key_is_an_error_naming_it(tmp_path, key):
    with pytest.raises(ConfigError, match=key.split(".")[-1]) as info:
        parameters.read_params_file(_write(tmp_path, _nest(key, 1.0)))
    assert key in str(info.value)


@pytest.mark.parametrize("key,value", [
    ("duration", "fast"),
    ("duration", True),
    ("duration", [2.0]),
    ("shape_degree", 1.5),
    ("shape_degree", "1"),
    ("global_zero_end_acceleration", "yes"),
    ("global_zero_end_acceleration", 1),
    ("method", 3),
    ("robot.joint_names", "joint_1"),
    ("robot.dh_a", [0.0, "x", 0.0, 1.0]),
    ("robot.dh_a", 1.0),
    ("goal", [1.2, True, 0.2]),
])
def test_wrong_type_is_an_error(tmp_path, key, value):
    with pytest.raises(ConfigError, match=key.split(".")[-1]):
        parameters.read_params_file(_write(tmp_path, _nest(key, value)))


@pytest.mark.parametrize("key,value", [
    ("duration", -1.0),
    ("duration", 0.0),
    ("max_acceleration", 0.0),
    ("sample_period", 0.0),
    ("time_step", -0.1),
    ("shape_degree", 7),
    ("shape_degree", -1),
    ("global_tolerance", 0.0),
    ("method", "magic"),
    ("cost", "torque"),
    ("cycloid_root", "middle"),
    ("robot.joint_types", ["revolute", "revolute", "telescopic", "revolute"]),
    ("goal", [1.2, float("nan"), 0.2]),
    ("duration", float("inf")),
])
def test_out_of_range_is_an_error(tmp_path, key, value):
    with pytest.raises(ConfigError, match=key.split(".")[-1]):
        parameters.read_params_file(_write(tmp_path, _nest(key, value)))


@pytest.mark.parametrize("key,value", [
    ("robot.dh_a", [0.0, 1.0, 0.0]),
    ("robot.dh_alpha", [0.0] * 5),
    ("robot.masses", [0.0, 10.0, 0.0]),
    ("robot.centers_of_mass", [0.0] * 11),
    ("robot.inertias", [0.0] * 23),
    ("robot.position_lower", [-1.0] * 3),
    ("robot.velocity_limits", [1.0] * 5),
    ("robot.joint_types", ["revolute"] * 3),
    ("robot.base_xyz", [0.5, 0.0]),
    ("robot.tool_xyz", [0.0] * 4),
    ("robot.gravity", [0.0, -9.81]),
])
def test_wrong_array_length_is_an_error(tmp_path, key, value):
    with pytest.raises(ConfigError, match=key.split(".")[-1]):
        parameters.read_params_file(_write(tmp_path, _nest(key, value)))


@pytest.mark.parametrize("key,value", [
    ("robot.masses", [0.0, -10.0, 0.0, 10.0]),
    ("robot.velocity_limits", [1.0, 0.0, 1.0, 1.0]),
    ("robot.inertias", [0.0] * 6 + [0.01, 0.5, 0.0, 10 / 12, 0.0, 10 / 12] + [0.0] * 12),  # indefinite
])
def test_physically_impossible_chain_is_an_error(tmp_path, key, value):
    with pytest.raises(ConfigError):
        parameters.read_params_file(_write(tmp_path, _nest(key, value)))


def test_inconsistent_limits_are_an_error(tmp_path):
    with pytest.raises(ConfigError):
        parameters.read_params_file(_write(tmp_path, {"robot": {"position_lower": [1.0] * 4, "position_upper": [0.0] * 4}}))


@pytest.mark.parametrize("text", [
    "duration: 2.0\n",  # no header at all
    "base_reaction_planner:\n  duration: 2.0\n",  # no ros__parameters
    "other_node:\n  ros__parameters:\n    duration: 2.0\n",  # another node's section
    "base_reaction_planner:\n  ros__parameters: 3\n",
    "- 1\n- 2\n",
    "",
])
def test_file_without_the_node_header_is_an_error(tmp_path, text):
    path = tmp_path / "params.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match="ros__parameters"):
        parameters.read_params_file(path)


def test_missing_file_is_an_error(tmp_path):
    with pytest.raises(ConfigError, match="nothing.yaml"):
        parameters.read_params_file(tmp_path / "nothing.yaml")


def test_invalid_yaml_is_an_error(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text("base_reaction_planner:\n  ros__parameters:\n    duration: [1, 2\n")
    with pytest.raises(ConfigError):
        parameters.read_params_file(path)


def test_invalid_yaml_error_is_one_line(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text("base_reaction_planner:\n  ros__parameters:\n    duration: [1, 2\n")
    with pytest.raises(ConfigError) as info:
        parameters.read_params_file(path)
    assert "\n" not in str(info.value)


def test_other_errors_are_one_line(tmp_path):
    for params in ({"bogus": 1}, {"duration": "fast"}, {"robot": {"dh_a": [1.0]}}):
        with pytest.raises(ConfigError) as info:
            parameters.read_params_file(_write(tmp_path, params))
        assert "\n" not in str(info.value)


def test_check_value_directly():
    assert parameters.check_value("duration", 3) == 3.0
    assert parameters.check_value("shape_degree", 2.0) == 2
    with pytest.raises(ConfigError, match="nope"):
        parameters.check_value("nope", 1)
    with pytest.raises(ConfigError):
        parameters.check_value("max_condition", 1.0)  # below its bound
