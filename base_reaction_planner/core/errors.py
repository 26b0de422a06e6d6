"""Planning errors, one class per way a request can fail.

Each is a ``ValueError`` so that plain callers can catch it as such; the ROS
node maps ``code`` onto the service's error constants.
"""

from __future__ import annotations


class PlanningError(ValueError):
    """A request that cannot be planned; ``code`` names the reason."""

    code = "internal_error"


class InvalidRequest(PlanningError):
    """A field is malformed: NaN, inf, a negative time, an unknown name."""

    code = "invalid_request"


class InvalidStartState(PlanningError):
    """The start configuration is malformed or violates the joint limits."""

    code = "invalid_start_state"


class GoalUnreachable(PlanningError):
    """The straight end-effector line leaves the workspace."""

    code = "goal_unreachable"


class InfeasibleTiming(PlanningError):
    """No timing law meets the duration, distance and acceleration bound."""

    code = "infeasible_timing"


class SingularPath(PlanningError):
    """J_n becomes (nearly) singular along the path."""

    code = "singular_path"


class UnresolvedMotion(PlanningError):
    """The plan changes faster than its output grid (``sample_period``) resolves where J_n is well conditioned:
    the method's motion is too fast for the grid, not the path near a singularity."""

    code = "unresolved_motion"


class JointLimitViolation(PlanningError):
    """No plan of the method keeps within the joint position, velocity, acceleration and effort limits."""

    code = "joint_limits"


class PlanningCancelled(PlanningError):
    """The caller cancelled the plan while it ran (:mod:`base_reaction_planner.core.cancellation`)."""

    code = "cancelled"
