"""The planner: one entry point for every method.

* :func:`plan` — one method, one cost case;
* :func:`plan_cases` — one method, several cost cases (each summary then
  carries ∫B dt of all three);
* :func:`plan_with_baseline` — what the node and a user want: the plan and
  the ``fixed`` cycloid plan of the same duration to compare it with.

Every plan goes the same way: the request is validated
(:func:`~base_reaction_planner.core.checks.validate`), a motion of zero
length is planned at rest, an arm with no redundancy left gets the unique
(``fixed``) motion, an optimised speed law goes through
:mod:`~base_reaction_planner.core.timing.timed_plan`, any other request to
the method's own function (:mod:`~base_reaction_planner.core.methods.registry`);
the finished plan passes :func:`~base_reaction_planner.core.checks.check_plan`.

A ``global`` plan that fails a check of the finished plan (the output grid,
the joint limits, the base-wrench limits), or finds no motion within the
joint limits, is not the user's problem while another method's plan passes
every check: the answer is then the best of :data:`FALLBACK_METHODS` that
does (the lowest ∫B dt of the request's cost), with a note that says so.
"""

from __future__ import annotations

import dataclasses
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, replace

import numpy as np

from base_reaction_planner.core import progress
from base_reaction_planner.core.checks import check_plan, validate
from base_reaction_planner.core.cost import (
    COST_CASES,
    MOMENT,
    MOMENTUM,
    WRENCH_COSTS,
    CostWeights,
    Objective,
    case_weights,
)
from base_reaction_planner.core.errors import (
    InfeasibleTiming,
    InvalidRequest,
    JointLimitViolation,
    PlanningError,
    SingularPath,
    UnresolvedMotion,
)
from base_reaction_planner.core.methods.at_rest import plan_at_rest
from base_reaction_planner.core.methods.registry import DEFAULT_METHOD, METHODS, Method
from base_reaction_planner.core.methods.registry import method as find_method
from base_reaction_planner.core.plan import Plan, combined_from
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import REQUEST_DEFAULTS
from base_reaction_planner.core.spacecraft import free_floating
from base_reaction_planner.core.spacecraft.base_body import BaseBody
from base_reaction_planner.core.spacecraft.free_floating import FreeFloatingMotion
from base_reaction_planner.core.timing.timed_plan import (
    TIMING_METHODS,
    check_timing,
    cycloid_problem,
    needs_timing,
    plan_timed,
)

COST_FREE_TIMINGS = ("cycloid", "time_optimal")
"""Timings that do not depend on the cost (``optimal`` and ``min_peak`` follow it)."""

FALLBACK_METHODS = ("local", "pinv", "fixed")
"""What ``global`` answers with when its own plan fails a check: the best of these (that the timing allows) that
passes every check."""

CHECK_FAILURES = (InfeasibleTiming, SingularPath, UnresolvedMotion, JointLimitViolation)
"""The errors of :func:`~base_reaction_planner.core.checks.check_plan` (and ``global``'s own JOINT_LIMITS)."""

__all__ = ["DEFAULT_METHOD", "METHODS", "PlanResult", "cost_free", "plan", "plan_cases", "plan_with_baseline"]


@dataclass(frozen=True)
class PlanResult:
    """A plan and its baseline: the ``fixed`` cycloid plan of the same duration, without base-wrench limits.

    ``baseline`` is the plan itself when it is that plan, None when the
    baseline failed (``baseline_error`` says why). ``planning_time`` [s]:
    wall time of the plan (for ``combined``, with the force and moment plans
    it needs), not of the baseline. With a base body, ``free_floating`` (and
    ``baseline_free_floating``) say what the base and the tool would do if the
    base floated free (:mod:`~base_reaction_planner.core.spacecraft.free_floating`).
    """

    plan: Plan
    baseline: Plan | None
    baseline_error: str
    planning_time: float
    free_floating: FreeFloatingMotion | None = None
    baseline_free_floating: FreeFloatingMotion | None = None


def _check_cost(cost: str) -> None:
    if cost not in COST_CASES:
        raise InvalidRequest(f"unknown cost {cost!r}; known costs: {', '.join(COST_CASES)}")


def cost_free(problem: PlanningProblem, method: str) -> bool:
    """Whether the method's motion under the problem's timing ignores the cost case."""
    unique = not problem.split().redundant
    return (find_method(method).cost_free or unique) and problem.settings.timing in COST_FREE_TIMINGS


