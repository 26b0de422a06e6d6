"""Joint limits: the joint_limits.* overrides (MoveIt's layout) and checks.check_limits on every quantity.

What these tests prove:

* ``joint_limits.with_overrides`` sets, replaces and removes position,
  velocity, acceleration and effort limits as documented, for URDF and DH
  arms, and refuses unknown fields (jerk too), unknown joints, wrong types,
  non-positive limits and a ``has_*_limits: true`` with no limit anywhere.
* ``config`` reads the family from a params file and refuses typos there.
* ``checks.check_limits`` checks both bounds of acceleration and effort (each
  bound has a plan that breaks only it and is refused, and the same plan passes
  once that limit is removed), with joint, quantity, value, unit, limit and time
  in the message; efforts are the plan's own RNEA.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import yaml

from base_reaction_planner import parameters
from base_reaction_planner.core import checks, planner
from base_reaction_planner.core.errors import JointLimitViolation
from base_reaction_planner.core.model import joint_limits
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.joint_limits import JointLimitsError, with_overrides
from base_reaction_planner.core.model.urdf import chain_from_urdf
from helpers.paths import ROOT
from helpers.planning_fixtures import report_plan, with_joint

TEST_ARM = (ROOT / "test" / "data" / "test_arm.urdf").read_text()
INF = np.inf


def urdf_chain():
    return chain_from_urdf(TEST_ARM, "base_link", "tool0")


def jl(joint, **fields):
    return {f"joint_limits.{joint}.{field}": value for field, value in fields.items()}


# --- overrides ---------------------------------------------------------------------------------


def test_no_overrides_is_the_same_chain():
    chain = urdf_chain()
    assert with_overrides(chain, {"duration": 2.0}) is chain


def test_acceleration_limits_are_added():
    chain = with_overrides(urdf_chain(), {**jl("j1", has_acceleration_limits=True, max_acceleration=4.0),
                                          **jl("j2", has_acceleration_limits=True, max_acceleration=1)})
    np.testing.assert_array_equal(chain.acceleration_limits, [4.0, 1.0, INF, INF])
    np.testing.assert_array_equal(chain.velocity_limits, [2.5, 0.5, INF, 3.0])  # untouched


def test_urdf_limits_are_replaced_or_removed():
    chain = with_overrides(urdf_chain(), {
        **jl("j1", has_position_limits=True, min_position=-1.0, max_position=2.0, has_velocity_limits=True,
             max_velocity=1.0, has_effort_limits=True, max_effort=50.0),
        **jl("j4", has_position_limits=False, has_velocity_limits=False, has_effort_limits=False,
             has_acceleration_limits=False, max_acceleration=0),  # MoveIt's generated files carry "max_acceleration: 0"
        **jl("j3", has_position_limits=True, min_position=-3.0, max_position=3.0),  # a continuous joint bounded
    })
    np.testing.assert_array_equal(chain.lower_limits, [-1.0, -0.5, -3.0, -INF])
    np.testing.assert_array_equal(chain.upper_limits, [2.0, 0.5, 3.0, INF])
    np.testing.assert_array_equal(chain.velocity_limits, [1.0, 0.5, INF, INF])
    np.testing.assert_array_equal(chain.effort_limits, [50.0, 300.0, INF, INF])
    np.testing.assert_array_equal(chain.acceleration_limits, [INF] * 4)


def test_a_bound_without_its_flag_applies_and_a_flag_without_a_bound_keeps_the_models():
    chain = with_overrides(urdf_chain(), {**jl("j1", max_velocity=0.7, min_position=-2.0),
                                          **jl("j2", has_velocity_limits=True)})
    assert chain.velocity_limits[0] == 0.7 and (chain.lower_limits[0], chain.upper_limits[0]) == (-2.0, 3.0)
    assert chain.velocity_limits[1] == 0.5  # the URDF's


def test_a_flag_with_no_limit_anywhere_is_refused():
    with pytest.raises(JointLimitsError, match="j3.has_velocity_limits is true but joint_limits.j3.max_velocity is "
                                               "not set and the robot model has no such limit"):
        with_overrides(urdf_chain(), jl("j3", has_velocity_limits=True))
    with pytest.raises(JointLimitsError, match="max_acceleration is not set"):
        with_overrides(urdf_chain(), jl("j1", has_acceleration_limits=True))


@pytest.mark.parametrize("params, words", [
    (jl("j9", max_velocity=1.0), ["joint_limits.j9", "no joint 'j9'", "j1, j2, j3, j4"]),
    (jl("j1", max_velocty=1.0), ["unknown joint-limits field 'max_velocty'", "max_velocity"]),
    (jl("j1", has_jerk_limits=True), ["'has_jerk_limits'", "jerk limits are not used"]),
    (jl("j1", max_velocity=0.0), ["velocity limit must be > 0"]),
    (jl("j1", max_effort=-5.0), ["effort limit must be > 0"]),
    (jl("j1", min_position=2.0, max_position=1.0), ["lower limit 2.0 exceeds upper limit 1.0"]),
    (jl("j1", max_velocity="fast"), ["must be a finite number", "'fast'"]),
    (jl("j1", max_velocity=float("nan")), ["must be a finite number"]),
    (jl("j1", has_velocity_limits="yes"), ["must be true or false"]),
    (jl("j1", max_velocity=True), ["must be a finite number"]),
    ({"joint_limits.max_velocity": 1.0}, ["expected joint_limits.<joint>.<field>"]),
], ids=["unknown_joint", "typo", "jerk", "zero_speed", "negative_effort", "min_above_max", "string", "nan",
        "flag_string", "bool_bound", "no_joint"])
def test_bad_overrides_are_refused_with_the_reason(params, words):
    with pytest.raises(JointLimitsError) as info:
        with_overrides(urdf_chain(), params)
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_joint_names_with_dots_are_split_at_the_last_dot():
    assert joint_limits.split_name("joint_limits.arm.joint.1.max_effort") == ("arm.joint.1", "max_effort")


def test_overrides_work_for_a_dh_arm_and_through_config():
    params = dict(parameters.defaults(), **jl("joint_4", has_acceleration_limits=True, max_acceleration=9.0,
                                           has_effort_limits=True, max_effort=80.0))
    chain = parameters.build_chain(params)
    np.testing.assert_array_equal(chain.acceleration_limits, [INF, INF, INF, 9.0])
    np.testing.assert_array_equal(chain.effort_limits, [INF, INF, INF, 80.0])
    np.testing.assert_array_equal(chain.velocity_limits, [INF] * 4)  # the DH arrays' 1e9: no limit
    with pytest.raises(parameters.ConfigError, match="no joint 'shoulder'"):
        parameters.build_chain(dict(params, **jl("shoulder", max_velocity=1.0)))


def test_a_params_file_with_joint_limits_is_read_and_typos_refused(tmp_path):
    tree = yaml.safe_load((ROOT / "config" / "nasa_4dof.yaml").read_text())
    section = tree["base_reaction_planner"]["ros__parameters"]
    section["joint_limits"] = {"joint_2": {"has_acceleration_limits": True, "max_acceleration": 5.0}}
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(tree))
    params = parameters.read_params_file(path)
    assert params["joint_limits.joint_2.max_acceleration"] == 5.0
    assert parameters.build_chain(params).acceleration_limits[1] == 5.0
    section["joint_limits"]["joint_2"]["max_acceleraton"] = 5.0
    path.write_text(yaml.safe_dump(tree))
    with pytest.raises(parameters.ConfigError, match="unknown joint-limits field 'max_acceleraton'"):
        parameters.read_params_file(path)


# --- check_limits: acceleration and effort, both bounds -----------------------------------------


@pytest.fixture(scope="module")
def fixed_plan():
    return report_plan("fixed", "force")


@pytest.mark.parametrize("quantity, field, attr, unit", [
    ("acceleration", "accelerations", "acceleration", "rad/s^2"),
    ("effort", "joint_efforts", "effort", "N m"),
])
@pytest.mark.parametrize("sign", [1, -1], ids=["upper", "lower"])
def test_each_bound_of_acceleration_and_effort_is_checked(fixed_plan, quantity, field, attr, unit, sign):
    """A limit between one joint's two peaks: only the bound on the larger peak's side breaks.

    The joint's larger peak is positive in the plan; for the lower bound the
    plan's array is negated (check_limits reads the arrays as they are), so
    that peak lies below −limit and nothing exceeds +limit.
    """
    original = getattr(fixed_plan, field)
    high, low = original.max(axis=0), -original.min(axis=0)
    j = int(np.argmax(high / np.maximum(low, 1e-300)))  # the joint whose upper peak most exceeds its lower one
    assert high[j] > 0.5 and high[j] > 1.05 * low[j]
    limit = 0.5 * (high[j] + low[j])
    name = fixed_plan.joint_names[j]
    values = sign * original
    chain = with_joint(fixed_plan.problem.chain, name, **{attr: limit})
    plan = dataclasses.replace(fixed_plan, problem=dataclasses.replace(fixed_plan.problem, chain=chain),
                               **{field: values})
    with pytest.raises(JointLimitViolation) as info:
        checks.check_limits(plan)
    message = str(info.value)
    first = int(np.argmax(np.abs(values[:, j]) > limit))  # the first sample out of bounds is the one reported
    assert sign * values[first, j] > limit
    assert f"takes {name} to {quantity} {values[first, j]:.6g} {unit} at t = {plan.time[first]:.4g} s" in message
    assert f"outside [{-limit:.6g}, {limit:.6g}]" in message and "method 'fixed'" in message
    loose = dataclasses.replace(plan, problem=dataclasses.replace(
        plan.problem, chain=with_joint(chain, name, **{attr: 1.01 * high[j]})))
    assert checks.check_limits(loose) is loose


def test_efforts_checked_are_the_plans_own_and_units_follow_the_joint_type():
    """A prismatic joint's effort is a force [N]; check_limits reads plan.joint_efforts, not something else."""
    plan = report_plan("fixed", "force")
    efforts = plan.joint_efforts.copy()
    efforts[57, 2] = 1e6  # only this sample of joint_3 is out of any sane limit
    chain = with_joint(plan.problem.chain, "joint_3", effort=1e5)
    doctored = dataclasses.replace(plan, joint_efforts=efforts,
                                   problem=dataclasses.replace(plan.problem, chain=chain))
    with pytest.raises(JointLimitViolation, match=rf"joint_3 to effort 1e\+06 N m at t = {plan.time[57]:.4g} s"):
        checks.check_limits(doctored)
    prismatic = dataclasses.replace(chain, links=tuple(
        dataclasses.replace(link, joint_type="prismatic") if link.name == "joint_3" else link for link in chain.links))
    doctored = dataclasses.replace(doctored, problem=dataclasses.replace(plan.problem, chain=prismatic))
    with pytest.raises(JointLimitViolation, match=r"joint_3 to effort 1e\+06 N at t"):
        checks.check_limits(doctored)


def test_plan_raises_joint_limits_for_an_acceleration_limit_through_the_planner():
    """End to end: planner.plan refuses a plan that breaks an acceleration limit set by joint_limits.*."""
    from helpers.planning_fixtures import report_problem

    chain = with_overrides(ref.nasa_4dof(), jl("joint_4", has_acceleration_limits=True, max_acceleration=0.05))
    with pytest.raises(JointLimitViolation, match="joint_4 to acceleration"):
        planner.plan(report_problem(chain=chain), "fixed", "force")
