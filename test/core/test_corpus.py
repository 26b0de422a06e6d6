"""Arms we did not write: UR10, Baxter's and Talos's left arms, TIAGo's arm and SO-100 from example-robot-data,
and the 7-joint DH chain of the tests at 2 rad/s (test/helpers/corpus.py). None has acceleration limits.

What these tests prove, on a representative subset (the complete sweep of every method, cost and timing on
every arm is ``make corpus``, benchmarks/corpus.py):

* every URDF loads (point masses and unphysical tensors off the chain included) into a chain whose tool pose,
  Jacobian, base wrench and joint efforts are Pinocchio's, from the same URDF text;
* every plan listed succeeds and passes checks computed independently of the planner: the tool point
  (Pinocchio's FK of the samples) on the line from the start to the goal, the tool frame held for the pose task,
  the wrench and efforts Pinocchio's RNEA of the samples, q, q̇, q̈ consistent between samples except across
  declared steps, at rest at both ends, no end acceleration the summary does not declare; and the planner's own
  limit and grid checks;
* ``global`` is at or below ``fixed`` and ``pinv`` in its own cost, is its own optimum (no fallback), converged
  between refinement levels, and keeps the default acceleration bounds of the redundant joints it moves;
* on SO-100 every method and cost plans (``report``: refused with JOINT_LIMITS, the reason stated).
"""

from __future__ import annotations

import dataclasses
import functools
import re

import numpy as np
import pytest

from base_reaction_planner.core import checks, planner
from base_reaction_planner.core.cost import WRENCH_COSTS as COST_CASES
from base_reaction_planner.core.errors import JointLimitViolation
from base_reaction_planner.core.methods.integral.default_bounds import (
    RESOLVED_SAMPLES,
    optimiser_bounds,
)
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from base_reaction_planner.core.model.urdf import chain_from_urdf, parse_urdf
from base_reaction_planner.core.plan import integrate
from helpers import corpus
from helpers.pinocchio_oracle import PinocchioArm, assert_rel_close, random_states
from helpers.plan_oracle import Oracle, motion_of_plan, undeclared_end_acceleration

# (arm, task, timing, method, cost): success expected, with the checks of the module docstring
PLANS = [
    ("ur10", "position", "cycloid", "fixed", "force"),
    ("ur10", "position", "cycloid", "pinv", "force"),
    ("ur10", "position", "cycloid", "local", "moment"),
    ("ur10", "position", "cycloid", "global", "force"),
    ("ur10", "position", "cycloid", "global", "moment"),
    ("ur10", "position", "optimal", "fixed", "moment"),
    ("ur10", "position", "optimal", "global", "moment"),
    ("talos_left", "position", "cycloid", "fixed", "moment"),
    ("talos_left", "position", "cycloid", "pinv", "moment"),
    ("talos_left", "position", "cycloid", "global", "moment"),
    ("tiago_arm", "position", "cycloid", "fixed", "force"),
    ("tiago_arm", "position", "cycloid", "pinv", "force"),
    ("tiago_arm", "pose", "cycloid", "fixed", "force"),
    ("tiago_arm", "pose", "cycloid", "pinv", "force"),
    ("tiago_arm", "pose", "cycloid", "global", "force"),
    ("baxter_left", "position", "cycloid", "fixed", "moment"),
    ("baxter_left", "position", "cycloid", "pinv", "moment"),
    ("baxter_left", "pose", "cycloid", "fixed", "moment"),
    ("baxter_left", "pose", "cycloid", "pinv", "moment"),
    ("baxter_left", "pose", "cycloid", "global", "moment"),
    ("seven_dof", "position", "cycloid", "fixed", "moment"),
    ("seven_dof", "position", "cycloid", "pinv", "moment"),
    ("seven_dof", "position", "cycloid", "global", "moment"),
] + [("so100", "position", "cycloid", method, cost) for method in ("fixed", "pinv", "local", "global")
     for cost in COST_CASES]
GLOBAL = [case for case in PLANS if case[3] == "global"]


def _problem(arm: str, task: str, timing: str):
    return dataclasses.replace(corpus.problem(arm, timing=timing), task=task)


@functools.cache
def _cases(arm: str, task: str, timing: str, method: str) -> dict:
    return planner.plan_cases(_problem(arm, task, timing), method)


def planned(arm, task, timing, method, cost):
    """Cached per process; the combined case through plan_cases, so that its weights are eq. 39's."""
    if cost == "combined":
        return _cases(arm, task, timing, method)["combined"]
    return _plan(arm, task, timing, method, cost)


@functools.cache
def _plan(arm, task, timing, method, cost):
    return planner.plan(_problem(arm, task, timing), method, cost)


