"""One entry point for every method: :func:`plan` and :func:`plan_cases`."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .methods.at_rest import plan_at_rest
from .methods.baselines import plan_fixed, plan_pinv
from .cost import COST_CASES, MOMENT, CostWeights, case_weights
from .errors import GoalUnreachable, InvalidRequest, JointLimitViolation
from .methods.integral.planner import plan_global
from .model.workspace import reach_bound
from .plan import Plan, combined_from
from .problem import PlanningProblem
from .resolution import check_resolved
from .methods.stepwise import plan_stepwise
from .timing.planning import check_base_wrench, check_timing, needs_timing, plan_timed

METHODS = ("global", "local", "report", "fixed", "pinv")
"""Planning methods; see the README for what each does."""

COST_FREE_METHODS = ("fixed", "pinv")
"""Methods whose motion does not depend on the cost: planned once, judged by each case."""

COST_FREE_TIMINGS = ("cycloid", "time_optimal")
"""Timings that do not depend on the cost either (``optimal`` and ``min_peak`` follow it)."""

DEFAULT_METHOD = "global"


def validate(problem: PlanningProblem) -> None:
    """Check a problem before any method runs, in the service's error precedence.

    A request fails on the first of these that it fails; each later one may
    assume the earlier ones passed:

    1. ``InvalidRequest``: a malformed field (shape, NaN, inf, a time ≤ 0, an
       unknown method or cost) — :class:`PlanningProblem` construction, and
       :func:`plan` for the names;
    2. ``InvalidStartState``: the start outside the joint limits —
       :class:`PlanningProblem` construction;
    3. ``GoalUnreachable``: the goal outside the chain's outer reach
       (:func:`.model.workspace.reach_bound`) — here;
    4. ``InfeasibleTiming``: no timing law meets T and the acceleration bound
       — here for the cycloid (``problem.path()`` builds it); an optimised
       law (``timing`` other than ``cycloid``) checks its own feasibility
       first thing when it is solved (:mod:`.timing.laws`);
    5. ``SingularPath``, and ``GoalUnreachable`` for IK failing along the
       line (it leaves the workspace between its ends) — while a method runs;
       ``SingularPath`` also for a plan its output grid does not resolve
       (:func:`.resolution.check_resolved`);
    6. ``JointLimitViolation`` — the method, then :func:`check_limits`.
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


def _run(problem: PlanningProblem, method: str, cost: str, weights: CostWeights, combined: CostWeights | None) -> Plan:
    if problem.is_zero_motion:
        return plan_at_rest(problem, method, cost, weights, combined)
    if method in METHODS and method != "fixed" and not problem.split().redundant:
        return _unique(problem, method, cost, weights, combined)
    if method in METHODS and needs_timing(problem):
        return plan_timed(problem, method, cost, weights, combined)
    if method == "global":
        return plan_global(problem, weights, cost, combined)
    if method in ("report", "local"):
        return plan_stepwise(problem, weights, cost, method, combined)
    if method == "fixed":
        return plan_fixed(problem, weights, cost, combined)
    if method == "pinv":
        return plan_pinv(problem, weights, cost, combined)
    raise InvalidRequest(f"unknown method {method!r}; known methods: {', '.join(METHODS)}")


def _unique(problem: PlanningProblem, method: str, cost: str, weights: CostWeights,
            combined: CostWeights | None) -> Plan:
    """No redundant joint is left (a pose task on six joints): the motion along the path is unique, every
    method's plan is the ``fixed`` one."""
    if needs_timing(problem):
        check_timing(method, problem.settings.timing)
    plan = _run(problem, "fixed", cost, weights, combined)
    note = (f"no redundant joint is left for the {problem.task} task on {problem.chain.dof} joints: the motion is "
            f"unique and method {method!r} returns it")
    return replace(plan, method=method, notes=plan.notes + (note,))


def cost_free(problem: PlanningProblem, method: str) -> bool:
    """Whether the method's motion under the problem's timing ignores the cost case."""
    unique = not problem.split().redundant
    return (method in COST_FREE_METHODS or unique) and problem.settings.timing in COST_FREE_TIMINGS


UNITS = {"position": ("rad", "m"), "velocity": ("rad/s", "m/s"), "acceleration": ("rad/s^2", "m/s^2"),
         "effort": ("N m", "N")}
"""Units of each limited quantity: (revolute joint, prismatic joint)."""


