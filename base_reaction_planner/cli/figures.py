"""PNG figures in the manner of the report's Figures 4–9 (CMU-RI-TR-88-17, §8.4).

For each optimising method among the plans (every method that is not a
baseline) one set of six PNGs is drawn:

* ``fig4_base_force_<method>.png``  |F0|(t) for the three cost cases
* ``fig5_base_moment_<method>.png`` |N0|(t) for the three cost cases
* ``fig6_ee_x_<method>.png``, ``fig7_ee_y_…``, ``fig8_ee_z_…``: end-effector
  x, y, z (t) of each case over the commanded straight line r(t)
* ``fig9_q1_case3_<method>.png``: the redundant joint(s) of Case 3 (combined)

and, when two methods or more are given, ``compare_methods_<case>.png``: |F0|
and |N0| of every method for one cost case on shared axes. For plans of one
method under several speed laws (``timing``), ``timing_laws_<case>.png``
shows s(t), ṡ(t), s̈(t), |F0|(t) and |N0|(t) of each law on shared axes.

The baselines (``fixed``, ``pinv``; their motion does not depend on the cost
case) are drawn on the same axes, dashed grey. A plan whose redundant-joint
velocity jumps (the ``report`` method) also gets its optimiser's step-end
samples as markers (from ``plan.steps``: what the per-step cost saw) and its
jump instants as short vertical ticks along the time axis. If the plans hold
only baselines, each baseline gets its own set.

Matplotlib is used through the object API on the Agg canvas: no display, no
pyplot state.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from base_reaction_planner.core.model.rotations import rotation_vector

__all__ = [
    "BASELINE_METHODS", "DEFAULT_FOOTNOTE", "comparison_figure", "figure4", "figure5", "figure6", "figure7",
    "figure8", "figure9", "free_floating_figure", "momentum_figure", "timing_figure", "write_figures",
    "write_free_floating_figures", "write_timing_figures",
]

BASELINE_METHODS = ("fixed", "pinv")
"""Methods drawn as comparison curves (they do not optimise the base reaction)."""

DEFAULT_FOOTNOTE = (
    "Arm: the report's NASA 4-DOF example. Link lengths, masses and inertias are this project's assumptions "
    "(docs/reference-arm.md), not the report's data."
)

CASES = ("force", "moment", "combined", "momentum")
CASE_LABELS = {"force": "Case 1: min |F0|", "moment": "Case 2: min |N0|", "combined": "Case 3: combined (eq. 38)",
               "momentum": "min |L|, the arm's momentum"}
CASE_COLORS = {"force": "tab:blue", "moment": "tab:red", "combined": "tab:green", "momentum": "tab:purple"}
BASELINE_STYLES = {
    "fixed": {"color": "0.35", "linestyle": (0, (6, 3)), "linewidth": 1.4},
    "pinv": {"color": "0.6", "linestyle": (0, (2, 2)), "linewidth": 1.6},
}
_OTHER_BASELINE = {"color": "0.5", "linestyle": "--", "linewidth": 1.4}

_SIZE = (10.5, 5.2)  # inches
_DPI = 120


def _new_figure(title: str, footnote: str):
    fig = Figure(figsize=_SIZE, dpi=_DPI)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_title(title, fontsize=11)
    ax.grid(True, alpha=0.3)
    if footnote:
        _footnote(fig, footnote, color="0.3")
    fig.subplots_adjust(left=0.08, right=0.72, top=0.9, bottom=0.16)
    return fig, ax


def _ordered_cases(plans_by_case: dict) -> list[str]:
    return [c for c in CASES if c in plans_by_case] + [c for c in plans_by_case if c not in CASES]


def _has_jumps(plan) -> bool:
    return bool(plan.jumps) or not plan.executable


def _method_of(plans_by_case: dict) -> str:
    return next(iter(plans_by_case.values())).method


def _baseline_plan(plans_by_case: dict):
    """One plan of a baseline (its motion is the same for every case): prefer Case 3."""
    for case in ("combined", "force", "moment"):
        if case in plans_by_case:
            return plans_by_case[case]
    return next(iter(plans_by_case.values()))


def _jump_ticks(ax, plans_by_case: dict) -> None:
    """Short vertical ticks along the time axis at the jump instants, one row per case."""
    row = 0
    for case in _ordered_cases(plans_by_case):
        plan = plans_by_case[case]
        if not plan.jumps:
            continue
        times = [j.time for j in plan.jumps]
        low, high = 0.005 + 0.035 * row, 0.035 + 0.035 * row
        ax.vlines(times, low, high, transform=ax.get_xaxis_transform(), colors=CASE_COLORS.get(case, "k"),
                  linewidth=1.2)
        row += 1
    if row:  # one legend entry for all rows of ticks
        ax.plot([], [], linestyle="none", marker="|", markersize=10, markeredgewidth=1.5, color="0.2",
                label="ticks: joint-velocity jumps\n(impulses on the base)")


def _time_series(ax, plans_by_case: dict, baselines: dict, value, step_value=None, layered: bool = False) -> None:
    """Each case solid, each baseline dashed grey; step-end markers and jump ticks for jumping plans.

    ``layered``: for curves that coincide, draw the cases with decreasing
    widths and the baselines on top, so that every curve stays visible.
    """
    for index, (name, plan) in enumerate(baselines.items()):
        style = dict(BASELINE_STYLES.get(name, _OTHER_BASELINE))
        label = f"baseline {name}"
        if layered:  # sparse grey markers on top: they do not hide the coinciding case curves
            every = max(1, plan.time.size // 12)
            style = {"color": style["color"], "linestyle": "none", "marker": "x+"[index % 2], "markersize": 7,
                     "markeredgewidth": 1.4, "markevery": (index * every // 2, every)}
            label += " (markers)"
        ax.plot(plan.time, value(plan), label=label, zorder=6 if layered else 2, **style)
    cases = _ordered_cases(plans_by_case)
    markers = False
    for index, case in enumerate(cases):
        plan = plans_by_case[case]
        color = CASE_COLORS.get(case, None)
        width = 1.2 + 1.4 * (len(cases) - 1 - index) if layered else 1.6
        ax.plot(plan.time, value(plan), color=color, linewidth=width, label=CASE_LABELS.get(case, case),
                zorder=3 + index * 0.1)
        if step_value is not None and _has_jumps(plan) and plan.steps is not None and len(plan.steps.time):
            ax.plot(plan.steps.time, step_value(plan.steps), linestyle="none", marker="o", markersize=4,
                    markerfacecolor="white", markeredgecolor=color, zorder=4)
            markers = True
    if markers:  # one legend entry for the markers of every case
        ax.plot([], [], linestyle="none", marker="o", markersize=5, markerfacecolor="white", markeredgecolor="0.2",
                label="circles: step ends (left limit),\nthe only instants B is evaluated")
    ax.set_xlabel("time t [s]")
    duration = max(float(p.time[-1]) for p in plans_by_case.values())
    _set_time_axis(ax, duration, any(p.jumps for p in plans_by_case.values()))
    if any(p.jumps for p in plans_by_case.values()):
        _jump_ticks(ax, plans_by_case)


def _set_time_axis(ax, duration: float, ticks: bool) -> None:
    """x from 0 to T with a small pad (jump ticks at 0 and T stay visible), room below for the ticks."""
    pad = 0.015 * duration if ticks else 0.0
    ax.set_xlim(-pad, duration + pad)
    if ticks:
        low, high = ax.get_ylim()
        ax.set_ylim(low - 0.14 * (high - low), high)


def _floor_at_zero(ax, plans_by_case: dict) -> None:
    """Magnitudes: y from 0, or from a little below 0 when jump ticks need the room (no labels below 0)."""
    low, high = ax.get_ylim()
    jumps = any(p.jumps for p in plans_by_case.values())
    ax.set_ylim(-0.14 * high if jumps else 0.0, high)
    if jumps:
        ax.set_yticks([v for v in ax.get_yticks() if 0.0 <= v <= high])


def _footnote(fig: Figure, text: str, color: str = "0.4") -> None:
    """The figure's small print at its bottom left, wrapped at the figure's edge (an arm's joint list is long)."""
    fig.text(0.01, 0.01, text, fontsize=7, color=color, ha="left", va="bottom", wrap=True)


def _legend(ax) -> None:
    """Legend outside the axes on the right, so that it never hides a curve."""
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, framealpha=0.9)


