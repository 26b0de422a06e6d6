"""Benchmark the shipped 7-joint space arm, with its limits (``make bench``): the global planner's targets.

Rows, all measured in one run on this machine (times: best of ``--repeat``):

* ``fixed``, ``pinv``, ``local`` and ``global`` (best of ``--repeat`` and the range) for the force and moment
  cases, and
  ``combined`` with the weights of the global force and moment plans;
  ``global combined`` also timed with the plans its weights need;
* per global row: J = ∫B dt, whether J converged between refinement levels
  (to ``global_tolerance``), the spline intervals, the limits active at the
  optimum; every plan has passed the planner's own limit check;
* ``starts``: the global force and moment optima from ``--starts`` seeded
  random first guesses each (the held motion not among them), beside the
  default's J: is the default the best optimum these find?

The problem is ``make run PARAMS=config/space_arm_7dof.yaml
URDF=config/space_arm_7dof.urdf``'s default request (position task).
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

import numpy as np

from base_reaction_planner import parameters
from base_reaction_planner.core import checks, planner
from base_reaction_planner.core.cost import Objective, case_weights
from base_reaction_planner.core.methods.integral.refinement import plan_global
from base_reaction_planner.core.plan import combined_from
from base_reaction_planner.core.problem import PlanningProblem

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cases import machine  # noqa: E402
from run import best_time  # noqa: E402


def spread(runs) -> str:
    """'min–max' of run times [s]."""
    return f"{min(runs):.3f}" if len(runs) == 1 else f"{min(runs):.3f}–{max(runs):.3f}"

CONFIG = Path(__file__).resolve().parents[1] / "config"


def arm_problem() -> PlanningProblem:
    """The shipped arm's default request, as the node builds it from its two files."""
    urdf = (CONFIG / "space_arm_7dof.urdf").read_text(encoding="utf-8")
    params = parameters.read_params_file(CONFIG / "space_arm_7dof.yaml", overrides={"robot_description": urdf})
    return PlanningProblem(parameters.build_chain(params), params["start_positions"], params["goal"],
                           params["duration"], params["max_acceleration"],
                           tuple(params["robot.redundant_joints"]), parameters.build_settings(params))


def refinement(plan) -> tuple[str, str, str]:
    """(converged, intervals, active limits) from a global plan's notes."""
    notes = " | ".join(plan.notes)
    converged = "no" if "not converged" in notes or "found no motion" in notes else "yes"
    levels = re.findall(r"(\d+) intervals: J", notes)
    intervals = levels[-1] if levels else "-"
    active = next((n[len("active limits: "):] for n in plan.notes if n.startswith("active limits: ")), "none")
    return converged, intervals, active


def random_starts(problem: PlanningProblem, count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """(t, q) guesses: q_r = q_r0 + Σ_k a_k (1 − cos 2πkt/T)/2, k = 1, 2, a_k ~ U(−0.5, 0.5) rad, at rest at both
    ends; q_n is not used (IK completes it)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, problem.duration, 101)
    red = list(problem.split().redundant)
    out = []
    for _ in range(count):
        q = np.tile(problem.start_positions, (t.size, 1))
        for k in (1, 2):
            amplitude = rng.uniform(-0.5, 0.5, len(red))
            q[:, red] += 0.5 * (1.0 - np.cos(2.0 * np.pi * k * t / problem.duration))[:, None] * amplitude
        out.append((t, q))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per row; the best is reported")
    parser.add_argument("--starts", type=int, default=8, help="seeded random first guesses per cost case")
    args = parser.parse_args()
    problem = arm_problem()
    print(f"machine: {machine()}")
    print(f"7-joint space arm, {problem.distance:.3g} m in {problem.duration:g} s, redundant "
          f"{', '.join(problem.redundant_joints)}; times are the best of {args.repeat}\n")
    header = (f"{'method':<7} {'cost':<9} {'time [s]':>9} {'range [s]':>13} {'J = int B dt':>14} {'peak F [N]':>10} "
              f"{'peak N [Nm]':>11} {'conv.':>5} {'intervals':>9}  active limits")
    print(header)
    print("-" * len(header))
    plans = {}
    for method in ("global", "fixed", "pinv", "local"):  # global first: its force and moment plans fix the weights
        for cost in ("force", "moment", "combined"):
            weights = None
            if cost == "combined":
                weights = combined_from(plans[("global", "force")], plans[("global", "moment")])
            seconds, plan, runs = best_time(lambda: planner.plan(problem, method, cost, weights=weights),
                                            args.repeat)
            plans[(method, cost)] = plan
            converged, intervals, active = refinement(plan) if method == "global" else ("-", "-", "-")
            s = plan.summary
            print(f"{method:<7} {cost:<9} {seconds:9.3f} {spread(runs):>13} {s.cost_integral:14.8g} {s.peak_force:10.4g} "
                  f"{s.peak_moment:11.4g} {converged:>5} {intervals:>9}  {active}")
    def from_scratch():
        planner.forget_weight_plans()  # kept for a repeated request: time them too
        return planner.plan(problem, "global", "combined")

    seconds, _, runs = best_time(from_scratch, args.repeat)
    print(f"{'global':<7} {'combined':<9} {seconds:9.3f} {spread(runs):>13}  (with the force and moment plans its "
          "weights need)")
    seconds, _, runs = best_time(lambda: planner.plan(problem, "global", "combined"), args.repeat)
    print(f"{'global':<7} {'combined':<9} {seconds:9.3f} {spread(runs):>13}  (the same request again: those plans "
          "kept)")
    print("\ncombined: weights from the global force and moment plans (eq. 39), for every method.\n")

    if args.starts < 1:
        return
    print(f"multi-start: {args.starts} seeded random first guesses (seed 1), global, each refined to convergence")
    for cost in ("force", "moment"):
        default = plans[("global", cost)].summary.cost_integral
        values, worst = [], 0.0
        for k, start in enumerate(random_starts(problem, args.starts, seed=1)):
            began = time.perf_counter()
            plan = checks.check_limits(plan_global(problem, Objective(cost, case_weights(cost)), starts={f"random {k}": start},
                                                    held_start=False))
            worst = max(worst, time.perf_counter() - began)
            values.append(plan.summary.cost_integral)
        best = min(values)
        verdict = "the default is the best found" if default <= best * (1 + 1e-3) else "a better optimum exists"
        print(f"  {cost:<7} default J {default:.8g}; random starts: best {best:.8g}, worst {max(values):.8g}, "
              f"slowest {worst:.2f} s; default / best - 1 = {default / best - 1:+.2e}: {verdict}")


if __name__ == "__main__":
    main()
