"""The ``base-reaction-plan`` command line: outputs, the summary table, and one-line errors.

Most runs use the quick ``fixed`` baseline (and ``local``); the report's own
method is slow and is left to the full run.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import subprocess
import sys

import pytest

from base_reaction_planner import parameters
from base_reaction_planner.cli import main as cli
from base_reaction_planner.core import cost, planner
from base_reaction_planner.core.errors import InvalidRequest
from helpers.cli_run import assert_one_line_error, run_cli, table_rows
from helpers.paths import ROOT  # noqa: E402

REPO = ROOT
CONFIG = REPO / "config" / "nasa_4dof.yaml"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
FAR_GOAL = ["--goal", "5", "0", "0", "--max-acceleration", "50"]  # 4.5 m from the shoulder, reach is 2 m


# --- successful runs ------------------------------------------------------------------------


def test_fixed_force_writes_the_files_and_a_table_row(tmp_path, capsys):
    code, out, err = run_cli(capsys, "--method", "fixed", "--cost", "force", "--out", tmp_path, "--no-plots")
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith(".")) == [
        "fixed_force.csv", "fixed_force.json"]
    data = json.loads((tmp_path / "fixed_force.json").read_text())
    assert (data["method"], data["cost"]) == ("fixed", "force")
    rows = table_rows(out)
    assert len(rows) == 1
    row = rows[0]
    assert row[:2] == ["fixed", "force"]
    assert len(row) == len(cli.COLUMNS)
    # The row reports the run's own numbers (same as its JSON summary).
    assert float(row[2]) == pytest.approx(data["summary"]["peak_force"], rel=1e-3)
    assert float(row[4]) == pytest.approx(data["summary"]["peak_moment"], rel=1e-3)
    assert row[-1] == "yes"  # the fixed baseline is continuous, executable
    assert row[cli.COLUMNS.index(("impulses", ">"))] == "0"  # and has no velocity jumps
    assert float(row[cli.COLUMNS.index(("peak|L|[Nms]", ">"))]) == pytest.approx(
        data["summary"]["peak_angular_momentum"], rel=1e-3)


def test_the_momentum_cost_is_planned_where_offered_and_refused_with_the_reason_elsewhere(tmp_path, capsys):
    code, out, err = run_cli(capsys, "--method", "fixed,local,report", "--cost", "momentum", "--out", tmp_path,
                             "--no-plots")
    assert code == 1  # report refuses the momentum case; fixed answers it, local minimises it per step
    assert [r[:2] for r in table_rows(out)] == [["fixed", "momentum"], ["local", "momentum"]]
    data = json.loads((tmp_path / "fixed_momentum.json").read_text())
    assert data["summary"]["cost_integral"] == data["summary"]["cost_integrals"]["momentum"]
    row = next(r for r in table_rows(out) if r[:2] == ["fixed", "momentum"])
    assert row[cli.COLUMNS.index(("int B dt", ">"))].endswith("N^2 m^2 s^3")
    assert "report (cost momentum)" in err and "cost 'momentum' is not offered by method 'report'" in err
    assert not (tmp_path / "report_momentum.json").exists()


def test_flags_reach_the_plan(tmp_path, capsys):
    goal = [1.3, -0.3, 0.3]
    code, _, err = run_cli(capsys, "--method", "fixed", "--cost", "combined", "--out", tmp_path, "--no-plots",
                           "--duration", "1.5", "--max-acceleration", "4", "--goal", *goal,
                           "--start-positions", 0.0, 0.37183426, -1.10714872, 2.1639961)
    assert code == 0, err
    data = json.loads((tmp_path / "fixed_combined.json").read_text())
    assert data["duration"] == 1.5 and data["max_acceleration"] == 4.0
    assert data["goal"] == goal
    assert data["points"][-1]["t"] == pytest.approx(1.5)
    # The fixed baseline's motion does not depend on the cost, so with eq. (39)'s weights
    # w1 = 1/mean|F0|^2, w2 = 1/mean|N0|^2 its combined integral is exactly 2 T.
    assert data["summary"]["cost_integral"] == pytest.approx(2 * 1.5, rel=1e-9)
    # The plan ends at the goal.
    csv_last = (tmp_path / "fixed_combined.csv").read_text().strip().splitlines()[-1].split(",")
    m = len(data["joint_names"])
    ee = [float(x) for x in csv_last[1 + 3 * m:4 + 3 * m]]
    assert ee == pytest.approx(goal, abs=1e-9)


def test_negative_numbers_in_exponent_form_are_values(tmp_path, capsys):
    code, _, err = run_cli(capsys, "--method", "fixed", "--cost", "force", "--out", tmp_path, "--no-plots",
                           "--goal", "1.2", "-5e-1", "2e-1")
    assert code == 0, err
    assert json.loads((tmp_path / "fixed_force.json").read_text())["goal"] == [1.2, -0.5, 0.2]


@pytest.fixture(scope="module")
def figures_run(tmp_path_factory):
    """One run with plots: the baseline fixed and the optimising local method, all three cases."""
    out_dir = tmp_path_factory.mktemp("figs")
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = cli.main(["--method", "fixed,local", "--out", str(out_dir)])
    return code, stdout.getvalue(), stderr.getvalue(), out_dir


def test_figures_are_valid_non_trivial_pngs(figures_run):
    code, out, err, out_dir = figures_run
    assert code == 0, err
    pngs = sorted(out_dir.glob("*.png"))
    expected = {f"fig{n}_{name}_local.png" for n, name in
                ((4, "base_force"), (5, "base_moment"), (6, "ee_x"), (7, "ee_y"), (8, "ee_z"), (9, "q1_case3"))}
    expected |= {f"{kind}_{case}.png" for kind in ("compare_methods", "momentum") for case in ("force", "moment",
                                                                                                "combined")}
    assert {p.name for p in pngs} == expected
    for png in pngs:
        blob = png.read_bytes()
        assert blob[:8] == PNG_MAGIC, png
        assert len(blob) > 20_000, f"{png.name} is only {len(blob)} bytes"
        width, height = int.from_bytes(blob[16:20], "big"), int.from_bytes(blob[20:24], "big")
        assert width >= 800 and height >= 400


def test_all_cases_run_gives_one_row_and_two_files_per_run(figures_run):
    code, out, err, out_dir = figures_run
    assert code == 0, err
    rows = table_rows(out)
    assert [r[:2] for r in rows] == [[m, c] for m in ("fixed", "local") for c in cost.WRENCH_COSTS]
    for method, case in ((m, c) for m in ("fixed", "local") for c in cost.WRENCH_COSTS):
        assert (out_dir / f"{method}_{case}.csv").is_file()
        assert (out_dir / f"{method}_{case}.json").is_file()


def test_default_methods_are_the_planners(monkeypatch, tmp_path, capsys):
    """Without --method every method of planner.METHODS is planned (stubbed here: the list, not the maths)."""
    seen = []

    def fake_plan_cases(problem, method, cases):
        seen.append(method)
        raise InvalidRequest("stub")

    monkeypatch.setattr(planner, "plan_cases", fake_plan_cases)
    code, _, err = run_cli(capsys, "--out", tmp_path, "--no-plots")
    assert seen == list(planner.METHODS)
    assert code == 1
    assert_one_line_error(err)


def test_default_config_is_found():
    path = cli.default_config_path()
    assert path is not None and path.name == "nasa_4dof.yaml" and path.is_file()
    assert parameters.read_params_file(path)["robot.joint_names"] == ["joint_1", "joint_2", "joint_3", "joint_4"]


def test_help_exits_zero(capsys):
    code, out, _ = run_cli(capsys, "--help")
    assert code == 0 and "--start-positions" in out


# --- errors: one line on stderr, exit 2 for usage/config, 1 for planning --------------------


def test_goal_out_of_reach_is_a_planning_error(tmp_path, capsys):
    code, out, err = run_cli(capsys, "--method", "fixed", "--cost", "force", "--out", tmp_path, *FAR_GOAL)
    assert code == 1
    line = assert_one_line_error(err)
    assert "planning failed (goal_unreachable): goal (5, 0, 0) m is out of reach" in line, line
    assert "2.5 m beyond" in line
    assert out == ""


def test_goal_out_of_reach_for_several_methods_is_still_one_line(tmp_path, capsys):
    """with the default acceleration this was INFEASIBLE_TIMING; the reach check comes first."""
    code, _, err = run_cli(capsys, "--method", "fixed,local", "--cost", "force", "--out", tmp_path,
                           "--goal", "5", "0", "0")
    assert code == 1
    line = assert_one_line_error(err)
    assert "goal_unreachable" in line and "infeasible_timing" not in line, line


def test_a_line_that_leaves_the_workspace_is_goal_unreachable_for_the_method(tmp_path, capsys):
    """Inside the outer reach bound, but ``fixed`` (q₁ held) cannot follow the line to its end."""
    code, _, err = run_cli(capsys, "--method", "fixed", "--cost", "force", "--out", tmp_path,
                           "--goal", "1.62", "0.98", "0.5", "--max-acceleration", "10")
    assert code == 1
    line = assert_one_line_error(err)
    assert "(goal_unreachable)" in line and "inverse kinematics" in line, line


def test_goal_at_the_report_start_point_plans_without_a_warning(tmp_path, capsys):
    """a numpy divide-by-zero warning and 'error: SVD did not converge'."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code, out, err = run_cli(capsys, "--method", "fixed,local,pinv", "--cost", "force", "--no-plots",
                                 "--out", tmp_path, "--goal", "1.5", "0.5", "0.5")
    assert code == 0, err
    assert err == ""
    assert [row[:2] for row in table_rows(out)] == [["fixed", "force"], ["local", "force"], ["pinv", "force"]]


