"""Draw the README's figure: the base reaction of fixed, pinv and global on the shipped 7-joint space arm.

    .venv/bin/python tools/readme_figure.py [--out docs/images/space_arm_base_reaction.png]

Plans the space arm's default motion (config/space_arm_7dof.yaml with
config/space_arm_7dof.urdf: 0.997 m in 2 s on the cycloid) with ``fixed``,
``pinv`` and ``global`` through the core, and draws |F0|(t) of the
force-case plans beside |N0|(t) of the moment-case plans. Prints each
curve's peak and integral, so the caption can be checked against them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from base_reaction_planner.core import plan
from base_reaction_planner.parameters import Configuration

ROOT = Path(__file__).resolve().parent.parent
PARAMS = ROOT / "config" / "space_arm_7dof.yaml"
URDF = ROOT / "config" / "space_arm_7dof.urdf"
OUT = ROOT / "docs" / "images" / "space_arm_base_reaction.png"
METHODS = ("fixed", "pinv", "global")
STYLES = {
    "fixed": {"color": "0.35", "linestyle": (0, (6, 3)), "linewidth": 1.6},
    "pinv": {"color": "0.6", "linestyle": (0, (2, 2)), "linewidth": 1.8},
    "global": {"color": "tab:blue", "linestyle": "-", "linewidth": 2.0},
}
PANELS = (  # cost case, attribute, axis label, unit of the integral
    ("force", "base_force", "|F0| [N]", "N² s"),
    ("moment", "base_moment", "|N0| [N m]", "N² m² s"),
)


def plans() -> dict:
    """{(method, cost): Plan} of the space arm's default request."""
    config = Configuration.from_file(PARAMS, overrides={"robot_description": URDF.read_text()})
    problem = config.problem()
    return {(method, cost): plan(problem, method, cost) for method in METHODS for cost, *_ in PANELS}


def draw(results: dict, out: Path) -> None:
    figure = Figure(figsize=(10.5, 4.2), dpi=110)
    FigureCanvasAgg(figure)
    axes = figure.subplots(1, 2)
    for ax, (cost, attribute, label, unit) in zip(axes, PANELS):
        top = 0.0
        for method in METHODS:
            result = results[(method, cost)]
            norm = np.linalg.norm(getattr(result, attribute), axis=1)
            top = max(top, norm.max())
            legend = f"{method}: peak {norm.max():.1f}, ∫B dt = {result.summary.cost_integral:.0f} {unit}"
            ax.plot(result.time, norm, label=legend, **STYLES[method])
        ax.set_xlabel("t [s]")
        ax.set_ylabel(label)
        ax.set_title(f"cost case '{cost}'")
        ax.set_xlim(0.0, results[("fixed", cost)].time[-1])
        ax.set_ylim(0.0, 1.12 * top)  # room for the legend above the curves
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper center", fontsize=8.5)
    figure.suptitle("7-joint space arm, 0.997 m in 2 s: the reaction on the base, "
                    "redundancy unused (fixed), least joint speed (pinv), least ∫B dt (global)", fontsize=10)
    figure.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=OUT, help="PNG to write")
    args = parser.parse_args(argv)
    results = plans()
    for (method, cost), result in results.items():
        s = result.summary
        print(f"{method:6s} {cost:6s} peak |F0| {s.peak_force:7.2f} N  peak |N0| {s.peak_moment:7.2f} N m  "
              f"∫B dt {s.cost_integral:9.4g}  executable {result.executable}")
    draw(results, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
