"""``base-reaction-plan``: plan the report's example from the command line.

Reads a ROS 2 params file (the node's, ``config/nasa_4dof.yaml`` by default)
and, with ``--urdf FILE``, the arm's URDF as ``robot_description``, plans the
point-to-point motion for the chosen methods and cost cases, and writes to
``--out``:

* ``<method>_<cost>.json`` and ``<method>_<cost>.csv`` per run (see
  :mod:`base_reaction_planner.cli.export` for the formats); under an optimised
  speed law (``--timing``) ``<method>_<timing>_<cost>.*``,
* the PNGs of the report's Figures 4–9 for the cycloid runs, and with two
  speed laws or more ``timing_laws_<cost>.png`` comparing them for ``fixed``
  (see :mod:`base_reaction_planner.cli.figures`),

then prints one summary row per (method, cost) run on stdout.

Exit status: 0 on success, 2 for a usage or configuration error (bad flag,
bad number, unknown name, unreadable config, unwritable ``--out``), 1 when
planning fails or on an unexpected error. Errors are one line on stderr,
``base-reaction-plan: error: ...``.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import re
import sys
import tempfile
import time
from pathlib import Path

from base_reaction_planner.core.errors import PlanningError

PROG = "base-reaction-plan"
PACKAGE = "base_reaction_planner"
CONFIG_NAME = "nasa_4dof.yaml"


class UsageError(Exception):
    """A bad command line, config file or output folder (exit 2)."""


_NEGATIVE_NUMBER = re.compile(r"^-(?:(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|inf|infinity|nan)$", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse takes "-1e-3" or "-inf" for an option; let every float literal be a value
        # (no option of ours looks like a number).
        if hasattr(self, "_negative_number_matcher"):
            self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):  # one line, no usage dump, no SystemExit
        raise UsageError(message)


def default_config_path() -> Path | None:
    """The installed share config (ament index), else the one next to the package source, else None."""
    candidates = []
    try:
        from ament_index_python.packages import get_package_share_directory  # noqa: PLC0415

        candidates.append(Path(get_package_share_directory(PACKAGE)) / "config" / CONFIG_NAME)
    except Exception:  # noqa: BLE001 - not installed, no AMENT_PREFIX_PATH, no ament at all
        pass
    here = Path(__file__).resolve().parent
    candidates.append(here.parent / "config" / CONFIG_NAME)  # source tree / symlink install
    candidates.append(Path(sys.prefix) / "share" / PACKAGE / "config" / CONFIG_NAME)  # pip data_files
    for path in candidates:
        if path.is_file():
            return path
    return None


def _names(values, known, what: str) -> list[str]:
    """Names from repeatable / comma-separated flags, deduplicated, checked against ``known``."""
    out = []
    for value in values:
        for name in value.split(","):
            name = name.strip()
            if not name:
                continue
            if name == "all":
                out.extend(known)
                continue
            if name not in known:
                raise UsageError(f"unknown {what} {name!r}; known {what}s: {', '.join(known)}")
            out.append(name)
    if not out:
        raise UsageError(f"no {what} given; known {what}s: {', '.join(known)}")
    return list(dict.fromkeys(out))


def build_parser(methods, costs, timings=()) -> argparse.ArgumentParser:
    parser = _Parser(
        prog=PROG,
        description="Plan point-to-point motions of a redundant arm on a spacecraft or station that minimise the "
                    "base reaction (CMU-RI-TR-88-17), and write CSV, JSON and the report's Figures 4-9.",
    )
    parser.add_argument("--config", type=Path, default=None,
                        help="ROS 2 params file (default: the package's config/nasa_4dof.yaml)")
    parser.add_argument("--urdf", type=Path, default=None, metavar="FILE",
                        help="the arm's URDF, used as robot_description (chain from robot.base_link to "
                             "robot.tip_link of the config); default: the config's robot model")
    parser.add_argument("--method", action="append", default=None, metavar="NAME",
                        help=f"planning method, repeatable or comma list (default: all: {', '.join(methods)})")
    parser.add_argument("--cost", action="append", default=None, metavar="CASE",
                        help=f"cost case, repeatable or comma list: {', '.join(costs)} (default: the report's "
                             "three, force, moment, combined; momentum is int |L|^2 dt, taken by global and local and "
                             "answered by fixed and pinv)")
    parser.add_argument("--time-step", type=float, default=None, metavar="S",
                        help="optimisation step of the per-step methods [s] (default: config time_step)")
    parser.add_argument("--duration", type=float, default=None, metavar="S", help="motion time T [s]")
    parser.add_argument("--max-acceleration", type=float, default=None, metavar="A",
                        help="end-effector |a|max [m/s^2]")
    parser.add_argument("--goal", type=float, nargs=3, default=None, metavar=("X", "Y", "Z"),
                        help="end-effector goal in the base frame [m]")
    parser.add_argument("--start-positions", type=float, nargs="+", default=None, metavar="Q",
                        help="start configuration, one value per joint [rad | m]")
    parser.add_argument("--task", default=None, choices=("position", "pose"),
                        help="what the end effector follows: its point, or its point and orientation (default: "
                             "config task)")
    parser.add_argument("--goal-orientation", type=float, nargs=4, default=None, metavar=("X", "Y", "Z", "W"),
                        help="task pose: the tool frame's goal orientation, a unit quaternion in the base frame "
                             "(default: hold the start orientation)")
    parser.add_argument("--max-angular-acceleration", type=float, default=None, metavar="ALPHA",
                        help="task pose: the tool's |angular acceleration|max [rad/s^2] (default: config)")
    parser.add_argument("--timing", action="append", default=None, metavar="LAW",
                        help=f"speed law, repeatable or comma list, or all: {', '.join(timings)} (default: config "
                             "timing); each plans the selected methods that support it")
    parser.add_argument("--timing-zero-end-acceleration", action="store_true",
                        help="optimised speed laws: also zero path acceleration at both ends")
    parser.add_argument("--max-base-force", type=float, default=None, metavar="N",
                        help="limit on the base force |F0| every plan keeps [N] (0: none; default: config)")
    parser.add_argument("--max-base-moment", type=float, default=None, metavar="NM",
                        help="limit on the base moment |N0| every plan keeps [N m] (0: none; default: config)")
    parser.add_argument("--max-base-angular-momentum", type=float, default=None, metavar="NMS",
                        help="limit on the arm's angular momentum |L| about the base origin every plan keeps [N m s] "
                             "(0: none; default: config)")
    parser.add_argument("--out", type=Path, default=Path("out"), metavar="DIR",
                        help="output folder (default: out/)")
    parser.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress lines on stderr")
    return parser


FLAG_PARAMETERS = (("duration", "--duration"), ("max_acceleration", "--max-acceleration"),
                   ("time_step", "--time-step"), ("goal", "--goal"), ("start_positions", "--start-positions"),
                   ("max_base_force", "--max-base-force"), ("max_base_moment", "--max-base-moment"),
                   ("max_base_angular_momentum", "--max-base-angular-momentum"),
                   ("task", "--task"), ("max_angular_acceleration", "--max-angular-acceleration"))
"""Parameters a command-line flag overrides (through the parameter table's own checks)."""


def _check_out_dir(path: Path) -> Path:
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".write-test-"):
            pass
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise UsageError(f"cannot write to output folder {str(path)!r}: {reason}") from None
    return path


