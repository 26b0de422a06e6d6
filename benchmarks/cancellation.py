"""Benchmark the cancellation facility (``make bench``): what a token per request costs, and how soon a plan stops.

Printed: the time to create a token, to enter and leave a scope, one
``check()`` outside any scope, inside a scope (not cancelled), and how
many checks the report's example makes per method; then, on the 7-joint
space arm's default request (method global), the time from
``token.cancel()`` (another thread, 1 s into the plan) to the
``PlanningCancelled`` seen by the planning thread.
"""

from __future__ import annotations

import argparse
import threading
import time
import timeit
from pathlib import Path

from base_reaction_planner import parameters
from base_reaction_planner.core import cancellation, planner
from base_reaction_planner.core.model.reference_arm import (
    DURATION,
    GOAL_POINT,
    MAX_ACCELERATION,
    START_POSITIONS,
    nasa_4dof,
)
from base_reaction_planner.core.problem import PlanningProblem

CONFIG = Path(__file__).resolve().parents[1] / "config"


def per_call(statement, setup: str = "pass", number: int = 200_000, **names) -> float:
    """Best of 5 runs of ``number`` calls, in µs per call."""
    timer = timeit.Timer(statement, setup, globals=names)
    return min(timer.repeat(5, number)) / number * 1e6


def count_checks(problem: PlanningProblem, method: str) -> int:
    calls = 0
    original = cancellation.check

    def counting():
        nonlocal calls
        calls += 1
        original()

    cancellation.check = counting
    try:
        planner.plan(problem, method, "force")
    finally:
        cancellation.check = original
    return calls


def stop_latency(delay: float) -> tuple[float, str]:
    urdf = (CONFIG / "space_arm_7dof.urdf").read_text(encoding="utf-8")
    configuration = parameters.Configuration.from_file(CONFIG / "space_arm_7dof.yaml",
                                                       overrides={"robot_description": urdf})
    problem = configuration.problem()
    token = cancellation.CancellationToken()
    outcome = {}

    def run():
        with cancellation.scope(token):
            try:
                planner.plan_with_baseline(problem, configuration.params["method"], configuration.params["cost"])
                outcome["what"] = "finished before the cancel"
            except cancellation.PlanningCancelled as exc:
                outcome["stopped"] = time.perf_counter()
                outcome["what"] = f"PlanningCancelled({exc})"

    worker = threading.Thread(target=run)
    worker.start()
    time.sleep(delay)
    cancelled = time.perf_counter()
    token.cancel("benchmark")
    worker.join()
    return outcome.get("stopped", cancelled) - cancelled, outcome["what"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--delay", type=float, default=1.0, help="cancel this long into the 7-joint plan [s]")
    args = parser.parse_args()
    token = cancellation.CancellationToken()
    print("cancellation: cost per call [µs] (best of 5)")
    rows = [("CancellationToken()", per_call("CancellationToken()", CancellationToken=cancellation.CancellationToken)),
            ("with scope(token): pass", per_call("with scope(token): pass", scope=cancellation.scope, token=token)),
            ("check(), no scope", per_call("check()", check=cancellation.check))]
    with cancellation.scope(token):
        rows.append(("check(), in a scope", per_call("check()", check=cancellation.check)))
    for label, micros in rows:
        print(f"  {label:26s} {micros:8.3f}")
    problem = PlanningProblem(nasa_4dof(), START_POSITIONS, GOAL_POINT, DURATION, MAX_ACCELERATION)
    print("checks per plan of the report's example (force):")
    for method in ("global", "local", "fixed"):
        print(f"  {method:8s} {count_checks(problem, method):6d}")
    latency, what = stop_latency(args.delay)
    print(f"7-joint arm, default request (global): cancel {args.delay:g} s in -> {what} after {latency * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
