"""The corpus sweep (``make corpus``): every method, cost and timing on every arm we did not write.

Arms: the URDFs of example-robot-data with the params files of test/data/corpus (UR10, Baxter's and Talos's
left arms, TIAGo's arm, SO-100; none has acceleration limits) and the 7-joint DH chain of the tests at 2 rad/s
on every joint; the position task on each, and the pose task on the 7-joint URDF arms. For each: ``fixed``,
``pinv``, ``local``, ``report`` and ``global`` under the cycloid, ``fixed`` and ``global`` under the
``optimal`` timing, each for the force, moment and combined costs (``plan_cases``).

Printed and written to ``--out`` (Markdown): per case J of every method under the ``global`` plan's own
weights (``combined``: eq. 39's weights of the global force and moment plans), global's peaks |F₀|, |N₀| and
max |q̈|, its active limits, whether it converged, retried with a jerk bound or fell back to another method,
its planning time; then every failure with its code and reason; the machine and how long the sweep took.
``--jsonl`` also writes one line per plan (raw figures). The tests plan a representative subset
(test/core/test_corpus.py); this script is the complete sweep, minutes to an hour on a loaded 2-core machine.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import re
import sys
import time
from pathlib import Path

import numpy as np

from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import WRENCH_COSTS as COST_CASES
from base_reaction_planner.core.errors import PlanningError
from base_reaction_planner.core.plan import combined_from, integrate

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "test"))
from cases import machine  # noqa: E402

from helpers import corpus  # noqa: E402

METHODS = ("fixed", "pinv", "local", "report", "global")
TIMED = {"cycloid": METHODS, "optimal": ("fixed", "global")}
BASELINES = ("fixed", "pinv", "local")


def cases(arms, timings):
    """(arm, task, timing) of the sweep."""
    for arm in arms:
        tasks = ("position", "pose") if arm in corpus.SEVEN_JOINT_ARMS else ("position",)
        for task in tasks:
            for timing in timings:
                yield arm, task, timing


def problem_of(arm: str, task: str, timing: str):
    return dataclasses.replace(corpus.problem(arm, timing=timing), task=task)


def run_method(problem, method: str) -> tuple[dict, dict]:
    """({cost: Plan}, {cost: error message}) of one method: force, moment, then combined with eq. (39)'s weights
    from those two (what plan_cases does, but each failure on its own)."""
    plans, errors = {}, {}
    for cost in ("force", "moment"):
        try:
            plans[cost] = planner.plan(problem, method, cost)
        except PlanningError as exc:
            errors[cost] = f"{exc.code}: {exc}"
    if len(plans) < 2:
        errors["combined"] = "needs the force and moment plans"
        return plans, errors
    try:
        plans["combined"] = planner.plan(problem, method, "combined",
                                         weights=combined_from(plans["force"], plans["moment"]))
    except PlanningError as exc:
        errors["combined"] = f"{exc.code}: {exc}"
    return plans, errors


def cost_under(plan, weights) -> float:
    return integrate(plan.time, weights.evaluate(plan.base_force, plan.base_moment))


def flags(plan) -> str:
    notes = " ".join(plan.notes)
    out = []
    if "not converged" in notes:
        out.append("n.c.")
    if "solved again with the jerk" in notes:
        out.append("jerk retry")
    found = re.search(r"this is the (\w+) method's plan", notes)
    if found:
        out.append(f"fallback: {found.group(1)}")
    if "holds the redundant joints still" in notes:
        out.append("held")
    return ", ".join(out)


def active(plan) -> str:
    found = re.search(r"active limits: ([^|]*?)(?:$| \| )", " | ".join(plan.notes))
    if not found:
        return ""
    items = [re.match(r"(\S+) (\w+(?: \|\w+\|)?)", item.strip()) for item in found.group(1).split(";")]
    return ", ".join(sorted({f"{m.group(1)} {m.group(2)}" for m in items if m}))


def record(arm, task, timing, method, cost, plan, error, seconds) -> dict:
    row = {"arm": arm, "task": task, "timing": timing, "method": method, "cost": cost}
    if plan is None:
        return row | {"ok": False, "error": error}
    qdd = np.abs(plan.accelerations)
    return row | {"ok": True, "J": plan.summary.cost_integral, "peak_force": plan.summary.peak_force,
                  "peak_moment": plan.summary.peak_moment, "max_qdd": float(qdd.max()),
                  "end_qdd": float(qdd[-1].max()), "steps": plan.summary.acceleration_step_count,
                  "points": int(plan.time.size), "planning_time": plan.summary.planning_time,
                  "method_time": seconds, "flags": flags(plan), "active": active(plan)}


def sweep(arms, timings, jsonl):
    rows, tables = [], []
    for arm, task, timing in cases(arms, timings):
        problem = problem_of(arm, task, timing)
        results = {}
        for method in TIMED[timing]:
            started = time.perf_counter()
            plans, errors = run_method(problem, method)
            seconds = time.perf_counter() - started
            results[method] = (plans, errors)
            for cost in COST_CASES:
                row = record(arm, task, timing, method, cost, plans.get(cost), errors.get(cost), seconds)
                rows.append(row)
                if jsonl:
                    jsonl.write(json.dumps(row) + "\n")
                    jsonl.flush()
            print(f"{arm} {task} {timing} {method}: {seconds:.1f} s"
                  + "".join(f"; {c} {e[:90]}" for c, e in errors.items()), flush=True)
        tables.append((arm, task, timing, results))
    return rows, tables


def markdown(tables, elapsed: float, arms) -> str:
    lines = ["# The corpus: every method on arms we did not write", "",
             "Generated by `make corpus` (`benchmarks/corpus.py`); do not edit by hand. Arms, starts and lines: "
             "`test/data/corpus/*.yaml` (URDFs of example-robot-data 6.0.0, zero gravity, T = 2 s, a 0.15 m line, "
             "max_acceleration 0.28 m/s²) and the 7-joint DH chain of the tests at 2 rad/s on every joint "
             "(`seven_dof`). No arm has acceleration limits.", "",
             f"Machine: {machine()}. The sweep ({', '.join(arms)}) took {elapsed / 60:.1f} min, one process, "
             "while other jobs shared the machine: times are indicative.", "",
             "J is ∫B dt of the row's cost under the **global plan's weights** (for `combined` the weights of eq. 39 "
             "from the global force and moment plans), so the methods of a row compare; `–` is a failure (listed "
             "below). Global's columns: peak |F₀| [N], peak |N₀| [N m], max |q̈| [rad/s²] (the default bounds "
             "limit the redundant joints: speed limit / (4 × 0.01 s)), the limits active at its optimum, "
             "n.c. (J not converged at `global_max_intervals`), a jerk retry or a fallback, and its planning time "
             "(for `combined`, with the force and moment plans it needs).", "",
             "| arm | task | timing | cost | fixed | pinv | local | global | global / best baseline | peak \\|F₀\\| "
             "| peak \\|N₀\\| | max \\|q̈\\| | active limits | notes | plan [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    failures = []
    for arm, task, timing, results in tables:
        glob_plans = results.get("global", ({}, {}))[0]
        for cost in COST_CASES:
            g = glob_plans.get(cost)
            weights = g.weights if g is not None else None
            cells = []
            best = np.inf
            for method in ("fixed", "pinv", "local", "global"):
                plans = results.get(method, ({}, {}))[0]
                plan = plans.get(cost)
                if method not in TIMED[timing]:
                    cells.append("n/a")
                elif plan is None or weights is None:
                    cells.append("–")
                else:
                    value = cost_under(plan, weights)
                    cells.append(f"{value:.5g}")
                    if method in BASELINES:
                        best = min(best, value)
            if g is None:
                extra = ["–"] * 7
            else:
                ratio = f"{g.summary.cost_integral / best:.3f}" if np.isfinite(best) and best > 0 else "–"
                extra = [ratio, f"{g.summary.peak_force:.4g}", f"{g.summary.peak_moment:.4g}",
                         f"{np.max(np.abs(g.accelerations)):.3g}", active(g) or "none", flags(g) or "",
                         f"{g.summary.planning_time:.1f}"]
            lines.append(f"| {arm} | {task} | {timing} | {cost} | " + " | ".join(cells + extra) + " |")
        for method, (_, errors) in results.items():
            for cost, error in errors.items():
                failures.append(f"- {arm}, {task}, {timing}, {method} {cost}: {error}")
    lines += ["", "## Failures", "", *(failures or ["None."]), ""]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", default=",".join((*corpus.ARMS, "seven_dof")), help="comma-separated arm names")
    parser.add_argument("--timings", default="cycloid,optimal")
    parser.add_argument("--out", default=str(ROOT / "docs" / "corpus.md"), help="Markdown table ('': none)")
    parser.add_argument("--jsonl", default="", help="also write one JSON line per plan here")
    parser.add_argument("--commands", action="store_true",
                        help="print the base-reaction-plan command line of each URDF arm and stop")
    args = parser.parse_args()
    if args.commands:
        for arm in corpus.ARMS:
            print(f"base-reaction-plan --urdf {corpus.urdf_path(arm)} --config {corpus.params_path(arm)}")
        return
    arms = args.arms.split(",")
    started = time.perf_counter()
    with (open(args.jsonl, "w") if args.jsonl else open("/dev/null", "w")) as jsonl:
        _, tables = sweep(arms, args.timings.split(","), jsonl if args.jsonl else None)
    elapsed = time.perf_counter() - started
    text = markdown(tables, elapsed, arms)
    print(text)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text)
        print(f"wrote {args.out} ({elapsed / 60:.1f} min)")


if __name__ == "__main__":
    main()