def _fmt(value: float, spec: str = ".3g") -> str:
    return "-" if value is None or not math.isfinite(value) else format(value, spec)


INTEGRAL_UNITS = {"force": "N^2 s", "moment": "N^2 m^2 s", "combined": "s", "momentum": "N^2 m^2 s^3"}

COLUMNS = (
    ("method", "<"), ("cost", "<"),
    ("peak|F0|[N]", ">"), ("rms|F0|[N]", ">"), ("peak|N0|[Nm]", ">"), ("rms|N0|[Nm]", ">"),
    ("int B dt", ">"), ("peak|L|[Nms]", ">"), ("impulses", ">"), ("max|dP|[Ns]", ">"), ("max|dL|[Nms]", ">"),
    ("|qd(T)|[rad/s]", ">"), ("ee err[m]", ">"), ("rot err[rad]", ">"), ("plan[s]", ">"), ("executable", "<"),
)


def summary_row(plan, label: str | None = None) -> list[str]:
    s = plan.summary
    return [
        label or plan.method, plan.cost,
        _fmt(s.peak_force, ".4g"), _fmt(s.rms_force, ".4g"), _fmt(s.peak_moment, ".4g"), _fmt(s.rms_moment, ".4g"),
        f"{_fmt(s.cost_integral, '.5g')} {INTEGRAL_UNITS.get(plan.cost, '')}".strip(),
        _fmt(s.peak_angular_momentum, ".4g"), str(s.impulse_count), _fmt(s.max_impulse_force), _fmt(s.max_impulse_moment),
        _fmt(s.end_speed, ".2e"), _fmt(s.max_tracking_error, ".1e"),
        _fmt(s.max_orientation_error, ".1e") if plan.problem.task == "pose" else "-", _fmt(s.planning_time, ".2f"),
        "yes" if plan.executable else "no",
    ]


