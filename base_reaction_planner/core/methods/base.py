"""What every planning method is: a name, a one-line summary, and a function problem, objective → plan.

A method plans the redundant joints' motion along the problem's path
(rest to rest, the path timed by the problem's speed law) and returns a
:class:`~base_reaction_planner.core.plan.Plan` sampled on the output grid.
It is registered in :mod:`base_reaction_planner.core.methods` and reached
through :func:`base_reaction_planner.core.planner.plan`, which handles what
is common to all (validation, a goal already reached, an arm with no
redundancy left, optimised speed laws, the checks of the finished plan).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from base_reaction_planner.core.cost import Objective
from base_reaction_planner.core.plan import Plan
from base_reaction_planner.core.problem import PlanningProblem


@dataclass(frozen=True)
class Method:
    """A planning method.

    ``cost_free``: its motion does not depend on the cost case (planned once,
    judged by each). ``falls_back``: a plan of it that fails a check is replaced by the best other plan that
    passes them (:func:`~base_reaction_planner.core.planner.plan`). Which methods plan under an optimised speed law is the
    timing's business (:mod:`base_reaction_planner.core.timing.timed_plan`).
    """

    name: str
    summary: str
    plan: Callable[[PlanningProblem, Objective], Plan]
    cost_free: bool = False
    falls_back: bool = False
