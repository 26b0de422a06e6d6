"""``pinv``'s compiled integration (``methods.compiled_pinv``) equals its NumPy loop.

Whole plans are made both ways (BASE_REACTION_PLANNER_NUMBA=0 and 1) on three arms. With a bound on
cond(J_n) just below what the path reaches, the kernel hands the intervals near the bound to the NumPy loop
(its own test of the condition is conservative) and both raise the same SingularPath at the same sample.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.errors import SingularPath
from base_reaction_planner.core.methods import compiled_pinv, pinv
from base_reaction_planner.core.model import compiled
from base_reaction_planner.core.model.kinematics import jacobian
from base_reaction_planner.core.model.reference_arm import nasa_4dof
from helpers import space_arm
from helpers.planning_fixtures import report_problem, seven_problem

PROBLEMS = {"report_in_gravity": lambda: report_problem(chain=nasa_4dof(gravity=(1.3, -2.1, -9.81))),
            "seven": seven_problem, "space_arm": space_arm.problem}

pytestmark = pytest.mark.skipif(not compiled.enabled(), reason="Numba is not installed: only the NumPy path exists")


def _both(monkeypatch, call):
    monkeypatch.setenv(compiled.ENV, "0")
    assert not compiled_pinv.enabled(3)
    reference = call()
    monkeypatch.setenv(compiled.ENV, "1")
    assert compiled_pinv.enabled(3)
    return reference, call()


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_a_pinv_plan_is_the_same_both_ways(name, monkeypatch):
    reference, fast = _both(monkeypatch, lambda: planner.plan(PROBLEMS[name](), "pinv", "force"))
    for field in ("positions", "velocities", "accelerations", "base_force", "base_moment", "joint_efforts"):
        want, got = getattr(reference, field), getattr(fast, field)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * max(1.0, np.max(np.abs(want))))
    assert fast.summary.cost_integral == pytest.approx(reference.summary.cost_integral, rel=1e-12)


def test_near_the_condition_bound_both_ways_raise_the_same_error(monkeypatch):
    problem = seven_problem()
    plan = planner.plan(problem, "pinv", "force")
    non = list(problem.resolver().split.nonredundant)
    worst = float(np.max(np.linalg.cond(jacobian(problem.chain, plan.positions)[:, :, non])))
    tight = dataclasses.replace(problem, settings=dataclasses.replace(problem.settings, max_condition=0.97 * worst))
    messages = []
    for env in ("0", "1"):
        monkeypatch.setenv(compiled.ENV, env)
        with pytest.raises(SingularPath) as info:
            planner.plan(tight, "pinv", "force")
        messages.append(str(info.value))
    assert messages[0] == messages[1]


def test_intervals_the_kernel_hands_over_plan_the_same(monkeypatch):
    """The kernel's bound on cond(J_n) is up to 3 times cond(J_n): with the limit just above cond(J_n), the
    kernel hands the intervals to the NumPy loop, which plans them, and the plan is the reference's."""
    problem = seven_problem()
    reference = planner.plan(problem, "pinv", "force")
    non = list(problem.resolver().split.nonredundant)
    worst = float(np.max(np.linalg.cond(jacobian(problem.chain, reference.positions)[:, :, non])))
    near = dataclasses.replace(problem, settings=dataclasses.replace(problem.settings, max_condition=1.001 * worst))
    handed = []
    original = pinv._interval
    monkeypatch.setattr(pinv, "_interval", lambda *args: (handed.append(args[-1]), original(*args))[1])
    monkeypatch.setenv(compiled.ENV, "1")
    plan = planner.plan(near, "pinv", "force")
    assert handed
    np.testing.assert_allclose(plan.positions, reference.positions, rtol=0, atol=1e-12)
