"""Checks of a problem before any method runs, in the service's error precedence."""

from __future__ import annotations

from base_reaction_planner.core.errors import GoalUnreachable
from base_reaction_planner.core.model.workspace import reach_bound
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.timed_plan import needs_timing


def validate(problem: PlanningProblem) -> None:
    """Check a problem before any method runs, in the service's error precedence.

    A request fails on the first of these that it fails; each later one may
    assume the earlier ones passed:

    1. ``InvalidRequest``: a malformed field (shape, NaN, inf, a time ≤ 0, an
       unknown method or cost) — :class:`PlanningProblem` construction, and
       :func:`~base_reaction_planner.core.planner.plan` for the names;
    2. ``InvalidStartState``: the start outside the joint limits —
       :class:`PlanningProblem` construction;
    3. ``GoalUnreachable``: the goal outside the chain's outer reach
       (:func:`~base_reaction_planner.core.model.workspace.reach_bound`) — here;
    4. ``InfeasibleTiming``: no timing law meets T and the acceleration bound
       — here for the cycloid (``problem.path()`` builds it); an optimised
       law (``timing`` other than ``cycloid``) checks its own feasibility
       first thing when it is solved (:mod:`base_reaction_planner.core.timing.optimised_laws`);
       and a plan beyond a base-wrench limit (:mod:`.base_wrench`);
    5. ``SingularPath``, and ``GoalUnreachable`` for IK failing along the
       line (it leaves the workspace between its ends) — while a method runs;
       ``SingularPath`` also for a plan its output grid does not resolve
       (:mod:`.grid`);
    6. ``JointLimitViolation`` — the method, then :mod:`.limits`.
    """
    check_reach(problem)
    if not needs_timing(problem):
        problem.path()


def check_reach(problem: PlanningProblem) -> None:
    """Step 3 of :func:`validate`: ``GoalUnreachable`` if the goal lies beyond the chain's outer reach."""
    bound = reach_bound(problem.chain)
    excess = bound.excess(problem.goal)
    if excess > 0.0:
        where, centre = (", ".join(f"{v:.4g}" for v in x) for x in (problem.goal, bound.centre))
        raise GoalUnreachable(
            f"goal ({where}) m is out of reach: it is {excess + bound.radius:.4g} m from the first joint at ({centre}) m, "
            f"{excess:.4g} m beyond the arm's outer reach of {bound.radius:.4g} m (link lengths, tool offset and "
            "prismatic strokes added up)"
        )