@functools.cache
def _pinocchio(arm: str) -> PinocchioArm:
    return PinocchioArm(corpus.configuration(arm).chain, corpus.pinocchio_case(arm))


def _ids(case) -> str:
    return "-".join(case)


# --- the arms ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("arm", corpus.ARMS)
def test_the_arm_is_pinocchios(arm):
    """Tool pose, point Jacobian, base wrench and efforts on random states, against Pinocchio's model of the same
    URDF text (every joint off the chain locked at zero)."""
    chain = corpus.configuration(arm).chain
    oracle = _pinocchio(arm)
    rng = np.random.default_rng(2024)
    qs, qds, qdds = random_states(chain, 10, rng)
    poses, jacobians = kin.end_effector_pose(chain, qs), kin.jacobian(chain, qs)
    dyn = ne.inverse_dynamics(chain, qs, qds, qdds)
    for k in range(len(qs)):
        assert_rel_close(poses[k], oracle.tool_pose(qs[k]), 1e-9, "tool pose")
        assert_rel_close(jacobians[k], oracle.point_jacobian(qs[k]), 1e-9, "Jacobian")
        force, moment, tau = oracle.base_reaction(qs[k], qds[k], qdds[k])
        assert_rel_close(dyn.base_force[k], force, 1e-9, "base force")
        assert_rel_close(dyn.base_moment[k], moment, 1e-9, "base moment")
        assert_rel_close(dyn.joint_efforts[k], tau, 1e-9, "joint efforts")
    assert chain.total_mass == pytest.approx(sum(oracle.model.inertias[j].mass for j in range(1, oracle.model.njoints)),
                                             rel=1e-12)


@pytest.mark.parametrize("arm", corpus.ARMS)
def test_no_arm_has_acceleration_limits_and_every_one_has_speed_limits(arm):
    chain = corpus.configuration(arm).chain
    assert np.all(np.isinf(chain.acceleration_limits))
    assert np.all(np.isfinite(chain.velocity_limits)) and np.all(np.isfinite(chain.effort_limits))


def test_tiago_loads_beside_an_unphysical_inertia_on_its_mobile_base():
    """TIAGo's URDF gives a 1e-6 kg antenna on the mobile base an indefinite tensor; no arm chain takes that link,
    so the arm loads (test/core/model/test_urdf_errors.py: a chain that takes such a link is refused)."""
    xml = corpus.urdf_text("tiago_arm")
    assert "not positive semi-definite" in parse_urdf(xml).links["base_antenna_left_link"].error
    assert chain_from_urdf(xml, "torso_lift_link", "arm_tool_link").dof == 7


# --- plans -------------------------------------------------------------------------------------------------


def _urdf_checks(arm: str, plan) -> list[str]:
    """The module docstring's checks, with Pinocchio's model of the URDF."""
    oracle = _pinocchio(arm)
    problem = plan.problem
    out = []
    poses = np.array([oracle.tool_pose(q) for q in plan.positions])
    start = oracle.tool_pose(problem.start_positions)
    u = (problem.goal - start[:3, 3]) / np.linalg.norm(problem.goal - start[:3, 3])
    along = (poses[:, :3, 3] - start[:3, 3]) @ u
    off = poses[:, :3, 3] - start[:3, 3] - along[:, None] * u
    if np.max(np.linalg.norm(off, axis=1)) > 1e-9:
        out.append(f"the tool leaves the line by {np.max(np.linalg.norm(off, axis=1)):.3g} m")
    if np.linalg.norm(poses[-1, :3, 3] - problem.goal) > 1e-9 or np.min(np.diff(along)) < -1e-9:
        out.append("the tool does not end at the goal, or moves backwards")
    if problem.task == "pose" and np.max(np.abs(poses[:, :3, :3] - start[:3, :3])) > 1e-9:
        out.append("the tool frame turns (the pose task holds it)")
    scale = max(1.0, float(np.max(np.abs(plan.base_force))), float(np.max(np.abs(plan.base_moment))))
    for k in range(plan.time.size):
        force, moment, tau = oracle.base_reaction(plan.positions[k], plan.velocities[k], plan.accelerations[k])
        error = max(np.max(np.abs(force - plan.base_force[k])), np.max(np.abs(moment - plan.base_moment[k])))
        if error > 1e-9 * scale or np.max(np.abs(tau - plan.joint_efforts[k])) > 1e-9 * max(1.0, np.max(np.abs(tau))):
            out.append(f"wrench or efforts differ from Pinocchio's RNEA at t = {plan.time[k]:.4g} s")
            break
    out += Oracle._consistency(motion_of_plan(plan))
    if np.max(np.abs(plan.velocities[[0, -1]])) > 1e-9:
        out.append("not at rest at both ends")
    return out


