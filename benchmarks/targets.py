"""Issue 17's speed targets, one row each (``make bench``): before, measured now, target, met or not.

In-process wall time of whole ``planner.plan`` calls (the CLI row: the whole command in a subprocess),
``--repeat`` runs per row: the verdict is on the best run, the range (min–max) shows the spread on a
machine that may be shared. "Before" is the measurement on this machine before the issue's work (the
profile of the old layout, best of 3). The cases:

* the report's arm (config/nasa_4dof.yaml): ``fixed``; ``local`` at a time step of 1 ms (1,500 steps);
* the shipped 7-joint space arm, its default request: ``global`` for the moment case; ``combined`` with the
  force and moment plans that give its weights (eq. 39), all three timed (the whole service call is
  ``benchmarks/service_call.py``'s row);
* the shipped 7-joint space arm with ``--duration 30 --max-acceleration 0.05`` (3,001 samples): ``pinv``
  (``fixed`` beside it);
* the heavy station arm (config/station_arm_7dof.*, its default: 1.5 m in 30 s): ``pinv``; ``local``
  (time step 0.1 s, 300 steps) per cost case; ``report`` (Hooke–Jeeves as printed) for the three cases
  (the method itself: its plans break the arm's limits, the planner then refuses them); the command line's
  default run (every method and cost case, files and figures).

Elsewhere the combined case is planned with the weights of the same method's force and moment plans (eq. 39),
not counted in its time.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cases  # noqa: E402

from base_reaction_planner.core import planner  # noqa: E402
from base_reaction_planner.core.cost import Objective, case_weights  # noqa: E402
from base_reaction_planner.core.methods.stepwise.scheme import plan_report  # noqa: E402
from base_reaction_planner.core.plan import combined_from  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _plan(problem, method, cost, weights=None):
    return lambda: planner.plan(problem, method, cost, weights=weights)


def _weights(problem, method):
    return combined_from(planner.plan(problem, method, "force"), planner.plan(problem, method, "moment"))


def _cli_run() -> None:
    """The command line's default run on the station arm: every method and cost case, files and figures (its
    exit status is 1: report's plans break the arm's limits, which it says, and it writes the others)."""
    with tempfile.TemporaryDirectory() as out:
        done = subprocess.run([sys.executable, "-m", "base_reaction_planner.cli", "--config",
                               str(cases.CONFIG / "station_arm_7dof.yaml"), "--urdf",
                               str(cases.CONFIG / "station_arm_7dof.urdf"), "--out", out, "-q"], cwd=ROOT,
                              capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))
        if done.returncode not in (0, 1) or "wrote" not in done.stdout:
            raise RuntimeError(f"the command line failed: {done.stderr}")


def rows(repeat: int):
    """(case, before, runs [s], target [s], unit for printing [s])."""
    report = cases.problem("report")
    yield "report arm, fixed", "19-21 ms", cases.times(_plan(report, "fixed", "force"), max(repeat, 5)), 0.010, 1e-3
    fine = cases.problem("report", time_step=0.001)
    yield "report arm, local, time step 1 ms", "7.8 s", cases.times(_plan(fine, "local", "force"), repeat), 1.0, 1.0
    space = cases.problem("space")
    yield "space arm, global, moment", "2.7-2.8 s", cases.times(_plan(space, "global", "moment"), repeat), 1.0, 1.0

    def combined_with_weights():
        planner.plan(space, "global", "combined", weights=_weights(space, "global"))

    yield "space arm, global, combined with its weights' plans", "4.2-4.6 s", \
        cases.times(combined_with_weights, repeat), 3.0, 1.0
    long = cases.problem("space", duration=30.0, max_acceleration=0.05)
    yield "space arm, T 30 s (3,001 samples), pinv", "6.3-13 s", cases.times(_plan(long, "pinv", "force"), repeat), \
        0.3, 1.0
    yield "  (same, fixed)", "0.15 s", cases.times(_plan(long, "fixed", "force"), repeat), None, 1.0
    station = cases.problem("station")
    yield "station arm, pinv", "7.2-7.75 s", cases.times(_plan(station, "pinv", "force"), repeat), 0.3, 1.0
    weights = _weights(station, "local")
    for cost in ("force", "moment", "combined"):
        yield f"station arm, local, {cost}", "4-13 s", \
            cases.times(_plan(station, "local", cost, weights if cost == "combined" else None), repeat), 2.0, 1.0
    def three_cases():
        force = plan_report(station, Objective("force", case_weights("force")))
        moment = plan_report(station, Objective("moment", case_weights("moment")))
        both = combined_from(force, moment)
        plan_report(station, Objective("combined", both, both))

    runs = cases.times(three_cases, repeat)
    yield "station arm, report, the three cases", ">10 min", runs, 60.0, 1.0
    yield "station arm, command line's default run", "807 s", cases.times(_cli_run, 1), 120.0, 1.0  # CPU: of
    # this process only (the command runs in a child)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per row (the verdict: the best)")
    args = parser.parse_args()
    planner.plan(cases.problem("report", time_step=0.5), "report", "force")  # load the compiled kernels
    print(f"machine: {cases.machine()}; load average {cases.load()} at the start")
    print(f"issue 17's targets: best of {args.repeat} (range min-max), in-process wall time; CPU best: the least "
          "CPU time of this process over the runs\n")
    header = f"{'case':<52} {'before':>10} {'now: best':>10} {'range':>15} {'CPU best':>9} {'target':>8}  met"
    print(header)
    print("-" * len(header))
    failed = 0
    for case, before, runs, target, unit in rows(args.repeat):
        suffix = "ms" if unit == 1e-3 else "s"
        best = f"{min(runs) / unit:.3g} {suffix}"
        target_text = "-" if target is None else f"{target / unit:g} {suffix}"
        met = "-" if target is None else ("yes" if min(runs) <= target else "NO")
        failed += met == "NO"
        spread = f"{cases.spread(runs, unit)} {suffix}"
        cpu = "-" if "command line" in case else f"{min(runs.cpu) / unit:.3g} {suffix}"
        print(f"{case:<52} {before:>10} {best:>10} {spread:>15} {cpu:>9} {target_text:>8}  {met}", flush=True)
    print(f"\nload average {cases.load()} at the end. report: the method's plans without the final limit check "
          "(on this arm they break the wrist roll's position limit, as on the space arm: refused as JOINT_LIMITS).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
