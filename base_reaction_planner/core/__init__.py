"""The ROS-free planning core (numpy and scipy; numba optional, for speed).

Build an arm once, state a problem, plan::

    from base_reaction_planner.core import PlanningProblem, nasa_4dof, plan_with_baseline

    problem = PlanningProblem(nasa_4dof(), start_positions=[0.0, 0.37183426, -1.10714872, 2.1639961],
                              goal=[1.2, -0.5, 0.2], duration=2.0, max_acceleration=2.0)
    result = plan_with_baseline(problem, method="global", cost="force")
    print(result.plan.summary.peak_force, result.baseline.summary.peak_force)

Frames and units: the base frame is the arm's root (the wrench, goal and
gravity are in it; moments about its origin); SI units throughout, radians
for revolute joints.
"""

from base_reaction_planner.core.cost import COST_CASES, CostWeights, Objective
from base_reaction_planner.core.errors import (
                                               GoalUnreachable,
                                               InfeasibleTiming,
                                               InvalidRequest,
                                               InvalidStartState,
                                               JointLimitViolation,
                                               PlanningCancelled,
                                               PlanningError,
                                               SingularPath,
)
from base_reaction_planner.core.methods.registry import DEFAULT_METHOD, METHODS, REGISTRY, Method
from base_reaction_planner.core.model.chain import JointLimits, SerialChain
from base_reaction_planner.core.model.reference_arm import nasa_4dof
from base_reaction_planner.core.model.urdf import chain_from_urdf
from base_reaction_planner.core.plan import Plan, PlanSummary
from base_reaction_planner.core.planner import PlanResult, plan, plan_cases, plan_with_baseline
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import REQUEST_DEFAULTS, PlannerSettings, RequestDefaults
from base_reaction_planner.core.timing.law import TIMING_LAWS

__all__ = [
    "COST_CASES", "CostWeights", "Objective",
    "GoalUnreachable", "InfeasibleTiming", "InvalidRequest", "InvalidStartState", "JointLimitViolation",
    "PlanningCancelled", "PlanningError", "SingularPath",
    "DEFAULT_METHOD", "METHODS", "REGISTRY", "Method",
    "JointLimits", "SerialChain", "nasa_4dof", "chain_from_urdf",
    "Plan", "PlanSummary", "PlanResult", "plan", "plan_cases", "plan_with_baseline",
    "PlanningProblem", "REQUEST_DEFAULTS", "PlannerSettings", "RequestDefaults", "TIMING_LAWS",
]
