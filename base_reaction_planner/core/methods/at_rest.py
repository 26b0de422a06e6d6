"""The plan of a motion of zero length: the arm stays at rest at its start configuration.

Every method returns it when the goal is already reached
(:attr:`PlanningProblem.is_zero_motion`: |r_f − r_i| ≤ ``ik_tolerance``, the
accuracy every sample of every plan is held to): q(t) = q₀, q̇ = q̈ = 0 on the
output grid, and the base wrench that holding still exerts (zero in zero
gravity; the weight of the arm otherwise).
"""

from __future__ import annotations

import time

import numpy as np

from base_reaction_planner.core.cost import Objective
from base_reaction_planner.core.plan import JointMotion, Plan, assemble
from base_reaction_planner.core.problem import PlanningProblem


def plan_at_rest(problem: PlanningProblem, objective: Objective, method: str) -> Plan:
    """The at-rest plan, labelled with the ``method`` that was asked for."""
    started = time.perf_counter()
    t = problem.sample_times()
    q = np.tile(problem.start_positions, (t.size, 1))
    zero = np.zeros_like(q)
    note = (f"zero-length motion: the goal is {problem.distance:.3g} m from the start point, within ik_tolerance "
            f"({problem.settings.ik_tolerance:g} m); the arm stays at rest")
    return assemble(problem, method, objective, JointMotion(t, q, zero, zero.copy()), started, notes=(note,))
