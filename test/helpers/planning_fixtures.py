"""Shared problems and once-per-process plans for the core planning tests (a helper, not a test).

The expensive plans (``report`` runs Hooke–Jeeves at every step; ``global`` refines a
spline) are computed at most once per pytest process through ``functools.cache`` and
shared by every test module that asks for them. Plans are frozen dataclasses; tests
must not modify their arrays.

Everything here is built from the spec (the report's §8.1, docs/reference-arm.md),
never from outputs of the code under test.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from base_reaction_planner.core import planner
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.problem import PlanningProblem

# §8.1 of the report (and docs/reference-arm.md): the example every method is run on.
from base_reaction_planner.core.settings import PlannerSettings
from helpers.chains import seven_dof_chain

REPORT_START = np.array([0.0, 0.37183426, -1.10714872, 2.1639961])
REPORT_GOAL = np.array([1.2, -0.5, 0.2])
REPORT_DURATION = 2.0
REPORT_MAX_ACCELERATION = 2.0
SAMPLE_PERIOD = 0.01  # the output grid, independent of the optimisation step

# The 7-joint test arm: 4 redundant joints, q_n = (joint_1, joint_3, joint_4 [prismatic]);
# cond(J_n) ≈ 3 at the start, the straight line of ≈ 0.39 m stays well inside the workspace.
SEVEN_START = np.full(7, 0.3)
SEVEN_OFFSET = np.array([0.0, 0.3, -0.25])  # goal − FK(start) [m]
SEVEN_REDUNDANT = ("joint_2", "joint_5", "joint_6", "joint_7")
SEVEN_DURATION = 2.0
SEVEN_MAX_ACCELERATION = 0.7  # feasible (minimum ≈ 0.56 m/s²); c ≈ 0.78, like the report's example


def report_problem(chain=None, goal=None, **settings) -> PlanningProblem:
    """The report's §8.1 example (optionally another chain/goal and non-default settings)."""
    return PlanningProblem(
        ref.nasa_4dof() if chain is None else chain,
        REPORT_START,
        REPORT_GOAL if goal is None else goal,
        REPORT_DURATION,
        REPORT_MAX_ACCELERATION,
        settings=PlannerSettings(**settings),
    )


def seven_problem(**settings) -> PlanningProblem:
    chain = seven_dof_chain()
    goal = kin.forward_kinematics(chain, SEVEN_START) + SEVEN_OFFSET
    return PlanningProblem(chain, SEVEN_START, goal, SEVEN_DURATION, SEVEN_MAX_ACCELERATION,
                           redundant_joints=SEVEN_REDUNDANT, settings=PlannerSettings(**settings))


def with_joint(chain, name: str, **limits):
    """A copy of ``chain`` with the limits of joint ``name`` changed (``lower=…``, ``velocity=…``)."""
    links = tuple(dataclasses.replace(link, limits=dataclasses.replace(link.limits, **limits))
                  if link.name == name else link for link in chain.links)
    return dataclasses.replace(chain, links=links)


@functools.cache
def report_cases(method: str, **settings) -> dict:
    """planner.plan_cases of the report's example for ``method``: force, moment, combined."""
    return planner.plan_cases(report_problem(**settings), method)


def report_plan(method: str, cost: str, **settings):
    """The report's example planned with ``method`` for one case (from the shared plan_cases)."""
    return report_cases(method, **settings)[cost]


@functools.cache
def seven_plan(method: str, cost: str = "force"):
    return planner.plan(seven_problem(), method, cost)


# --- independent checks on a plan -------------------------------------------------------


def tracking_error(plan) -> float:
    """max |r(t) − g(q)| with r(t) rebuilt here from the problem's cycloid and FK recomputed."""
    problem = plan.problem
    profile = problem.path().timing
    start = kin.forward_kinematics(problem.chain, problem.start_positions)
    delta = problem.goal - start
    norm = np.linalg.norm(delta)
    u = delta / norm if norm > 0 else np.zeros(3)
    s = np.atleast_1d(profile.evaluate(plan.time)[0])
    target = start + s[:, None] * u
    return float(np.max(np.linalg.norm(kin.forward_kinematics(problem.chain, plan.positions) - target, axis=1)))


def wrench_mismatch(plan) -> float:
    """Largest |RNEA(samples) − reported wrench| relative to the largest wrench component."""
    dyn = ne.inverse_dynamics(plan.problem.chain, plan.positions, plan.velocities, plan.accelerations)
    scale = max(np.max(np.abs(dyn.base_force)), np.max(np.abs(dyn.base_moment)), 1e-300)
    return float(max(np.max(np.abs(dyn.base_force - plan.base_force)),
                     np.max(np.abs(dyn.base_moment - plan.base_moment))) / scale)


def hermite_residuals(plan) -> tuple[np.ndarray, np.ndarray]:
    """How well the sampled q̇, q̈ are the derivatives of q, q̇ between samples.

    Position: q₁ − q₀ − h/2 (q̇₀ + q̇₁) − h²/12 (q̈₀ − q̈₁) = O(h⁵) for a smooth motion.
    Velocity: q̇₁ − q̇₀ − h/2 (q̈₀ + q̈₁) = O(h³). A velocity jump of Δ leaves ≈ h Δ / 2.
    """
    h = np.diff(plan.time)[:, None]
    q, qd, qdd = plan.positions, plan.velocities, plan.accelerations
    pos = q[1:] - q[:-1] - h / 2 * (qd[:-1] + qd[1:]) - h**2 / 12 * (qdd[:-1] - qdd[1:])
    vel = qd[1:] - qd[:-1] - h / 2 * (qdd[:-1] + qdd[1:])
    return pos, vel


def trapezoid(t, y) -> float:
    y = np.asarray(y, dtype=float)
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def cost_of(plan, weights) -> float:
    """∫ (w₁|F₀|² + w₂|N₀|²) dt on the plan's own samples (trapezoid), computed here."""
    b = weights.force * np.sum(plan.base_force**2, axis=1) + weights.moment * np.sum(plan.base_moment**2, axis=1)
    return trapezoid(plan.time, b)