def format_table(plans, labels=None) -> str:
    """The summary table: a header line, a rule, one line per plan (``labels``: first column, default the method)."""
    rows = [summary_row(p, label) for p, label in zip(plans, labels or [None] * len(plans))]
    widths = [max(len(name), *(len(r[i]) for r in rows)) if rows else len(name)
              for i, (name, _) in enumerate(COLUMNS)]

    def line(cells):
        return "  ".join(format(c, f"{align}{w}") for c, (_, align), w in zip(cells, COLUMNS, widths)).rstrip()

    out = [line([name for name, _ in COLUMNS]), "  ".join("-" * w for w in widths)]
    out += [line(r) for r in rows]
    out += [
        "",
        "int B dt: the run's own cost case; Case 3 uses each method's own w1, w2 (eq. 39): compare it within a method.",
        "peak|L|: the arm's angular momentum about the base origin (base held), what the attitude control absorbs.",
        "impulses: joint-velocity jumps (each an impulse on the base); |qd(T)|: max joint speed of the last sample.",
        "ee err, rot err: largest distance of the tool point from the line, angle of the tool from its orientation "
        "path (task pose).",
    ]
    return "\n".join(out)


def format_free_floating(floating: dict, base) -> str:
    """What each plan would do to a free-floating base (``floating``: {label: {case: FreeFloatingMotion}})."""
    header = ["method", "cost", "attitude[rad]", "drift[m]", "line dev[m]", "goal miss[m]"]
    rows = [[label, case, _fmt(m.attitude_change[0], ".4g"), _fmt(m.position_drift, ".3g"),
             _fmt(m.max_line_deviation, ".3g"), _fmt(m.goal_miss, ".3g")]
            for label, motions in floating.items() for case, m in motions.items()]
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    lines = ["  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(line, widths))).rstrip()
             for line in [header, ["-" * w for w in widths], *rows]]
    return "\n".join([f"if the base floated free ({base.mass:g} kg, zero momentum): the base's attitude change and "
                      "drift, the tool's largest distance from the line and from the goal at the end", *lines])


LIMIT_QUANTITIES = ("position", "velocity", "acceleration", "effort")


def format_limit_usage(plans, usage) -> str:
    """How much of each joint limit the plans use (``usage``: :func:`~base_reaction_planner.core.checks.limit_usage`);
    '' if they use none (the section is printed only when some plan uses at least 0.1 % of some limit).
    """
    rows, used = [], 0.0
    for plan in plans:
        cells = [plan.method, plan.cost]
        for quantity, entry in ((q, usage(plan)[q]) for q in LIMIT_QUANTITIES):
            cells.append("-" if entry is None else f"{entry[0]:.2f} {entry[1]}")
            used = max(used, 0.0 if entry is None else entry[0])
        rows.append(cells)
    if used < 1e-3:
        return ""
    header = ["method", "cost", *LIMIT_QUANTITIES]
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(line, widths)).rstrip() for line in [header, ["-" * w for w in widths], *rows]]
    return "\n".join(["limit use: peak |value| / limit and the joint at it (position: distance from the middle of "
                      "the range / half the range); above 1 breaks the limit", *lines])