def test_goal_at_the_start_is_the_at_rest_plan(tmp_path, capsys):
    from base_reaction_planner.core.model import kinematics, reference_arm

    start = kinematics.forward_kinematics(reference_arm.nasa_4dof(), reference_arm.START_POSITIONS)
    code, out, err = run_cli(capsys, "--method", "global", "--cost", "combined", "--no-plots", "--out", tmp_path,
                             "--goal", *[repr(float(x)) for x in start])
    assert code == 0, err
    row = table_rows(out)[0]
    assert row[:3] == ["global", "combined", "0"], row
    data = json.loads((tmp_path / "global_combined.json").read_text())
    assert any("zero-length motion" in note for note in data["notes"]), data.get("notes")


@pytest.mark.parametrize("flag", [False, True], ids=["default_bound", "--max-acceleration"])
def test_an_unreached_acceleration_bound_is_noted_only_when_given_as_a_flag(tmp_path, capsys, flag):
    extra = ("--max-acceleration", "2") if flag else ()
    code, _, err = run_cli(capsys, "--method", "fixed", "--cost", "force", "--no-plots", "--out", tmp_path,
                           "--duration", "3", *extra)
    assert code == 0, err
    notes = json.loads((tmp_path / "fixed_force.json").read_text())["notes"]
    assert any(note.startswith("max_acceleration 2 m/s^2 is not reached") for note in notes) is flag, notes


