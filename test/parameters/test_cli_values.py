"""parameters.retype: values as the ROS 2 tools deliver them, back in their parameter's kind.

The inputs are what PyYAML (YAML 1.1, as rclpy's get_parameter_value uses it)
makes of ``str(value)``: checked here with yaml itself, so the cases are the
real ones, not a guess of them.
"""

from __future__ import annotations

import pytest
import yaml

from base_reaction_planner import parameters


def reparsed(value):
    """What ``ros2 param load`` hands the node for a file's ``value``: PyYAML's reading of ``str(value)``."""
    return yaml.safe_load(str(value))


@pytest.mark.parametrize("name, dumped, want", [
    ("ik_tolerance", 1e-10, 1e-10),
    ("hooke_jeeves.tolerance", 1e-07, 1e-07),
    ("max_condition", 1e16, 1e16),
    ("duration", 2, 2.0),
    ("goal", [1e-10, 2.0, -3.0], [1e-10, 2.0, -3.0]),
    ("goal", [1, -0.5, 0], [1.0, -0.5, 0.0]),
    ("robot.velocity_limits", [1e16, 1e9, 0.5, 2.0], [1e16, 1e9, 0.5, 2.0]),
    ("robot.gravity", [], []),
    ("robot.redundant_joints", [], []),
    ("joint_limits.joint_1.max_velocity", 5e-06, 5e-06),
    ("joint_limits.joint_1.max_velocity", None, None),
    ("joint_limits.joint_1.has_velocity_limits", None, None),
    ("joint_limits.joint_1.has_velocity_limits", True, True),
])
def test_what_the_reparse_changed_comes_back(name, dumped, want):
    got = parameters.retype(name, reparsed(dumped))
    assert got == want and type(got) is type(want), (reparsed(dumped), got)
    if isinstance(want, list):
        assert all(type(v) is float for v in got)


def test_the_reparse_really_changes_these():
    """The cases above are real: without retype, these are not numbers."""
    assert reparsed(1e-10) == "1e-10"
    assert reparsed([1e-10, 2.0]) == ["1e-10", 2.0]
    assert reparsed(None) == "None"
    assert yaml.safe_load("[]") == []


@pytest.mark.parametrize("text", ["", "~", "null", "Null", "NULL", "None", " null "])
def test_every_null_word_unsets_a_joint_limit_and_nothing_else(text):
    assert parameters.is_null(text)
    assert parameters.retype("joint_limits.j.max_effort", text) is None
    assert parameters.retype("robot.base_frame", text) == text  # a string parameter keeps its text
    assert parameters.retype("duration", text) == text  # refused by check_value, as before


@pytest.mark.parametrize("name, value", [
    ("duration", "two"), ("duration", True), ("goal", "[1, two, 3]"), ("goal", "1, 2, 3"),
    ("method", "global"), ("robot_description", "<robot name='1e-10'/>"), ("shape_degree", 3),
    ("robot.joint_names", ["a", "b"]), ("joint_limits.j.max_velocity", "fast"),
    ("joint_limits.j.has_position_limits", "yes"), ("joint_limits.j.bogus", "1e-3"), ("not_a_parameter", "1e-3"),
])
def test_anything_else_is_returned_unchanged(name, value):
    assert parameters.retype(name, value) is value


def test_check_value_accepts_what_retype_returns():
    assert parameters.check_value("ik_tolerance", parameters.retype("ik_tolerance", "1e-10")) == 1e-10
    with pytest.raises(parameters.ConfigError, match="must be true or false"):
        parameters.check_value("joint_limits.j.has_effort_limits", "false")
    assert parameters.check_value("joint_limits.j.has_effort_limits",
                                  parameters.retype("joint_limits.j.has_effort_limits", "false")) is False
