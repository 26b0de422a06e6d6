"""The joint-limit check of a finished plan: every bound of every quantity, both sides."""

from __future__ import annotations

import dataclasses
import re

import pytest

from base_reaction_planner.core import checks, planner
from base_reaction_planner.core.errors import JointLimitViolation
from helpers.planning_fixtures import report_plan, with_joint


def _with_limits(plan, joint, **limits):
    problem = dataclasses.replace(plan.problem, chain=with_joint(plan.problem.chain, joint, **limits))
    return dataclasses.replace(plan, problem=problem)


def test_check_limits_passes_a_plan_within_every_limit():
    plan = report_plan("fixed", "force")
    inside = _with_limits(plan, "joint_4", lower=2.1, upper=2.5, velocity=0.4)
    assert checks.check_limits(inside) is inside


@pytest.mark.parametrize("joint, limits, quantity, outside", [
    ("joint_4", dict(lower=2.1597), "position", lambda x: x < 2.1597),  # the mutant: lower bounds ignored
    ("joint_2", dict(upper=0.6), "position", lambda x: x > 0.6),
    ("joint_3", dict(velocity=1.0), "velocity", lambda x: x > 1.0),  # +side: q̇₃ reaches +1.49 rad/s
])
def test_check_limits_refuses_each_bound(joint, limits, quantity, outside):
    plan = _with_limits(report_plan("fixed", "force"), joint, **limits)
    with pytest.raises(JointLimitViolation, match=f"takes {joint} to {quantity} ") as info:
        checks.check_limits(plan)
    assert outside(float(re.search(rf"to {quantity} ([-0-9.e+]+) \S+ at", str(info.value)).group(1)))


def test_check_limits_refuses_the_negative_side_of_a_velocity_limit():
    plan = report_plan("fixed", "force")
    reversed_ = dataclasses.replace(plan, velocities=-plan.velocities)  # q̇₄ now in [−0.376, 0.152] rad/s
    assert checks.check_limits(_with_limits(reversed_, "joint_4", velocity=0.4))
    with pytest.raises(JointLimitViolation, match=r"joint_4 to velocity -0\.3\d* rad/s at .* outside \[-0\.3, 0\.3\]"):
        checks.check_limits(_with_limits(reversed_, "joint_4", velocity=0.3))


def test_a_plan_below_a_lower_limit_is_never_returned():
    """The issue's case end to end: fixed takes joint_4 to 2.1097 rad, below 2.1597."""
    plan = report_plan("fixed", "force")
    problem = dataclasses.replace(plan.problem, chain=with_joint(plan.problem.chain, "joint_4", lower=2.1597))
    with pytest.raises(JointLimitViolation):
        planner.plan(problem, "fixed", "force")