def test_wrong_count_of_start_positions(tmp_path, capsys):
    code, _, err = run_cli(capsys, "--method", "fixed", "--out", tmp_path, "--start-positions", 0.1, 0.2, 0.3)
    assert code == 2
    line = assert_one_line_error(err)
    assert "--start-positions" in line and "4 values" in line and "got 3" in line


def test_unknown_cost_lists_the_known_ones(tmp_path, capsys):
    code, _, err = run_cli(capsys, "--cost", "bogus", "--out", tmp_path)
    assert code == 2
    line = assert_one_line_error(err)
    assert "'bogus'" in line
    assert all(case in line for case in cost.COST_CASES)


def test_unknown_method_lists_the_known_ones(tmp_path, capsys):
    code, _, err = run_cli(capsys, "--method", "fixed,teleport", "--out", tmp_path)
    assert code == 2
    line = assert_one_line_error(err)
    assert "'teleport'" in line
    assert all(method in line for method in planner.METHODS)


def test_unknown_key_in_config(tmp_path, capsys):
    text = CONFIG.read_text().replace("    duration: 2.0", "    duration: 2.0\n    durration: 3.0")
    assert "durration" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    code, _, err = run_cli(capsys, "--config", bad, "--method", "fixed", "--out", tmp_path / "out")
    assert code == 2
    line = assert_one_line_error(err)
    assert "durration" in line