def _run(problem: PlanningProblem, method: Method, objective: Objective) -> Plan:
    with progress.run(method.name, objective.cost):
        return _dispatch(problem, method, objective)


def _dispatch(problem: PlanningProblem, method: Method, objective: Objective) -> Plan:
    if problem.is_zero_motion:
        return plan_at_rest(problem, objective, method.name)
    if method.name != "fixed" and not problem.split().redundant:
        return _unique(problem, method, objective)
    if needs_timing(problem):
        return plan_timed(problem, method.name, objective)
    return method.plan(problem, objective)


def _checked(problem: PlanningProblem, method: Method, objective: Objective) -> Plan:
    """The method's plan through every check; for a method that ``falls_back`` (``global``) the fallback of the
    module docstring."""
    try:
        plan = _run(problem, method, objective)
    except JointLimitViolation as exc:  # global: neither its optimum nor the held motion within the limits
        if not method.falls_back:
            raise
        return _fallback(problem, method, objective, exc)
    try:
        return check_plan(plan)
    except CHECK_FAILURES as exc:
        if not method.falls_back:
            raise
        return _fallback(problem, method, objective, exc)


def _fallback(problem: PlanningProblem, method: Method, objective: Objective, failure: PlanningError) -> Plan:
    """The best plan of :data:`FALLBACK_METHODS` that passes every check, labelled ``method``; else ``failure``."""
    allowed = TIMING_METHODS.get(problem.settings.timing, FALLBACK_METHODS)
    candidates = []
    for name in (m for m in FALLBACK_METHODS if m in allowed):
        try:
            candidates.append(check_plan(_run(problem, find_method(name), objective)))
        except PlanningError:
            continue
    if not candidates:
        raise failure
    best = min(candidates, key=lambda p: p.summary.cost_integral)
    tried = ", ".join(m for m in FALLBACK_METHODS if m in allowed)
    note = (f"the {method.name} optimum failed a check of the finished plan ({failure.code}: {failure}); this is the "
            f"{best.method} method's plan, the best of {tried} that passes every check")
    return replace(best, method=method.name, notes=best.notes + (note,))


def _unique(problem: PlanningProblem, method: Method, objective: Objective) -> Plan:
    """No redundant joint is left (a pose task on six joints): the motion along the path is unique, every
    method's plan is the ``fixed`` one."""
    if needs_timing(problem):
        check_timing(method.name, problem.settings.timing)
    plan = _run(problem, find_method("fixed"), objective)
    note = (f"no redundant joint is left for the {problem.task} task on {problem.chain.dof} joints: the motion is "
            f"unique and method {method.name!r} returns it")
    return replace(plan, method=method.name, notes=plan.notes + (note,))


def plan(problem: PlanningProblem, method: str = DEFAULT_METHOD, cost: str = REQUEST_DEFAULTS.cost,
         weights: CostWeights | None = None) -> Plan:
    """Plan one motion.

    ``cost`` is ``force``, ``moment``, ``combined`` (eqs. 33–39) or ``momentum`` (∫|L|² dt). For
    ``combined`` without explicit ``weights`` the force and moment plans of the
    same method are made first to fix w₁, w₂ (eq. 39). Explicit ``weights``
    override the case's own.
    """
    chosen = find_method(method)
    _check_cost(cost)
    validate(problem)
    if weights is None and cost == "combined":
        return plan_cases(problem, method, ("combined",))["combined"]
    if weights is None:
        weights = case_weights(cost)
    return _checked(problem, chosen, Objective(cost, weights))


