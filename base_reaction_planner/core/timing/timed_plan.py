"""Plans under an optimised speed law (``settings.timing``).

Which method takes which timing:

* ``cycloid``: every method (the report's law, eqs. 3–8);
* ``optimal``: ``fixed`` (the convex timing problem along the path with q_r
  held) and ``global`` (alternation, below);
* ``min_peak``, ``time_optimal``: ``fixed``; their guarantees (the lowest
  peak, the limits at every instant) hold for the joint path they were solved
  on, and the other methods would change that path afterwards.

``global`` + ``optimal`` alternates the two convex-or-smooth halves of the
joint problem: the timing with q_r held, ``global`` under that law, the
timing along the joint path ``global`` found (q_r(s) fitted in s), ``global``
under the new law. Each step cannot raise J (up to the fit of q_r(s)); one
extra round gets within 1e-3 of the joint optimum on the report's example
(docs/timing.md), so it stops there.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from base_reaction_planner.core.cost import Objective, refuse_momentum
from base_reaction_planner.core.errors import InfeasibleTiming, InvalidRequest
from base_reaction_planner.core.methods.fixed import plan_fixed
from base_reaction_planner.core.methods.integral.refinement import plan_global
from base_reaction_planner.core.plan import JointMotion, Plan, assemble
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.coefficients import (
    HeldRedundant,
    RedundantPath,
    SplineRedundant,
)
from base_reaction_planner.core.timing.law import TIMING_LAWS
from base_reaction_planner.core.timing.optimised_laws import (
    OPTIMAL_SEGMENTS,
    TimingSolution,
    TimingSolverError,
    shortest_law,
    solve_min_peak,
    solve_optimal,
)

TIMING_METHODS = {"optimal": ("fixed", "global"), "min_peak": ("fixed",), "time_optimal": ("fixed",)}
"""Methods each optimised timing applies to (``cycloid``: all)."""

ALTERNATION_ROUNDS = 1
"""``global`` + ``optimal``: timing/redundancy rounds after the first (timing with q_r held, then global)."""

def check_timing(method: str, timing: str) -> None:
    """:class:`InvalidRequest` unless ``method`` can plan under ``timing``."""
    if timing not in TIMING_LAWS:
        raise InvalidRequest(f"unknown timing {timing!r}; known timings: {', '.join(TIMING_LAWS)}")
    allowed = TIMING_METHODS.get(timing)
    if allowed is not None and method not in allowed:
        why = ("the per-step methods and pinv keep the cycloid" if timing == "optimal" else
               "its guarantee holds for the joint path it is solved on, with the redundant joints held")
        raise InvalidRequest(f"timing {timing!r} plans with method {' or '.join(repr(m) for m in allowed)}, "
                             f"not {method!r} ({why}); use timing 'cycloid' with {method!r}")


def needs_timing(problem: PlanningProblem) -> bool:
    """True when the problem asks for an optimised law and carries none yet."""
    return problem.timing_law is None and problem.settings.timing != "cycloid"


def cycloid_problem(problem: PlanningProblem, duration: float | None = None, limits: bool = False) -> PlanningProblem:
    """The same request with the report's cycloid; without the base-wrench limits unless ``limits``.

    Without limits and with the plan's duration it is the ``baseline_*`` problem.
    """
    settings = replace(problem.settings, timing="cycloid")
    if not limits:
        settings = replace(settings, max_base_force=0.0, max_base_moment=0.0, max_base_angular_momentum=0.0)
    return replace(problem, settings=settings, timing_law=None,
                   duration=problem.duration if duration is None else float(duration))


def sample_law(problem: PlanningProblem, solution: TimingSolution, method: str, objective: Objective,
               started: float, redundant: RedundantPath | None = None, notes: tuple[str, ...] = ()) -> Plan:
    """The plan along the solution's joint path under its law, on the output grid.

    ``problem`` already carries the law (``timing_law``, ``duration``). IK is
    exact at every sample (Newton from the timing grid's configurations),
    q̇ and q̈ are eqs. (19)–(20) with q̇_r = q_r′ṡ, q̈_r = q_r′s̈ + q_r″ṡ².
    """
    resolver = problem.resolver()
    red, non = list(resolver.split.redundant), list(resolver.split.nonredundant)
    if redundant is None:
        redundant = HeldRedundant(problem.start_positions[red])
    t = problem.sample_times()
    r, v, vdot = problem.path().evaluate(t)
    s, sd, sdd = (np.atleast_1d(x) for x in solution.law.evaluate(t))
    qr, dqr, ddqr = redundant.evaluate(s)
    coef = solution.coefficients
    guess = np.column_stack([np.interp(s, coef.s, coef.q[:, j]) for j in non])
    q = resolver.solve_positions(t, r, qr, guess)
    qd = resolver.velocities(q, v, dqr * sd[:, None])
    qdd = resolver.accelerations(q, qd, vdot, dqr * sdd[:, None] + ddqr * (sd * sd)[:, None])
    evaluations = 3 * coef.s.size
    return assemble(problem, method, objective, JointMotion(t, q, qd, qdd), started, evaluations=evaluations,
                    notes=notes + (solution.note(),))


def _with_law(problem: PlanningProblem, solution: TimingSolution) -> PlanningProblem:
    return replace(problem, duration=solution.law.duration, timing_law=solution.law)


def plan_timed(problem: PlanningProblem, method: str, objective: Objective) -> Plan:
    """Plan ``method`` under the problem's optimised timing (``settings.timing`` ≠ cycloid)."""
    timing = problem.settings.timing
    check_timing(method, timing)
    started = time.perf_counter()
    if problem.path_parameter().length == 0.0:
        plan = plan_fixed(cycloid_problem(problem, limits=True), objective)
        return replace(plan, notes=plan.notes + (f"timing {timing}: a motion of zero length stays put",))
    if timing in ("optimal", "min_peak"):
        refuse_momentum(objective.weights, f"timing {timing!r}",
                        "∫|L|² dt = ∫|l(s)|² √β ds is concave in the speed-law program's variable β = ṡ², so "
                        "its convex program cannot minimise it (the max_base_angular_momentum limit it does keep)")
    if timing == "optimal" and method == "global":
        return _global_optimal(problem, objective, started)
    try:
        if timing == "optimal":
            solution = solve_optimal(problem, objective.weights)
        elif timing == "min_peak":
            solution = solve_min_peak(problem, objective.weights)
        else:
            solution = shortest_law(problem)
    except TimingSolverError as exc:
        if timing == "time_optimal":
            raise
        plan = plan_fixed(cycloid_problem(problem, limits=True), objective)
        return replace(plan, notes=plan.notes + (f"{exc}; planned with the cycloid instead",))
    return sample_law(_with_law(problem, solution), solution, method, objective, started)


def _global_optimal(problem: PlanningProblem, objective: Objective, started: float) -> Plan:
    """Alternate the timing (q_r(s) held) and ``global`` (timing held); keep the best plan."""
    weights = objective.weights
    distance = problem.path_parameter().length
    red = list(problem.split().redundant)
    try:  # the first law only seeds global's path: a coarser grid does (J is second order in it)
        solution = solve_optimal(problem, weights, segments=OPTIMAL_SEGMENTS // 2)
    except TimingSolverError as exc:
        plan = plan_global(cycloid_problem(problem, limits=True), objective)
        return replace(plan, notes=plan.notes + (f"{exc}; planned with the cycloid instead",))
    best = plan_global(_with_law(problem, solution), objective)
    rounds = [f"q_r held: timing J = {solution.value:.8g}, global J = {best.summary.cost_integral:.8g}"]
    law = solution.law
    for k in range(ALTERNATION_ROUNDS):
        samples = law.evaluate(best.time)[0]
        path = SplineRedundant.fit(samples, best.positions[:, red], distance)
        try:
            solution = solve_optimal(problem, weights, path)
        except (TimingSolverError, InfeasibleTiming) as exc:
            rounds.append(f"round {k + 1}: timing on global's path failed ({exc})")
            break
        candidate = plan_global(_with_law(problem, solution), objective)
        rounds.append(f"round {k + 1}: timing J = {solution.value:.8g}, global J = "
                      f"{candidate.summary.cost_integral:.8g}")
        if candidate.summary.cost_integral >= best.summary.cost_integral:
            break
        best, law = candidate, solution.law
    summary = replace(best.summary, planning_time=time.perf_counter() - started)
    note = "timing optimal, alternating with global: " + "; ".join(rounds)
    return replace(best, summary=summary, notes=best.notes + (note,))