def _reaction_figure(title: str, ylabel: str, attribute: str, plans_by_case: dict, baselines: dict | None,
                     footnote: str) -> Figure:
    method = _method_of(plans_by_case)
    fig, ax = _new_figure(f"{title}, Cases 1-3, method '{method}'", footnote)
    _time_series(ax, plans_by_case, baselines or {}, lambda p: np.linalg.norm(getattr(p, attribute), axis=1),
                 lambda s: np.linalg.norm(getattr(s, attribute), axis=1))
    ax.set_ylabel(ylabel)
    _floor_at_zero(ax, plans_by_case)
    _legend(ax)
    return fig


def figure4(plans_by_case: dict, baselines: dict | None = None, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """Figure 4: magnitude of the base force |F0|(t) for the cost cases (plus baselines)."""
    return _reaction_figure("Figure 4. Magnitude of base force |F0|(t)", "|F0| [N]", "base_force", plans_by_case,
                            baselines, footnote)


def figure5(plans_by_case: dict, baselines: dict | None = None, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """Figure 5: magnitude of the base moment |N0|(t) (about the base origin) for the cost cases."""
    return _reaction_figure("Figure 5. Magnitude of base moment |N0|(t)", "|N0| [N m]", "base_moment",
                            plans_by_case, baselines, footnote)


def _ee_figure(number: int, axis: int, plans_by_case: dict, baselines: dict | None, footnote: str) -> Figure:
    label = "xyz"[axis]
    method = _method_of(plans_by_case)
    fig, ax = _new_figure(
        f"Figure {number}. End-effector trajectory, {label}-component {label}(t), method '{method}'", footnote)
    reference = next(iter(plans_by_case.values()))
    ax.plot(reference.time, reference.ee_target[:, axis], color="gold", linewidth=7, alpha=0.45, zorder=1,
            label="commanded line r(t) (cycloid timing)")
    _time_series(ax, plans_by_case, baselines or {}, lambda p: p.ee_position[:, axis], layered=True)
    error = max(p.summary.max_tracking_error for p in [*plans_by_case.values(), *(baselines or {}).values()])
    ax.text(0.99, 0.5, f"all curves lie on r(t):\nmax |r(t) - g(q)| = {error:.1e} m", transform=ax.transAxes,
            ha="right", va="center", fontsize=8, color="0.25")
    ax.set_ylabel(f"end-effector {label} [m] (base frame)")
    _legend(ax)
    return fig


def figure6(plans_by_case: dict, baselines: dict | None = None, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """Figure 6: end-effector x(t)."""
    return _ee_figure(6, 0, plans_by_case, baselines, footnote)


def figure7(plans_by_case: dict, baselines: dict | None = None, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """Figure 7: end-effector y(t)."""
    return _ee_figure(7, 1, plans_by_case, baselines, footnote)


def figure8(plans_by_case: dict, baselines: dict | None = None, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """Figure 8: end-effector z(t)."""
    return _ee_figure(8, 2, plans_by_case, baselines, footnote)


def figure9(plan, baselines: dict | None = None, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """Figure 9: the redundant joint trajectory (q1 in the report) of the Case 3 (combined) ``plan``."""
    problem = plan.problem
    names = list(plan.joint_names)
    redundant = list(problem.split().redundant)  # of the problem's task (a pose task leaves m − 6)
    revolute = problem.chain.is_revolute
    label = ", ".join(f"q{k + 1}" for k in redundant)
    fig, ax = _new_figure(f"Figure 9. Redundant joint trajectory {label} of Case 3 (combined), "
                          f"method '{plan.method}'", footnote)
    for name, base in (baselines or {}).items():
        style = BASELINE_STYLES.get(name, _OTHER_BASELINE)
        for k in redundant:
            ax.plot(base.time, base.positions[:, k], label=f"baseline {name}: q{k + 1}", zorder=2, **style)
    for k in redundant:
        ax.plot(plan.time, plan.positions[:, k], color=CASE_COLORS["combined"], linewidth=1.8, zorder=3,
                label=f"q{k + 1} ({names[k]}), Case 3")
    ax.set_xlabel("time t [s]")
    _set_time_axis(ax, float(plan.time[-1]), bool(plan.jumps))
    if plan.jumps:
        _jump_ticks(ax, {"combined": plan})
    units = sorted({"rad" if revolute[k] else "m" for k in redundant})
    ax.set_ylabel(f"{label} [{' | '.join(units)}]")
    _legend(ax)
    return fig


METHOD_COLORS = {"global": "tab:green", "local": "tab:orange", "report": "tab:purple", "fixed": "0.35",
                 "pinv": "0.6"}


def comparison_figure(plans_by_method: dict, case: str, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """|F0|(t) and |N0|(t) of every method for one cost case, on shared axes."""
    fig = Figure(figsize=(_SIZE[0], 7.4), dpi=_DPI)
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 1, sharex=True)
    duration = 0.0
    for method, plan in plans_by_method.items():
        style = dict(BASELINE_STYLES.get(method, {"linewidth": 1.8}))
        style["color"] = METHOD_COLORS.get(method, style.get("color"))
        label = method + (" (not executable: velocity jumps)" if _has_jumps(plan) else "")
        for ax, values in zip(axes, (plan.base_force, plan.base_moment)):
            ax.plot(plan.time, np.linalg.norm(values, axis=1), label=label, **style)
        duration = max(duration, float(plan.time[-1]))
    axes[0].set_ylabel("|F0| [N]")
    axes[1].set_ylabel("|N0| [N m]")
    axes[1].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.set_ylim(bottom=0.0)
        ax.set_xlim(-0.01 * duration, 1.01 * duration)
    axes[0].set_title(f"Base reaction of every method, cost case '{case}' ({CASE_LABELS.get(case, case)})")
    _legend(axes[0])
    fig.subplots_adjust(left=0.08, right=0.72, bottom=0.1, top=0.94, hspace=0.08)
    _footnote(fig, footnote)
    return fig


def _time_panels(curves: dict, labels: tuple[str, ...], title: str, footnote: str) -> Figure:
    """One panel per label; ``curves`` maps each method to (t, (values of panel 1, panel 2, ...))."""
    fig = Figure(figsize=(_SIZE[0], 3.7 * len(labels)), dpi=_DPI)
    FigureCanvasAgg(fig)
    axes = np.atleast_1d(fig.subplots(len(labels), 1, sharex=True))
    duration = 0.0
    for method, (time, panels) in curves.items():
        style = dict(BASELINE_STYLES.get(method, {"linewidth": 1.8}))
        style["color"] = METHOD_COLORS.get(method, style.get("color"))
        for ax, values in zip(axes, panels):
            ax.plot(time, values, label=method, **style)
        duration = max(duration, float(time[-1]))
    for ax, label in zip(axes, labels):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.set_ylim(bottom=0.0)
        ax.set_xlim(-0.01 * duration, 1.01 * duration)
    axes[-1].set_xlabel("time t [s]")
    axes[0].set_title(title)
    _legend(axes[0])
    fig.subplots_adjust(left=0.08, right=0.72, bottom=0.1, top=0.94, hspace=0.08)
    _footnote(fig, footnote)
    return fig


def momentum_figure(plans_by_method: dict, case: str, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """|P|(t) and |L|(t), the arm's momentum with the base held, of every method for one cost case."""
    curves = {m: (p.time, (np.linalg.norm(p.linear_momentum, axis=1), np.linalg.norm(p.angular_momentum, axis=1)))
              for m, p in plans_by_method.items()}
    return _time_panels(curves, ("|P| [N s]", "|L| about the base origin [N m s]"),
                        f"The arm's momentum (base held): what the attitude control absorbs; cost case '{case}'",
                        footnote)


def free_floating_figure(motions_by_method: dict, case: str, footnote: str = DEFAULT_FOOTNOTE,
                         base_mass: float | None = None) -> Figure:
    """If the base floated free: its attitude change, its drift and the tool's distance from the line."""
    curves = {m: (f.time, (np.linalg.norm(rotation_vector(f.base_rotation), axis=1),
                           np.linalg.norm(f.base_position, axis=1), f.line_deviation))
              for m, f in motions_by_method.items()}
    return _time_panels(curves, ("base attitude change [rad]", "base drift [m]", "tool from the line [m]"),
                        f"If the base{'' if base_mass is None else f' ({base_mass:g} kg)'} floated free (zero "
                        f"momentum): base and tool; cost case '{case}'", footnote)


def _slug(method: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in method)


def write_figures(plans_by_method_and_case: dict, out_dir, footnote: str = DEFAULT_FOOTNOTE) -> list[Path]:
    """Write the PNGs of Figures 4–9 for ``{method: {case: Plan}}`` into ``out_dir``; return their paths.

    Every non-baseline method gets one set, with the baselines present drawn
    for comparison; if only baselines are given, each gets its own set.
    Figure 9 is drawn only for methods that have a Case 3 (``combined``) plan, and redundant joints (a pose
    task on six joints has none).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    plans = {m: dict(c) for m, c in plans_by_method_and_case.items() if c}
    baselines = {m: _baseline_plan(c) for m, c in plans.items() if m in BASELINE_METHODS}
    mains = [m for m in plans if m not in BASELINE_METHODS] or list(baselines)
    written = []
    for method in mains:
        cases = plans[method]
        others = {name: plan for name, plan in baselines.items() if name != method}
        slug = _slug(method)
        figures = [
            (f"fig4_base_force_{slug}.png", figure4(cases, others, footnote)),
            (f"fig5_base_moment_{slug}.png", figure5(cases, others, footnote)),
            (f"fig6_ee_x_{slug}.png", figure6(cases, others, footnote)),
            (f"fig7_ee_y_{slug}.png", figure7(cases, others, footnote)),
            (f"fig8_ee_z_{slug}.png", figure8(cases, others, footnote)),
        ]
        if "combined" in cases and cases["combined"].problem.split().redundant:
            figures.append((f"fig9_q1_case3_{slug}.png", figure9(cases["combined"], others, footnote)))
        for name, fig in figures:
            path = out_dir / name
            fig.savefig(path, dpi=_DPI)
            written.append(path)
    for case in CASES:
        by_method = {m: c[case] for m, c in plans.items() if case in c}
        if len(by_method) > 1:
            path = out_dir / f"compare_methods_{case}.png"
            comparison_figure(by_method, case, footnote).savefig(path, dpi=_DPI)
            written.append(path)
        if by_method:
            path = out_dir / f"momentum_{case}.png"
            momentum_figure(by_method, case, footnote).savefig(path, dpi=_DPI)
            written.append(path)
    return written


def write_free_floating_figures(motions_by_method_and_case: dict, out_dir, footnote: str = DEFAULT_FOOTNOTE,
                                base_mass: float | None = None) -> list[Path]:
    """``free_floating_<case>.png`` for ``{method: {case: FreeFloatingMotion}}``; return their paths."""
    out_dir, written = Path(out_dir), []
    for case in CASES:
        by_method = {m: c[case] for m, c in motions_by_method_and_case.items() if case in c}
        if by_method:
            path = out_dir / f"free_floating_{case}.png"
            free_floating_figure(by_method, case, footnote, base_mass).savefig(path, dpi=_DPI)
            written.append(path)
    return written


TIMING_COLORS = {"cycloid": "0.35", "optimal": "tab:blue", "min_peak": "tab:red", "time_optimal": "tab:green"}
_INTEGRAL_UNITS = {"force": "N² s", "moment": "N² m² s", "combined": "s", "momentum": "N² m² s³"}


def timing_figure(plans_by_timing: dict, case: str, footnote: str = DEFAULT_FOOTNOTE) -> Figure:
    """s, ṡ, s̈ of each plan's speed law and the |F0|, |N0| it causes, on shared time axes.

    The law curves are the law itself on a fine time grid; |F0| and |N0| are
    the plans' own output samples (RNEA of the sampled motion), with the
    base-wrench limits of the request as dashed lines.
    """
    fig = Figure(figsize=(_SIZE[0], 10.5), dpi=_DPI)
    FigureCanvasAgg(fig)
    axes = fig.subplots(5, 1, sharex=True)
    duration = 0.0
    limits = {}
    for timing, plan in plans_by_timing.items():
        law = plan.problem.path().timing
        fine = np.linspace(0.0, law.duration, 4001)
        s, sd, sdd = (np.atleast_1d(x) for x in law.evaluate(fine))
        summary = plan.summary
        label = (f"{timing}: T = {plan.time[-1]:.4g} s, J = {summary.cost_integral:.5g} "
                 f"{_INTEGRAL_UNITS.get(case, '')},\n  peak |F0| = {summary.peak_force:.4g} N, "
                 f"peak |N0| = {summary.peak_moment:.4g} N m")
        style = {"color": TIMING_COLORS.get(timing), "linewidth": 1.6}
        for ax, x, y in ((axes[0], fine, s), (axes[1], fine, sd), (axes[2], fine, sdd),
                         (axes[3], plan.time, np.linalg.norm(plan.base_force, axis=1)),
                         (axes[4], plan.time, np.linalg.norm(plan.base_moment, axis=1))):
            ax.plot(x, y, label=label if ax is axes[0] else None, **style)
        duration = max(duration, float(plan.time[-1]))
        settings = plan.problem.settings
        for k, value in ((3, settings.max_base_force), (4, settings.max_base_moment)):
            if value > 0.0:
                limits[k] = value
    for k, value in limits.items():
        name = "max_base_force" if k == 3 else "max_base_moment"
        axes[k].axhline(value, color="k", linestyle=(0, (4, 3)), linewidth=1.0)
        axes[k].annotate(f"{name} {value:g} (time_optimal's limit)", (1.0, value), xycoords=("axes fraction", "data"),
                         xytext=(4, 0), textcoords="offset points", va="center", fontsize=8)
    for ax, name in zip(axes, ("s [m]", "ṡ [m/s]", "s̈ [m/s²]", "|F0| [N]", "|N0| [N m]")):
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
        ax.set_xlim(-0.01 * duration, 1.01 * duration)
    for ax in axes[3:]:
        ax.set_ylim(bottom=0.0)
    axes[-1].set_xlabel("time t [s]")
    method = next(iter(plans_by_timing.values())).method
    axes[0].set_title(f"Speed laws along the line, method '{method}', cost case '{case}' "
                      f"({CASE_LABELS.get(case, case)})")
    _legend(axes[0])
    fig.subplots_adjust(left=0.08, right=0.66, bottom=0.06, top=0.96, hspace=0.1)
    _footnote(fig, footnote)
    return fig


def write_timing_figures(plans_by_timing_and_case: dict, out_dir, footnote: str = DEFAULT_FOOTNOTE) -> list[Path]:
    """``timing_laws_<case>.png`` for ``{timing: {case: Plan}}`` (one method), where two timings or more exist."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for case in CASES:
        by_timing = {timing: cases[case] for timing, cases in plans_by_timing_and_case.items() if case in cases}
        if len(by_timing) > 1:
            path = out_dir / f"timing_laws_{case}.png"
            timing_figure(by_timing, case, footnote).savefig(path, dpi=_DPI)
            written.append(path)
    return written
