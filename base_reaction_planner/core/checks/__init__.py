"""Checks of a request before planning (:mod:`.request`) and of a finished plan: its base-wrench limits
(:mod:`.base_wrench`), its resolution by its own output grid (:mod:`.grid`), its joint limits (:mod:`.limits`)."""

from base_reaction_planner.core.checks.base_wrench import check_base_wrench
from base_reaction_planner.core.checks.grid import check_resolved
from base_reaction_planner.core.checks.limits import check_limits, limit_usage
from base_reaction_planner.core.checks.request import check_reach, validate
from base_reaction_planner.core.plan import Plan


def check_plan(plan: Plan) -> Plan:
    """Every check of a finished plan, in the error precedence: base-wrench limits (``InfeasibleTiming``), the
    output grid (``SingularPath``), the joint limits (``JointLimitViolation``); the plan itself if it passes."""
    return check_limits(check_resolved(check_base_wrench(plan)))


__all__ = ["check_base_wrench", "check_limits", "check_plan", "check_reach", "check_resolved", "limit_usage",
           "validate"]