def _read_parameters(args):
    """The params file (``--config``, with ``--urdf`` as robot_description) and the flags on top of it."""
    from base_reaction_planner import parameters  # noqa: PLC0415

    config_path = args.config or default_config_path()
    if config_path is None:
        raise UsageError(f"no default config found ({CONFIG_NAME} not installed nor next to the package); "
                         "pass --config FILE")
    overrides = {}
    if args.urdf is not None:
        try:
            overrides["robot_description"] = args.urdf.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise UsageError(f"--urdf: cannot read {str(args.urdf)!r}: {getattr(exc, 'strerror', None) or exc}") from None
    try:
        params = parameters.read_params_file(config_path, overrides=overrides)
    except parameters.ConfigError as exc:
        raise UsageError(str(exc)) from None
    for name, flag in FLAG_PARAMETERS:
        value = getattr(args, name)
        if value is not None:
            try:
                params[name] = parameters.check_value(name, value)
            except parameters.ConfigError as exc:
                raise UsageError(f"{flag}: {exc}") from None
    if args.goal_orientation is not None and params["task"] != "pose":
        raise UsageError("--goal-orientation turns the tool: it needs task pose (--task pose)")
    if args.timing_zero_end_acceleration:
        params["timing_zero_end_acceleration"] = True
    return config_path, params


def _configuration(args, config_path, params):
    """The checked configuration: its arm, and a start and goal of the right sizes."""
    from base_reaction_planner import parameters  # noqa: PLC0415

    try:
        configuration = parameters.Configuration.from_parameters(params)
    except (parameters.ConfigError, PlanningError) as exc:
        raise UsageError(f"config {config_path}: {exc}") from None
    chain, start = configuration.chain, params["start_positions"]
    if len(start) != chain.dof:
        source = "--start-positions" if args.start_positions is not None else f"config {config_path}: start_positions"
        raise UsageError(f"{source} needs {chain.dof} values ({', '.join(chain.joint_names)}), got {len(start)}")
    return configuration


def _runs(args, methods, timings, quiet: bool) -> list[tuple[str, str]]:
    """The (timing, method) pairs to plan: each selected method under each selected speed law it supports."""
    from base_reaction_planner.core.timing.timed_plan import check_timing  # noqa: PLC0415

    runs, skipped = [], []
    for timing in timings:
        for method in methods:
            try:
                check_timing(method, timing)
            except PlanningError as exc:
                if args.method and len(timings) == 1:  # asked for exactly this: say why not
                    raise UsageError(_one_line(exc)) from None
                skipped.append(f"{method}/{timing}")
                continue
            runs.append((timing, method))
    if not runs:
        raise UsageError(f"none of the methods {', '.join(methods)} plans under timing {', '.join(timings)}")
    if skipped and not quiet:
        print(f"{PROG}: note: skipped {', '.join(skipped)} (those timings plan with fixed, or fixed and global only)",
              file=sys.stderr)
    return runs


def _timed(problem, timing):
    from dataclasses import replace  # noqa: PLC0415

    return replace(problem, settings=replace(problem.settings, timing=timing))


def method_runs(problem, runs, costs) -> int:
    """How many method runs (one method, one cost case) planning ``runs`` for ``costs`` takes: a method that
    ignores the cost plans once; the combined case needs the force and moment plans for its weights."""
    from base_reaction_planner.core import planner  # noqa: PLC0415

    count = 0
    for timing, method in runs:
        if "combined" in costs:
            count += 1 if planner.cost_free(_timed(problem, timing), method) else 3
        else:
            count += len(costs)
    return count


