"""The speed-law table, the convergence study and the speed-law figure, measured on the report's example.

    .venv/bin/python tools/timing_laws.py --out out/timing

prints the markdown tables the README and docs/timing.md quote and writes
``timing_laws_force.png`` and ``timing_laws_moment.png``: the cycloid, the
optimal, the min-peak and the time-optimal law (|F0| <= 10 N) of ``fixed``
on shared axes. J and peaks are on the 0.01 s output grid (RNEA of the
plan's samples), as every figure of this project.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from base_reaction_planner.cli.figures import timing_figure
from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import FORCE, MOMENT
from base_reaction_planner.core.model.reference_arm import (
    DURATION,
    GOAL_POINT,
    MAX_ACCELERATION,
    START_POSITIONS,
    nasa_4dof,
)
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import PlannerSettings
from base_reaction_planner.core.timing import optimised_laws as laws


def problem_for(**settings) -> PlanningProblem:
    return PlanningProblem(nasa_4dof(), START_POSITIONS, GOAL_POINT, DURATION, MAX_ACCELERATION,
                           settings=PlannerSettings(**settings))


def peak(plan, cost: str) -> float:
    return float(np.max(np.linalg.norm(plan.base_force if cost == "force" else plan.base_moment, axis=1)))


def table() -> None:
    rows = [
        ("cycloid, q1 held (`fixed`)", "fixed", {}),
        ("cycloid, q1 optimised (`global`)", "global", {}),
        ("`optimal`, q1 held (`fixed`)", "fixed", dict(timing="optimal")),
        ("`optimal` and q1 together (`global`)", "global", dict(timing="optimal")),
        ("`optimal` + zero end accelerations, q1 held", "fixed", dict(timing="optimal",
                                                                     timing_zero_end_acceleration=True)),
        ("`optimal` + zero end accelerations, q1 optimised", "global",
         dict(timing="optimal", timing_zero_end_acceleration=True, global_zero_end_acceleration=True)),
        ("`min_peak`, q1 held", "fixed", dict(timing="min_peak")),
    ]
    for cost in ("force", "moment"):
        unit = "N² s" if cost == "force" else "N² m² s"
        sym = "F₀" if cost == "force" else "N₀"
        print(f"\n| plan ({cost} case) | ∫\\|{sym}\\|² dt [{unit}] | peak \\|{sym}\\| | T [s] | J on a 1 ms grid |")
        print("|---|---|---|---|---|")
        base = None
        for label, method, settings in rows:
            plan = planner.plan(problem_for(**settings), method, cost)
            j, p = plan.summary.cost_integral, peak(plan, cost)
            base = base or (j, p)
            gain = f" ({100 * (j / base[0] - 1):+.0f} %)" if settings else ""
            pgain = f" ({100 * (p / base[1] - 1):+.0f} %)" if settings else ""
            fine = ""
            if settings.get("timing_zero_end_acceleration"):  # the end ramps are shorter than the output step
                finer = dataclasses.replace(plan.problem.settings, sample_period=0.001, timing="cycloid")
                fine = f"{planner.plan(dataclasses.replace(plan.problem, settings=finer), method, cost).summary.cost_integral:.2f}"
            print(f"| {label} | {j:.2f}{gain} | {p:.2f}{pgain} | {plan.time[-1]:g} | {fine} |")
    for limit in (("max_base_force", 10.0), ("max_base_moment", 12.0)):
        plan = planner.plan(problem_for(timing="time_optimal", **dict([limit])), "fixed", "force")
        print(f"\n`time_optimal`, {limit[0]} = {limit[1]:g}: T = {plan.time[-1]:.6g} s, peak |F0| = "
              f"{peak(plan, 'force'):.6g} N, peak |N0| = {peak(plan, 'moment'):.6g} N m")
    free = planner.plan(problem_for(timing="time_optimal"), "fixed", "force")
    print(f"`time_optimal` without base limits: T = {free.time[-1]:.6g} s (bang-bang at |s''| = "
          f"{MAX_ACCELERATION:g}: 2 sqrt(D/A) = {2 * np.sqrt(free.problem.path().timing.distance / MAX_ACCELERATION):.6g} s)")


def convergence() -> None:
    print("\n| segments N | J optimal, force [N² s] | min_peak \\|F₀\\| [N] | T time_optimal, \\|F₀\\| ≤ 10 N [s] |"
          " Newton steps |")
    print("|---|---|---|---|---|")
    values = []
    for n in (100, 200, 400, 800, 1600, 3200):
        j = laws.solve_optimal(problem_for(), FORCE, segments=n)
        p = laws.solve_min_peak(problem_for(), FORCE, segments=n)
        t = laws.solve_time_optimal(problem_for(max_base_force=10.0), segments=n)
        values.append((n, j.value, p.value, t.value))
        print(f"| {n} | {j.value:.6f} | {p.value:.6f} | {t.value:.7f} | {j.newton_steps}, {p.newton_steps}, "
              f"{t.newton_steps} |")
    (_, j1, p1, t1), (_, j2, p2, t2) = values[-2:]
    print(f"| Richardson (first order for peak and T, second for J) | {j2 + (j2 - j1) / 3:.6f} | "
          f"{2 * p2 - p1:.6f} | {2 * t2 - t1:.7f} | |")
    moment = [laws.solve_min_peak(problem_for(), MOMENT, segments=n).value for n in (1600, 3200)]
    print(f"min_peak |N0| at N = 1600, 3200: {moment[0]:.6f}, {moment[1]:.6f}; Richardson {2 * moment[1] - moment[0]:.6f}")


def figures(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for cost in ("force", "moment"):
        limit = {"max_base_force": 10.0} if cost == "force" else {"max_base_moment": 12.0}
        plans = {"cycloid": planner.plan(problem_for(), "fixed", cost)}
        for timing in ("optimal", "min_peak"):
            plans[timing] = planner.plan(problem_for(timing=timing), "fixed", cost)
        plans["time_optimal"] = planner.plan(problem_for(timing="time_optimal", **limit), "fixed", cost)
        path = out / f"timing_laws_{cost}.png"
        timing_figure(plans, cost).savefig(path, dpi=120)
        print(f"wrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/timing"))
    parser.add_argument("--no-convergence", action="store_true", help="skip the mesh-refinement study (slow)")
    args = parser.parse_args()
    table()
    if not args.no_convergence:
        convergence()
    figures(args.out)


if __name__ == "__main__":
    main()
