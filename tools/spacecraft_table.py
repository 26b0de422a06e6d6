"""The spacecraft's view of the shipped arms' default motions: peak momentum (base held) and what a free-floating
base of a stated mass would do, for ``fixed`` against ``global``; the table docs/spacecraft.md quotes.

    .venv/bin/python tools/spacecraft_table.py [--arm space] [--cost force,moment,momentum]

``--arm`` keeps the arms whose name contains it; ``--cost`` the cost cases of ``global`` (``fixed`` is one row).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from base_reaction_planner import parameters
from base_reaction_planner.core import planner
from base_reaction_planner.core.spacecraft.base_body import BaseBody
from base_reaction_planner.core.spacecraft.free_floating import predict

ROOT = Path(__file__).resolve().parents[1]
ARMS = {
    # name: (params, urdf, the spacecraft it is assumed on: mass [kg], COM [m, base frame], inertia diag [kg m^2])
    "space arm (7 joints, 102 kg)": ("space_arm_7dof.yaml", "space_arm_7dof.urdf", (500.0, (0.0, 0.0, -0.8), (200.0, 200.0, 150.0))),
    "station arm (7 joints, 1800 kg)": ("station_arm_7dof.yaml", "station_arm_7dof.urdf",
                                        (20000.0, (0.0, 0.0, -3.0), (2.0e5, 2.0e5, 1.2e5))),
}


def rows(methods=("fixed", "global"), costs=("force", "moment", "momentum"), arm: str = ""):
    for name, (params, urdf, (mass, com, inertia)) in ARMS.items():
        if arm not in name:
            continue
        configuration = parameters.Configuration.from_file(
            ROOT / "config" / params, overrides={"robot_description": (ROOT / "config" / urdf).read_text()})
        base = BaseBody(mass, com, np.diag(inertia))
        for method in methods:
            for cost in costs if method != "fixed" else costs[:1]:
                plan = planner.plan(configuration.problem(), method, cost)
                motion = predict(plan, base)
                angle = motion.attitude_change[0]
                yield (name, mass, method, cost if method != "fixed" else "-", plan.summary.peak_linear_momentum,
                       plan.summary.peak_angular_momentum, np.degrees(angle), motion.position_drift,
                       motion.max_line_deviation, motion.goal_miss, plan.summary.cost_integrals["momentum"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arm", default="", help="only the arms whose name contains this (e.g. space)")
    parser.add_argument("--cost", default="force,moment,momentum", help="global's cost cases, comma list")
    args = parser.parse_args()
    print("| arm | spacecraft [kg] | method | cost | peak \\|P\\| [N s] | peak \\|L\\| [N m s] | ∫\\|L\\|² dt [N² m² s³] "
          "| attitude change [deg] | base drift [m] | tool off the line [m] | tool from the goal [m] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows(costs=tuple(args.cost.split(",")), arm=args.arm):
        print(f"| {r[0]} | {r[1]:g} | `{r[2]}` | {r[3]} | {r[4]:.4g} | {r[5]:.4g} | {r[10]:.4g} | {r[6]:.3g} | "
              f"{r[7]:.3g} | {r[8]:.3g} | {r[9]:.3g} |")


if __name__ == "__main__":
    main()