@pytest.mark.parametrize("case", PLANS, ids=_ids)
def test_the_plan_passes_the_independent_checks(case):
    arm, task, timing, method, cost = case
    plan = planned(*case)
    if arm == "seven_dof":
        failures = Oracle("seven_dof", plan.problem.chain).check(motion_of_plan(plan))
    else:
        failures = _urdf_checks(arm, plan)
    assert not failures, failures
    checks.check_limits(checks.check_resolved(plan))
    assert undeclared_end_acceleration(plan) <= 1e-9
    assert plan.executable and plan.summary.max_tracking_error <= 1e-9


def _under(plan, weights) -> float:
    return integrate(plan.time, weights.evaluate(plan.base_force, plan.base_moment))


@pytest.mark.parametrize("case", GLOBAL, ids=_ids)
def test_global_is_at_or_below_fixed_and_pinv_in_its_own_cost(case):
    arm, task, timing, _, cost = case
    plan = planned(*case)
    for baseline in ("fixed", "pinv") if timing == "cycloid" else ("fixed",):
        other = planned(arm, task, timing, baseline, cost)
        assert _under(plan, plan.weights) <= _under(other, plan.weights) * (1 + 1e-9), baseline


@pytest.mark.parametrize("case", GLOBAL, ids=_ids)
def test_global_is_its_own_converged_optimum_within_the_default_bounds(case):
    plan = planned(*case)
    notes = " | ".join(plan.notes)
    assert "failed a check" not in notes and "holds the redundant joints" not in notes, notes
    assert "not converged" not in notes, notes
    history = [float(v) for v in re.findall(r"intervals: J = ([-+0-9.e]+)", notes)]
    floor = 1e-3 * planned(*case[:3], "fixed", case[4]).summary.cost_integral  # J near 0: judged against fixed's
    assert len(history) >= 2 and abs(history[-1] - history[-2]) <= 1e-4 * max(abs(history[-1]), floor), history
    problem = plan.problem
    bounds = optimiser_bounds(problem)
    assert bounds.defaults, "every redundant joint of these arms runs on a default bound"
    chain = problem.chain
    for j in bounds.defaults:
        expected = chain.velocity_limits[j] / (RESOLVED_SAMPLES * problem.sample_spacing)
        assert bounds.accelerations[j] == pytest.approx(expected, rel=1e-15)
        assert np.max(np.abs(plan.accelerations[:, j])) <= expected * (1 + 1e-6)
        assert f"{chain.joint_names[j]} {expected:.4g} rad/s^2" in notes


def test_report_on_an_arm_without_acceleration_limits_is_refused_with_its_reason():
    """The report's scheme chooses every step's rates afresh, without limits: on SO-100 that takes the wrist roll
    past its position limit. JOINT_LIMITS, naming the joint. (With the per-step Newton solver: the report's
    Hooke-Jeeves search takes about two minutes per case here and ends the same way; make corpus runs it.)"""
    problem = corpus.problem("so100", report_step_solver="newton")
    for cost in COST_CASES:
        with pytest.raises(JointLimitViolation, match=r"method 'report' takes \w+ to (position|velocity)"):
            planner.plan(problem, "report", cost)


def test_an_unresolved_global_plan_is_replaced_and_says_so(monkeypatch):
    """Without its default bounds, global's force optimum on SO-100 ends in a layer of its wrist that the output
    grid does not resolve (well conditioned: UNRESOLVED_MOTION). The answer is then the best plan of local, pinv
    and fixed that passes every check, labelled global, with a note naming the failure."""
    from base_reaction_planner.core.cost import FORCE, Objective
    from base_reaction_planner.core.errors import UnresolvedMotion
    from base_reaction_planner.core.methods.integral import default_bounds, refinement

    def none(problem, jerk=False):
        chain = problem.chain
        return default_bounds.OptimiserBounds(chain.acceleration_limits.copy(), np.full(chain.dof, np.inf), ())

    monkeypatch.setattr(refinement, "optimiser_bounds", none)
    problem = _problem("so100", "position", "cycloid")
    with pytest.raises(UnresolvedMotion, match="faster than the output grid"):
        checks.check_plan(refinement.plan_global(problem, Objective("force", FORCE)))
    plan = planner.plan(problem, "global", "force")
    notes = " | ".join(plan.notes)
    assert plan.method == "global" and "unresolved_motion" in notes and "the best of local, pinv, fixed" in notes
    checks.check_plan(plan)
    others = [planned("so100", "position", "cycloid", m, "force") for m in ("local", "pinv", "fixed")]
    assert plan.summary.cost_integral == pytest.approx(min(p.summary.cost_integral for p in others), rel=1e-12)