def test_missing_config_file(tmp_path, capsys):
    code, _, err = run_cli(capsys, "--config", tmp_path / "nope.yaml", "--out", tmp_path)
    assert code == 2
    assert "nope.yaml" in assert_one_line_error(err)


@pytest.mark.parametrize("flag,values", [
    ("--duration", ["nan"]),
    ("--duration", ["inf"]),
    ("--max-acceleration", ["nan"]),
    ("--time-step", ["nan"]),
    ("--goal", ["1.2", "nan", "0.2"]),
    ("--goal", ["1.2", "-inf", "0.2"]),
    ("--start-positions", ["0", "nan", "0", "0"]),
])
def test_non_finite_numbers(tmp_path, capsys, flag, values):
    code, _, err = run_cli(capsys, "--method", "fixed", "--out", tmp_path, flag, *values)
    assert code in (1, 2)
    line = assert_one_line_error(err)
    assert flag in line and "finite" in line


@pytest.mark.parametrize("flag,value", [("--duration", "-1"), ("--time-step", "0"), ("--max-acceleration", "0")])
def test_non_positive_numbers(tmp_path, capsys, flag, value):
    code, _, err = run_cli(capsys, "--method", "fixed", "--out", tmp_path, flag, value)
    assert code == 2
    assert flag in assert_one_line_error(err)


def test_not_a_number(tmp_path, capsys):
    code, _, err = run_cli(capsys, "--duration", "two", "--out", tmp_path)
    assert code == 2
    assert "--duration" in assert_one_line_error(err)


def test_unwritable_out(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    code, out, err = run_cli(capsys, "--method", "fixed", "--cost", "force", "--out", blocker / "sub")
    assert code == 2
    line = assert_one_line_error(err)
    assert "output folder" in line and "a_file" in line
    assert out == ""


def test_unexpected_exception_is_one_line(monkeypatch, tmp_path, capsys):
    def boom(*args, **kwargs):
        raise RuntimeError("something\nbroke")

    monkeypatch.setattr(planner, "plan", boom)
    code, _, err = run_cli(capsys, "--method", "fixed", "--cost", "force", "--out", tmp_path)
    assert code == 1
    line = assert_one_line_error(err)
    assert "RuntimeError" in line and "something broke" in line


def test_module_run_has_no_traceback_path(tmp_path):
    """``python -m base_reaction_planner.cli``: a planning failure exits 1 with one line, no traceback."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run(
        [sys.executable, "-m", "base_reaction_planner.cli", "--method", "fixed", "--cost", "force",
         "--out", str(tmp_path), *FAR_GOAL],
        capture_output=True, text=True, timeout=120, cwd=tmp_path, env=env,
    )
    assert proc.returncode == 1, proc.stderr
    assert_one_line_error(proc.stderr)
    assert proc.stdout == ""


def test_table_formats_non_finite_as_dash():
    assert cli._fmt(math.nan) == "-" and cli._fmt(math.inf) == "-" and cli._fmt(1.5) == "1.5"