def plan_cases(problem: PlanningProblem, method: str = DEFAULT_METHOD, cases=WRENCH_COSTS) -> dict[str, Plan]:
    """Plans for several cost cases of one method (by default the report's three), each summary carrying ∫B dt
    of every case.

    The force and moment plans that fix the combined case's weights (eq. 39) are kept for the last few
    requests (:data:`WEIGHT_PLANS_KEPT`): the same request again reuses them.
    """
    chosen = find_method(method)
    for case in cases:
        _check_cost(case)
    force, moment, reused = _weight_plans(problem, method)
    combined = combined_from(force, moment)
    out = {"force": force.with_combined_integral(combined), "moment": moment.with_combined_integral(combined)}
    if "combined" in cases:
        if cost_free(problem, method):
            out["combined"] = out["force"].with_cost("combined", combined)
        else:
            plan_c = _checked(problem, chosen, Objective("combined", combined, combined))
            spent = plan_c.summary.planning_time
            notes = plan_c.notes
            if reused:
                notes += ("w1, w2 (eq. 39) from the force and moment plans of the same request planned before",)
            else:
                spent += force.summary.planning_time + moment.summary.planning_time
            out["combined"] = replace(plan_c, summary=replace(plan_c.summary, planning_time=spent), notes=notes)
    if "momentum" in cases:
        out["momentum"] = (out["force"].with_cost("momentum", MOMENTUM) if cost_free(problem, method) else
                           _checked(problem, chosen, Objective("momentum", MOMENTUM, combined)))
    return {case: out[case] for case in cases}


WEIGHT_PLANS_KEPT = 8
"""How many requests' force and moment plans :func:`plan_cases` keeps (least recently used dropped)."""

_weight_plans_kept: OrderedDict = OrderedDict()
_weight_plans_lock = threading.Lock()


def forget_weight_plans() -> None:
    """Drop the kept force and moment plans (a benchmark timing the combined case from scratch)."""
    with _weight_plans_lock:
        _weight_plans_kept.clear()


def _weight_plans(problem: PlanningProblem, method: str) -> tuple[Plan, Plan, bool]:
    """(force plan, moment plan, whether they were kept from an earlier identical request)."""
    try:
        key = (method, request_key(problem))
    except TypeError:  # a part of the problem that has no value key (e.g. a timing law of an unknown type)
        key = None
    if key is not None:
        with _weight_plans_lock:
            kept = _weight_plans_kept.get(key)
            if kept is not None:
                _weight_plans_kept.move_to_end(key)
                return kept[0], kept[1], True
    force = plan(problem, method, "force")
    moment = force.with_cost("moment", MOMENT) if cost_free(problem, method) else plan(problem, method, "moment")
    if key is not None:
        with _weight_plans_lock:
            _weight_plans_kept[key] = (force, moment)
            while len(_weight_plans_kept) > WEIGHT_PLANS_KEPT:
                _weight_plans_kept.popitem(last=False)
    return force, moment, False


def request_key(value) -> tuple:
    """A hashable key made of a request's values (a :class:`PlanningProblem` and everything in it: arrays by
    dtype, shape and bytes, dataclasses field by field); ``TypeError`` for a part it cannot key."""
    if isinstance(value, np.ndarray):
        return ("array", value.dtype.str, value.shape, value.tobytes())
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return (type(value).__qualname__,) + tuple(request_key(getattr(value, f.name))
                                                   for f in dataclasses.fields(value))
    if isinstance(value, (tuple, list)):
        return (type(value).__name__,) + tuple(request_key(v) for v in value)
    if isinstance(value, (set, frozenset)):
        return (type(value).__name__,) + tuple(sorted(request_key(v) for v in value))
    if value is None or isinstance(value, (bool, int, float, str, np.generic)):
        return (type(value).__name__, value)
    raise TypeError(f"no value key for {type(value).__name__}")


def plan_with_baseline(problem: PlanningProblem, method: str = DEFAULT_METHOD, cost: str = REQUEST_DEFAULTS.cost,
                       base_body: BaseBody | None = None) -> PlanResult:
    """The plan, and the ``fixed`` cycloid plan of its duration judged by the same weights (the baseline);
    with ``base_body``, what each would do to a free-floating base."""
    started = time.perf_counter()
    main = plan(problem, method, cost)
    planning_time = time.perf_counter() - started
    if method == "fixed" and problem.settings.timing == "cycloid":
        baseline, error = main, ""
    else:
        progress.report(method="fixed", stage="baseline")
        try:
            baseline, error = plan(cycloid_problem(problem, main.time[-1]), "fixed", cost, weights=main.weights), ""
        except PlanningError as exc:
            baseline, error = None, str(exc)
    if base_body is None:
        return PlanResult(main, baseline, error, planning_time)
    return PlanResult(main, baseline, error, planning_time, free_floating.predict(main, base_body),
                      None if baseline is None else free_floating.predict(baseline, base_body))
