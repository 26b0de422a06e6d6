"""Benchmark the optimised speed laws on the report's example (``make bench``), against the speed targets of docs/timing.md.

Rows: ``fixed`` with ``optimal`` (force, moment), ``min_peak`` (force,
moment), ``time_optimal`` (|F0| <= 10 N), and ``global`` with ``optimal``
(force). Each is a whole ``planner.plan`` call (path coefficients, timing
solve, the plan on the 0.01 s output grid); the time is the best of
``--repeat`` runs (wall clock). The last columns are what the plan reached
(J on the output grid, the peak, or T) and the issue's target for it.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from base_reaction_planner.core import planner
from base_reaction_planner.core.model.reference_arm import (
    DURATION,
    GOAL_POINT,
    MAX_ACCELERATION,
    START_POSITIONS,
    nasa_4dof,
)
from base_reaction_planner.core.problem import PlanningProblem

# (label, method, cost, settings, what is reported, its target, time target [s])
from base_reaction_planner.core.settings import PlannerSettings

ROWS = (
    ("fixed/optimal", "fixed", "force", dict(timing="optimal"), "J", 131.5, 0.2),
    ("fixed/optimal", "fixed", "moment", dict(timing="optimal"), "J", 185.0, 0.2),
    ("fixed/optimal zero-end", "fixed", "force", dict(timing="optimal", timing_zero_end_acceleration=True), "J",
     133.5, 0.2),
    ("fixed/min_peak", "fixed", "force", dict(timing="min_peak"), "peak", 8.96, 0.2),
    ("fixed/min_peak", "fixed", "moment", dict(timing="min_peak"), "peak", 10.62, 0.2),
    ("fixed/time_optimal F<=10", "fixed", "force", dict(timing="time_optimal", max_base_force=10.0), "T", None, 0.2),
    ("global/optimal", "global", "force", dict(timing="optimal"), "J", 130.0, 1.0),
)


def problem_for(**settings) -> PlanningProblem:
    return PlanningProblem(nasa_4dof(), START_POSITIONS, GOAL_POINT, DURATION, MAX_ACCELERATION,
                           settings=PlannerSettings(**settings))


def reached(plan, what: str) -> float:
    if what == "J":
        return plan.summary.cost_integral
    if what == "T":
        return float(plan.time[-1])
    wrench = plan.base_force if plan.cost == "force" else plan.base_moment
    return float(np.max(np.linalg.norm(wrench, axis=1)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per row; the best is reported")
    args = parser.parse_args()
    print(f"report's example, T = {DURATION:g} s, |s''| <= {MAX_ACCELERATION:g} m/s^2; times: best of {args.repeat}\n")
    header = (f"{'timing':<25} {'cost':<7} {'time [ms]':>10} {'target [ms]':>12} {'':>5}  "
              f"{'reached':>18} {'target':>10}")
    print(header)
    print("-" * len(header))
    for label, method, cost, settings, what, target, time_target in ROWS:
        problem = problem_for(**settings)
        best, plan = np.inf, None
        for _ in range(args.repeat):
            started = time.perf_counter()
            plan = planner.plan(problem, method, cost)
            best = min(best, time.perf_counter() - started)
        value = reached(plan, what)
        ok = "met" if best <= time_target else "MISS"
        goal = f"<= {target:g}" if target is not None else "-"
        print(f"{label:<25} {cost:<7} {best * 1e3:10.1f} {time_target * 1e3:12.0f} {ok:>5}  "
              f"{what + ' = ' + format(value, '.6g'):>18} {goal:>10}")


if __name__ == "__main__":
    main()