def _plan_runs(problem, runs, costs, out_dir: Path, line, base=None):
    """Plan every run and write its CSV and JSON: (plans by label and case, free-floating predictions by label
    and case (with a base body), failures, files written)."""
    from base_reaction_planner.cli.export import write_csv, write_json  # noqa: PLC0415
    from base_reaction_planner.core import planner  # noqa: PLC0415
    from base_reaction_planner.core.spacecraft.free_floating import predict  # noqa: PLC0415

    results: dict[str, dict] = {}  # label ("global", "fixed/optimal") -> {case: plan}
    floating: dict[str, dict] = {}
    failures, written = [], []
    for timing, method in runs:
        label = method if timing == "cycloid" else f"{method}/{timing}"
        if line is not None and timing != "cycloid":
            line.note(f"{label}: planning under timing {timing}")
        timed = _timed(problem, timing)
        wrench = tuple(c for c in costs if c != "momentum")
        try:
            if "combined" in wrench:
                plans = planner.plan_cases(timed, method, wrench)
            else:
                plans = {c: planner.plan(timed, method, c) for c in wrench}
        except PlanningError as exc:
            failures.append((label, exc.code, _one_line(exc)))
            continue
        if "momentum" in costs:  # not offered by every method and timing: its refusal leaves the other cases
            try:
                plans["momentum"] = planner.plan(timed, method, "momentum")
            except PlanningError as exc:
                failures.append((f"{label} (cost momentum)", exc.code, _one_line(exc)))
        if not plans:
            continue
        results[label] = plans
        if base is not None:
            floating[label] = {case: predict(plan, base) for case, plan in plans.items()}
        for case, plan in plans.items():
            stem = out_dir / (f"{method}_{case}" if timing == "cycloid" else f"{method}_{timing}_{case}")
            motion = floating.get(label, {}).get(case)
            written += [write_csv(plan, stem.with_suffix(".csv"), motion),
                        write_json(plan, stem.with_suffix(".json"), motion, base)]
    return results, floating, failures, written


def _draw(results: dict, floating: dict, timings, out_dir: Path, footnote: str, base_mass=None) -> list:
    """The report's figures and the momentum for the cycloid runs, what a free-floating base would do, the
    speed laws compared for ``fixed``."""
    from base_reaction_planner.cli.figures import (  # noqa: PLC0415
        write_figures,
        write_free_floating_figures,
        write_timing_figures,
    )

    written = []
    cycloid_runs = {label: plans for label, plans in results.items() if "/" not in label}
    if cycloid_runs:
        written += write_figures(cycloid_runs, out_dir, footnote)
    cycloid_floating = {label: motions for label, motions in floating.items() if "/" not in label}
    if cycloid_floating:
        written += write_free_floating_figures(cycloid_floating, out_dir, footnote, base_mass)
    by_timing = {timing: results[label] for timing in timings
                 for label in (["fixed"] if timing == "cycloid" else [f"fixed/{timing}"]) if label in results}
    return written + write_timing_figures(by_timing, out_dir, footnote)


def _footnote(configuration) -> str:
    """What the figures say about the arm: the report's assumptions for the DH table, else the model's summary."""
    from base_reaction_planner import parameters  # noqa: PLC0415
    from base_reaction_planner.cli.figures import DEFAULT_FOOTNOTE  # noqa: PLC0415

    if not configuration.params["robot_description"].strip():
        return DEFAULT_FOOTNOTE
    return "Arm: " + parameters.model_summary(configuration.params, configuration.chain).removeprefix("robot model: ")


def _report_failures(failures, any_result: bool) -> None:
    codes = {code for _, code, _ in failures}
    if not any_result and len(failures) > 1 and len(codes) == 1:  # the same problem for every method: say it once
        method, code, message = failures[0]
        names = ", ".join(m for m, _, _ in failures)
        print(f"{PROG}: error: planning failed ({code}) for every method ({names}); {method}: {message}",
              file=sys.stderr)
    else:
        for method, code, message in failures:
            print(f"{PROG}: error: method {method!r} failed ({code}): {message}", file=sys.stderr)