def check_limits(plan: Plan) -> Plan:
    """Raise :class:`JointLimitViolation` if any sample leaves a position, velocity, acceleration or effort limit.

    Both bounds of each: [lower, upper] for positions, ±limit for the rest.
    Efforts are the plan's own (RNEA of its samples, base held fixed). The
    message names the method, joint, quantity, value, limit and time of the
    first sample out of bounds (quantities in that order).
    """
    chain = plan.problem.chain
    names = chain.joint_names
    for label, values, low, high in (
        ("position", plan.positions, chain.lower_limits, chain.upper_limits),
        ("velocity", plan.velocities, -chain.velocity_limits, chain.velocity_limits),
        ("acceleration", plan.accelerations, -chain.acceleration_limits, chain.acceleration_limits),
        ("effort", plan.joint_efforts, -chain.effort_limits, chain.effort_limits),
    ):
        bad = (values < low) | (values > high)
        if bad.any():
            k, j = divmod(int(bad.argmax()), values.shape[1])
            unit = UNITS[label][0 if chain.is_revolute[j] else 1]
            raise JointLimitViolation(
                f"method {plan.method!r} takes {names[j]} to {label} {values[k, j]:.6g} {unit} at t = "
                f"{plan.time[k]:.4g} s, outside [{low[j]:.6g}, {high[j]:.6g}]"
            )
    return plan


def limit_usage(plan: Plan) -> dict[str, tuple[float, str] | None]:
    """How close the plan comes to each kind of limit: quantity → (largest fraction used, joint), None if no limit.

    Velocity, acceleration, effort: peak |value| / limit; position: peak
    distance from the middle of the range / half the range (1 = on a bound).
    """
    chain = plan.problem.chain
    middle, half = (chain.upper_limits + chain.lower_limits) / 2, (chain.upper_limits - chain.lower_limits) / 2
    with np.errstate(invalid="ignore"):  # unbounded joints: inf - inf
        spans = {
            "position": (np.abs(plan.positions - middle), half),
            "velocity": (np.abs(plan.velocities), chain.velocity_limits),
            "acceleration": (np.abs(plan.accelerations), chain.acceleration_limits),
            "effort": (np.abs(plan.joint_efforts), chain.effort_limits),
        }
    out = {}
    for label, (values, limit) in spans.items():
        limited = np.isfinite(limit)
        if not limited.any():
            out[label] = None
            continue
        fraction = np.where(limited, np.max(values, axis=0) / np.where(limited, limit, 1.0), -np.inf)
        j = int(np.argmax(fraction))
        out[label] = (float(fraction[j]), chain.joint_names[j])
    return out


def plan(problem: PlanningProblem, method: str = DEFAULT_METHOD, cost: str = "combined",
         weights: CostWeights | None = None) -> Plan:
    """Plan one motion.

    ``cost`` is ``force``, ``moment`` or ``combined`` (eqs. 33–39). For
    ``combined`` without explicit ``weights`` the force and moment plans of the
    same method are made first to fix w₁, w₂ (eq. 39). Explicit ``weights``
    override the case's own.
    """
    if method not in METHODS:
        raise InvalidRequest(f"unknown method {method!r}; known methods: {', '.join(METHODS)}")
    if cost not in COST_CASES:
        raise InvalidRequest(f"unknown cost {cost!r}; known costs: {', '.join(COST_CASES)}")
    validate(problem)
    if weights is None and cost == "combined":
        return plan_cases(problem, method, ("combined",))["combined"]
    if weights is None:
        weights = case_weights(cost)
    return check_limits(check_resolved(check_base_wrench(_run(problem, method, cost, weights, None))))


def plan_cases(problem: PlanningProblem, method: str = DEFAULT_METHOD, cases=COST_CASES) -> dict[str, Plan]:
    """Plans for several cost cases of one method, each summary carrying ∫B dt of all three cases."""
    if method not in METHODS:
        raise InvalidRequest(f"unknown method {method!r}; known methods: {', '.join(METHODS)}")
    for case in cases:
        if case not in COST_CASES:
            raise InvalidRequest(f"unknown cost {case!r}; known costs: {', '.join(COST_CASES)}")
    force = plan(problem, method, "force")
    moment = force.with_cost("moment", MOMENT) if cost_free(problem, method) else plan(problem, method, "moment")
    combined = combined_from(force, moment)
    out = {"force": force.with_combined_integral(combined), "moment": moment.with_combined_integral(combined)}
    if "combined" in cases:
        if cost_free(problem, method):
            out["combined"] = out["force"].with_cost("combined", combined)
        else:
            plan_c = check_limits(check_resolved(check_base_wrench(_run(problem, method, "combined", combined,
                                                                        combined))))
            spent = plan_c.summary.planning_time + force.summary.planning_time + moment.summary.planning_time
            out["combined"] = replace(plan_c, summary=replace(plan_c.summary, planning_time=spent))
    return {case: out[case] for case in cases}
