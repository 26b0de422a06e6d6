"""Redundancy resolution (§6.1, eqs. (18)–(20) corrected): the joint split and the Resolver.

Checks are against first principles, not against the Resolver's own formulas:
FK must hit the target, J q̇ must equal v, and J q̈ + J̇ q̇ must equal v̇ (eq. 12 corrected,
so eq. 20 corrected), with J̇ q̇ also taken independently by finite differences of J q̇
along a smooth motion.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import WRENCH_COSTS
from base_reaction_planner.core.errors import PlanningError, SingularPath
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.redundancy import JointSplit, Resolver
from helpers.chains import seven_dof_chain
from helpers.planning_fixtures import (
    REPORT_GOAL,
    REPORT_START,
    SEVEN_OFFSET,
    SEVEN_REDUNDANT,
    SEVEN_START,
    report_plan,
)

CASES = {
    "nasa_4dof": (ref.nasa_4dof, ("joint_1",)),
    "seven_dof": (seven_dof_chain, SEVEN_REDUNDANT),
}


def _resolver(name, **kw) -> Resolver:
    make, redundant = CASES[name]
    chain = make()
    return Resolver(chain, JointSplit.from_names(chain, redundant), **kw)


def _states(resolver: Resolver, count: int, seed: int, max_cond: float = 200.0):
    """Random (q, q̇, q̈) with J_n well conditioned (rejection sampling, seeded)."""
    rng = np.random.default_rng(seed)
    chain, non = resolver.chain, list(resolver.split.nonredundant)
    out = []
    while len(out) < count:
        q = rng.uniform(-np.pi, np.pi, chain.dof)
        q[~chain.is_revolute] = rng.uniform(-0.2, 0.3, np.count_nonzero(~chain.is_revolute))
        if np.linalg.cond(kin.jacobian(chain, q)[:, non]) < max_cond:
            out.append((q, rng.normal(size=chain.dof), rng.normal(size=chain.dof)))
    return out


# --- JointSplit ---------------------------------------------------------------------------


def test_split_by_names():
    chain = seven_dof_chain()
    split = JointSplit.from_names(chain, ["joint_7", "joint_2", "joint_5", "joint_6"])
    assert split.redundant == (1, 4, 5, 6)
    assert split.nonredundant == (0, 2, 3)
    split4 = JointSplit.from_names(ref.nasa_4dof(), ["joint_1"])
    assert split4.redundant == (0,) and split4.nonredundant == (1, 2, 3)


def test_split_unknown_name_is_an_error_naming_it():
    with pytest.raises(ValueError, match="joint_9"):
        JointSplit.from_names(ref.nasa_4dof(), ["joint_9"])


@pytest.mark.parametrize("names", [[], ["joint_1", "joint_2"]])
def test_split_wrong_count_is_an_error(names):
    with pytest.raises(ValueError):
        JointSplit.from_names(ref.nasa_4dof(), names)


def test_split_wrong_count_on_the_seven_joint_chain():
    with pytest.raises(ValueError):
        JointSplit.from_names(seven_dof_chain(), ["joint_1", "joint_2", "joint_3"])


def test_split_duplicate_name_is_an_error():
    with pytest.raises(ValueError):
        JointSplit.from_names(seven_dof_chain(), ["joint_1", "joint_1", "joint_2", "joint_3"])


def test_problem_with_bad_redundant_joints_fails_cleanly():
    problem = PlanningProblem(ref.nasa_4dof(), REPORT_START, [1.2, -0.5, 0.2], 2.0, 2.0, redundant_joints=("elbow",))
    with pytest.raises(PlanningError, match="elbow"):
        planner.plan(problem, "fixed", "force")


# --- Resolver -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(CASES))
def test_inverse_kinematics_hits_the_target(name):
    resolver = _resolver(name)
    chain, red, non = resolver.chain, list(resolver.split.redundant), list(resolver.split.nonredundant)
    rng = np.random.default_rng(11)
    states = _states(resolver, 40, seed=3, max_cond=30.0)
    q_true = np.array([q for q, _, _ in states])
    targets = kin.forward_kinematics(chain, q_true)
    guess = q_true[:, non] + rng.normal(scale=0.01, size=(len(states), len(non)))
    q = resolver.solve_positions(np.linspace(0.0, 1.0, len(states)), targets, q_true[:, red], guess)
    err = np.linalg.norm(kin.forward_kinematics(chain, q) - targets, axis=1)
    assert np.max(err) <= 1e-10
    np.testing.assert_array_equal(q[:, red], q_true[:, red])  # q_r is given, never changed
    assert np.max(np.abs(q[:, non] - q_true[:, non])) < 1e-6  # the nearby branch


LINES = {  # start configuration and the end-effector displacement of a line that stays clear of singularities
    "nasa_4dof": (REPORT_START, REPORT_GOAL - ref.START_POINT),
    "seven_dof": (SEVEN_START, SEVEN_OFFSET),
}


@pytest.mark.parametrize("name", list(CASES))
def test_tracking_a_line_keeps_the_end_effector_on_it(name):
    resolver = _resolver(name)
    chain, red = resolver.chain, list(resolver.split.redundant)
    q0, offset = LINES[name]
    r0 = kin.forward_kinematics(chain, q0)
    t = np.linspace(0.0, 1.0, 101)
    targets = r0 + (3 * t**2 - 2 * t**3)[:, None] * offset
    qr = q0[red] + 0.05 * np.sin(np.pi * t)[:, None] * np.ones(len(red))
    q = resolver.track(t, targets, qr, q0)
    assert np.max(np.linalg.norm(kin.forward_kinematics(chain, q) - targets, axis=1)) <= 1e-10
    np.testing.assert_array_equal(q[:, red], qr)
    assert np.max(np.abs(np.diff(q, axis=0))) < 0.1  # one continuous branch, no flips


@pytest.mark.parametrize("name", list(CASES))
def test_velocities_satisfy_eq_19(name):
    resolver = _resolver(name)
    chain, red = resolver.chain, list(resolver.split.redundant)
    rng = np.random.default_rng(17)
    for q, qd_r, _ in _states(resolver, 25, seed=7):
        v = rng.normal(size=3)
        qd = resolver.velocities(q[None], v[None], qd_r[red][None])[0]
        np.testing.assert_array_equal(qd[red], qd_r[red])
        assert np.max(np.abs(kin.jacobian(chain, q) @ qd - v)) <= 1e-12 * max(1.0, np.max(np.abs(qd)))


@pytest.mark.parametrize("name", list(CASES))
def test_accelerations_satisfy_corrected_eq_20(name):
    """J q̈ + J̇ q̇ = v̇, with J̇ from kinematics.jacobian_dot."""
    resolver = _resolver(name)
    chain, red = resolver.chain, list(resolver.split.redundant)
    rng = np.random.default_rng(19)
    for q, qd_any, qdd_r in _states(resolver, 25, seed=9):
        v, vdot = rng.normal(size=3), rng.normal(size=3)
        qd = resolver.velocities(q[None], v[None], qd_any[red][None])[0]
        qdd = resolver.accelerations(q[None], qd[None], vdot[None], qdd_r[red][None])[0]
        np.testing.assert_array_equal(qdd[red], qdd_r[red])
        lhs = kin.jacobian(chain, q) @ qdd + kin.jacobian_dot(chain, q, qd) @ qd
        scale = max(1.0, np.max(np.abs(qdd)), np.max(np.abs(qd)) ** 2)
        assert np.max(np.abs(lhs - vdot)) <= 1e-11 * scale


@pytest.mark.parametrize("name", list(CASES))
def test_accelerations_recover_a_known_motion(name):
    """Along q(t) = q₀ + A sin(ωt) + B t²: v = J q̇, v̇ by central differences of v; the Resolver,
    given q, q̇, v̇ and q̈_r, must return the true q̈_n (independent of any J̇ formula)."""
    resolver = _resolver(name)
    chain, red, non = resolver.chain, list(resolver.split.redundant), list(resolver.split.nonredundant)
    rng = np.random.default_rng(23)
    q0 = _states(resolver, 1, seed=13, max_cond=50.0)[0][0]
    amp, omega, quad = rng.normal(scale=0.3, size=chain.dof), 1.7, rng.normal(scale=0.2, size=chain.dof)

    def motion(t):
        return (q0 + amp * np.sin(omega * t) + quad * t * t, amp * omega * np.cos(omega * t) + 2 * quad * t,
                -amp * omega**2 * np.sin(omega * t) + 2 * quad)

    def ee_velocity(t):
        q, qd, _ = motion(t)
        return kin.jacobian(chain, q) @ qd

    h = 1e-5
    for t in (0.0, 0.13, 0.41):
        q, qd, qdd = motion(t)
        vdot = (ee_velocity(t + h) - ee_velocity(t - h)) / (2 * h)
        got = resolver.accelerations(q[None], qd[None], vdot[None], qdd[red][None])[0]
        np.testing.assert_allclose(got[non], qdd[non], rtol=0, atol=1e-7 * max(1.0, np.max(np.abs(qdd))))


def test_singular_nonredundant_jacobian_names_the_time_and_configuration():
    """q₄ = 0 stretches link 3 along link 2: J_n (q₂, q₃, q₄ columns) loses rank while J does not."""
    resolver = _resolver("nasa_4dof")
    chain = resolver.chain
    q = np.array([0.1, 0.4, -1.0, 0.0])
    assert np.linalg.matrix_rank(kin.jacobian(chain, q)) == 3  # the arm itself is not singular
    target = kin.forward_kinematics(chain, q)
    with pytest.raises(SingularPath) as info:
        resolver.solve_positions([0.37], target[None], q[[0]][None], q[1:][None])
    message = str(info.value)
    assert "0.37" in message
    assert re.search(r"q\s*=", message)


def test_condition_bound_is_configurable():
    q = np.array([0.1, 0.4, -1.0, 1.0])
    cond = np.linalg.cond(kin.jacobian(ref.nasa_4dof(), q)[:, 1:])
    target = kin.forward_kinematics(ref.nasa_4dof(), q)
    ok = _resolver("nasa_4dof", max_condition=cond * 1.5)
    np.testing.assert_allclose(ok.solve_positions([0.2], target[None], q[[0]][None], q[1:][None])[0], q, atol=1e-9)
    strict = _resolver("nasa_4dof", max_condition=cond / 1.5)
    with pytest.raises(SingularPath, match="0.2"):
        strict.solve_positions([0.2], target[None], q[[0]][None], q[1:][None])


def test_planning_from_a_singular_start_is_a_singular_path_error():
    start = np.array([0.0, 0.4, -1.0, 0.0])  # q₄ = 0: J_n singular at t = 0
    problem = PlanningProblem(ref.nasa_4dof(), start, [1.2, -0.5, 0.2], 2.0, 2.0)
    with pytest.raises(SingularPath, match="t = 0"):
        planner.plan(problem, "fixed", "force")


METHODS = ("fixed", "pinv", "local", "report", "global")


@pytest.mark.parametrize("case", WRENCH_COSTS)
@pytest.mark.parametrize("method", METHODS)
def test_the_end_effector_acceleration_is_the_path_s_at_every_sample(method, case):
    plan = report_plan(method, case)
    chain = plan.problem.chain
    _, v, vdot = plan.problem.path().evaluate(plan.time)
    jac = kin.jacobian(chain, plan.positions)
    acc = np.einsum("nij,nj->ni", jac, plan.accelerations) + kin.bias_acceleration(chain, plan.positions,
                                                                                   plan.velocities)
    np.testing.assert_allclose(acc, vdot, rtol=0, atol=1e-9 * np.max(np.abs(vdot)))
    np.testing.assert_allclose(np.einsum("nij,nj->ni", jac, plan.velocities), v, rtol=0,
                               atol=1e-9 * np.max(np.abs(v)))