def run(argv) -> int:
    """Parse, plan every (method, speed law) run for the chosen costs, write files and figures, print the table."""
    from base_reaction_planner.cli.progress_line import ProgressLine  # noqa: PLC0415
    from base_reaction_planner.core import progress  # noqa: PLC0415
    from base_reaction_planner.core.checks import check_reach, limit_usage  # noqa: PLC0415
    from base_reaction_planner.core.cost import COST_CASES, WRENCH_COSTS  # noqa: PLC0415
    from base_reaction_planner.core.methods.registry import METHODS  # noqa: PLC0415
    from base_reaction_planner.core.timing.law import TIMING_LAWS  # noqa: PLC0415

    args = build_parser(METHODS, COST_CASES, TIMING_LAWS).parse_args(argv)
    methods = _names(args.method or list(METHODS), METHODS, "method")
    costs = _names(args.cost or list(WRENCH_COSTS), COST_CASES, "cost")
    config_path, params = _read_parameters(args)
    timings = _names(args.timing, TIMING_LAWS, "timing") if args.timing else [params["timing"]]
    runs = _runs(args, methods, timings, args.quiet)
    configuration = _configuration(args, config_path, params)
    out_dir = _check_out_dir(args.out)

    # Method-independent problems (bad start, goal out of reach, timing) fail here once, not once per method,
    # in the planner's error precedence.
    problem = configuration.problem(  # a bound given as a flag is the caller's own (not a default)
        timing="cycloid", goal_orientation=args.goal_orientation,
        max_acceleration=None if args.max_acceleration is None else params["max_acceleration"],
        max_angular_acceleration=None if args.max_angular_acceleration is None else params["max_angular_acceleration"])
    check_reach(problem)
    if "cycloid" in timings:
        problem.path()

    started = time.perf_counter()
    line = None
    if not args.quiet and sys.stderr.isatty():
        line = ProgressLine(sys.stderr, method_runs(problem, runs, costs), prefix=f"{PROG}: ")
    base = configuration.base_body()
    with progress.listening(line) if line is not None else contextlib.nullcontext():
        results, floating, failures, written = _plan_runs(problem, runs, costs, out_dir, line, base)
    if results and not args.no_plots:
        if line is not None:
            line.note("drawing figures ...")
        written += _draw(results, floating, timings, out_dir, _footnote(configuration), base and base.mass)
    if results:
        labels = [label for label, plans in results.items() for _ in plans]
        every = [plan for plans in results.values() for plan in plans.values()]
        print(format_table(every, labels))
        limits = format_limit_usage(every, limit_usage)
        if limits:
            print("\n" + limits)
        if floating:
            print("\n" + format_free_floating(floating, base))
        print(f"\nwrote {len(written)} files to {out_dir} in {time.perf_counter() - started:.1f} s")
    if failures:
        _report_failures(failures, bool(results))
        return 1
    return 0


def main(argv=None) -> int:
    """Console entry point; returns the exit status (never raises, never prints a traceback)."""
    try:
        return run(sys.argv[1:] if argv is None else list(argv))
    except UsageError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help / --version from argparse
        return exc.code if isinstance(exc.code, int) else 0
    except KeyboardInterrupt:
        print(f"{PROG}: error: interrupted", file=sys.stderr)
        return 130
    except PlanningError as exc:  # a request the core rejects before any method runs
        print(f"{PROG}: error: planning failed ({exc.code}): {_one_line(exc)}", file=sys.stderr)
        return 1
    except ValueError as exc:
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        return 1
    except OSError as exc:
        where = f": {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"{PROG}: error: {exc.strerror or _one_line(exc)}{where}", file=sys.stderr)
        return 1
    except Exception as exc:  # noqa: BLE001 - the promise is one line, never a traceback
        print(f"{PROG}: error: unexpected {type(exc).__name__}: {_one_line(exc)}", file=sys.stderr)
        return 1


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__

