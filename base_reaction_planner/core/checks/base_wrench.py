"""The limits on the base every plan keeps: ``max_base_force``, ``max_base_moment`` and
``max_base_angular_momentum`` (the arm's momentum the attitude control must absorb); 0: none."""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.errors import InfeasibleTiming, PlanningCancelled, PlanningError
from base_reaction_planner.core.plan import Plan
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.optimised_laws import shortest_law

WRENCH_TOLERANCE = 1e-3
"""A plan exceeds a base-wrench limit when its peak is above (1 + this) × the limit (the grids' accuracy)."""


def check_base_wrench(plan: Plan) -> Plan:
    """Raise :class:`InfeasibleTiming` if the plan's peak |F₀|, |N₀| or |L| exceeds the settings' limits.

    The message says the peak reached and the shortest duration of a motion
    along the path (redundant joints held) that keeps within the limits.
    """
    settings = plan.problem.settings
    for limit, magnitudes, name, unit, what in (
            (settings.max_base_force, np.linalg.norm(plan.base_force, axis=1), "max_base_force", "N", "|F0|"),
            (settings.max_base_moment, np.linalg.norm(plan.base_moment, axis=1), "max_base_moment", "N m", "|N0|"),
            (settings.max_base_angular_momentum, np.linalg.norm(plan.angular_momentum, axis=1),
             "max_base_angular_momentum", "N m s", "|L|")):
        if limit > 0.0 and magnitudes.max() > limit * (1.0 + WRENCH_TOLERANCE):
            k = int(np.argmax(magnitudes))
            raise InfeasibleTiming(
                f"method {plan.method!r} with timing {settings.timing!r} ({plan.time[-1]:g} s) reaches peak {what} "
                f"{magnitudes[k]:.5g} {unit} at t = {plan.time[k]:.4g} s, above {name} {limit:g} {unit}; "
                f"{shortest_within_limits(plan.problem)}")
    return plan


def shortest_within_limits(problem: PlanningProblem) -> str:
    """What the time-optimal law along the path (q_r held) says about the limits, as a sentence.

    A shortest duration above T is the fix (a duration at least that long); one at or below T is not: a law of
    this duration within the limits exists then (in zero gravity the time-optimal motion, slowed down uniformly,
    keeps within them, its wrench scaling with the square of the speed), so the sentence names the law instead.
    """
    try:
        solution = shortest_law(problem)
    except PlanningCancelled:
        raise
    except PlanningError as exc:
        return f"no motion along this path meets the limits: {exc}"
    shortest = solution.law.duration
    if shortest > problem.duration:
        return (f"the shortest motion along this path within the limits (redundant joints held) takes "
                f"{shortest:.6g} s (timing: time_optimal): ask for a duration of at least that")
    can = "can" if not np.any(problem.chain.gravity) else "may"  # the scaling holds without gravity
    return (f"this path {can} be timed within the limits in {problem.duration:g} s: timing min_peak with method "
            f"fixed keeps them inside its optimisation (the fastest motion within them, timing time_optimal, takes "
            f"{shortest:.6g} s)")
