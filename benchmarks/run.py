"""Benchmark the planner on the report's example and print one table (``make bench``).

Rows, all measured in one run on this machine:

* ``floor``: FK + IK + RNEA once at every output sample along a given
  trajectory (the global plan's q_r(t)), batched: nothing can plan faster
  than it can check a plan;
* every method and cost case, at optimisation steps Δt = 0.1, 0.01, 0.001 s
  for the per-step methods (``report`` at 0.001 s is left out unless
  ``--full``: Hooke–Jeeves needs minutes there);
* the ratio of each to the floor, the base-wrench evaluations (one per
  state), and the cost ∫B dt reached.

Times are the best of ``--repeat`` runs and their range (wall clock, ``time.perf_counter``).
"""

from __future__ import annotations

import argparse
import time

from cases import machine  # this folder is on the path when a benchmark runs

from base_reaction_planner.core import planner
from base_reaction_planner.core.model.newton_euler import inverse_dynamics
from base_reaction_planner.core.model.reference_arm import (
    DURATION,
    GOAL_POINT,
    MAX_ACCELERATION,
    START_POSITIONS,
    nasa_4dof,
)
from base_reaction_planner.core.plan import combined_from
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import PlannerSettings

STEPS = (0.1, 0.01, 0.001)


def problem_for(time_step: float, **settings) -> PlanningProblem:
    return PlanningProblem(nasa_4dof(), START_POSITIONS, GOAL_POINT, DURATION, MAX_ACCELERATION,
                           settings=PlannerSettings(time_step=time_step, **settings))


def best_time(func, repeat: int):
    """(the best wall time [s], the last result, every run's time [s]) of ``repeat`` calls."""
    runs, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = func()
        runs.append(time.perf_counter() - start)
    return min(runs), result, runs


def spread_ms(runs) -> str:
    """'min–max' of run times in ms."""
    low, high = min(runs) * 1e3, max(runs) * 1e3
    return f"{low:.2f}" if len(runs) == 1 else f"{low:.2f}–{high:.2f}"


def floor(repeat: int) -> tuple[float, int]:
    """FK + IK + RNEA at every output sample of the global force plan."""
    problem = problem_for(0.1)
    reference = planner.plan(problem, "global", "force")
    resolver = problem.resolver()
    red, non = list(resolver.split.redundant), list(resolver.split.nonredundant)
    t = reference.time
    r, v, a = problem.path().evaluate(t)
    qr, qdr, qddr = reference.positions[:, red], reference.velocities[:, red], reference.accelerations[:, red]
    guess = reference.positions[:, non] + 1e-6

    def check():
        q = resolver.solve_positions(t, r, qr, guess)
        qd = resolver.velocities(q, v, qdr)
        qdd = resolver.accelerations(q, qd, a, qddr)
        return inverse_dynamics(problem.chain, q, qd, qdd)

    seconds, _, _ = best_time(check, max(repeat, 5))
    return seconds, t.size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per row; the best is reported")
    parser.add_argument("--full", action="store_true", help="include report at dt = 0.001 s (slow)")
    args = parser.parse_args()
    floor_s, samples = floor(args.repeat)
    print(f"machine: {machine()}")
    print(f"report's example, {samples} output samples (0.01 s), times are the best of {args.repeat}\n")
    header = (f"{'method':<8} {'cost':<9} {'dt [s]':>7} {'time [ms]':>10} {'range [ms]':>17} {'x floor':>8} "
              f"{'evals':>8} {'evals/step':>10} {'J = int B dt':>14}")
    print(header)
    print("-" * len(header))
    print(f"{'floor':<8} {'-':<9} {'-':>7} {floor_s * 1e3:10.2f} {'-':>17} {1.0:8.1f} {samples:8d} {'-':>10} {'-':>14}")
    rows = [("global", None), ("fixed", None), ("pinv", None)]
    rows += [("local", dt) for dt in STEPS] + [("local/hj", dt) for dt in STEPS[:2]]
    rows += [("report", dt) for dt in (STEPS if args.full else STEPS[:2])]
    for label, dt in rows:
        method = label.split("/")[0]
        extra = {"step_solver": "hooke_jeeves"} if label.endswith("/hj") else {}
        problem = problem_for(dt or 0.1, **extra)
        force = planner.plan(problem, method, "force")
        moment = planner.plan(problem, method, "moment")
        weights = combined_from(force, moment)
        for cost in ("force", "moment", "combined"):
            w = weights if cost == "combined" else None
            seconds, plan, runs = best_time(lambda: planner.plan(problem, method, cost, weights=w),
                                      1 if method == "report" else args.repeat)
            evals = plan.summary.evaluations
            steps = len(plan.steps.time) if plan.steps is not None and len(plan.steps.time) else 0
            per_step = f"{evals / steps:.1f}" if steps else "-"
            dt_text = f"{dt:g}" if dt else "-"
            print(f"{label:<8} {cost:<9} {dt_text:>7} {seconds * 1e3:10.2f} {spread_ms(runs):>17} {seconds / floor_s:8.1f} {evals:8d} "
                  f"{per_step:>10} {plan.summary.cost_integral:14.6g}")
    print("\ncombined: weights from the same method's force and moment plans (eq. 39), not timed;"
          " time excludes them.")


if __name__ == "__main__":
    main()
