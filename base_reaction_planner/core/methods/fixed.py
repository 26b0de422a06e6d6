"""The ``fixed`` baseline: the redundant joints held at their start values, q_n from exact IK.

The redundancy unused: every optimised plan is compared with this one (the
service's ``baseline_*`` figures are its cycloid plan of the same duration).
"""

from __future__ import annotations

import time

import numpy as np

from base_reaction_planner.core.cost import Objective
from base_reaction_planner.core.plan import JointMotion, Plan, assemble
from base_reaction_planner.core.problem import PlanningProblem


def plan_fixed(problem: PlanningProblem, objective: Objective) -> Plan:
    """Redundant joints held still: q̇_r = 0."""
    started = time.perf_counter()
    path, resolver = problem.path(), problem.resolver()
    red = list(resolver.split.redundant)
    t = problem.sample_times()
    r, v, a = path.evaluate(t)
    qr = np.tile(problem.start_positions[red], (t.size, 1))
    q = resolver.track(t, r, qr, problem.start_positions)
    zero = np.zeros_like(qr)
    qd, qdd, frames, dynamics = resolver.motion(q, v, a, zero, zero)
    return assemble(problem, "fixed", objective, JointMotion(t, q, qd, qdd), started, frames=frames,
                    dynamics=dynamics, targets=r)
