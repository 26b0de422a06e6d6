"""base-reaction-plan with --urdf: the arm from a URDF beside the params file, and the limit-use table."""

from __future__ import annotations

import json

import pytest

from base_reaction_planner.cli import main as cli
from base_reaction_planner.core import checks
from base_reaction_planner.core.model.urdf import chain_from_urdf
from helpers.paths import ROOT

ARM_PARAMS = ROOT / "config" / "space_arm_7dof.yaml"
ARM_URDF = ROOT / "config" / "space_arm_7dof.urdf"


def test_the_space_arm_from_its_urdf(tmp_path, capsys):
    code = cli.main(["--config", str(ARM_PARAMS), "--urdf", str(ARM_URDF), "--method", "fixed", "--cost", "force",
                     "--no-plots", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0, out
    result = json.loads((tmp_path / "fixed_force.json").read_text())
    text = json.dumps(result)
    assert "wrist_roll_joint" in text and "shoulder_roll_joint" in text
    assert "limit use:" in out
    limit_section = out[out.index("limit use:"):]
    row = next(line for line in limit_section.splitlines() if line.startswith("fixed"))
    assert "shoulder_roll_joint" in row and len(row.split()) == 10  # method, cost, 4 x (fraction, joint)


def test_no_limit_table_for_the_report_arm(tmp_path, capsys):
    assert cli.main(["--method", "fixed", "--cost", "force", "--no-plots", "--out", str(tmp_path)]) == 0
    assert "limit use" not in capsys.readouterr().out


@pytest.mark.parametrize("args, words", [
    (["--urdf", "/nonexistent/arm.urdf"], ["--urdf: cannot read", "No such file"]),
    ([], ["robot.base_link is set", "robot_description is empty", "--urdf"]),
], ids=["missing_file", "params_file_needs_a_urdf"])
def test_urdf_errors_are_usage_errors(tmp_path, capsys, args, words):
    code = cli.main(["--config", str(ARM_PARAMS), *args, "--method", "fixed", "--no-plots", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2
    for word in words:
        assert word in err, (word, err)


def test_a_bad_urdf_is_a_usage_error_naming_the_element(tmp_path, capsys):
    bad = tmp_path / "bad.urdf"
    bad.write_text(ARM_URDF.read_text().replace('<mass value="24"/>', '<mass value="-24"/>', 1))
    code = cli.main(["--config", str(ARM_PARAMS), "--urdf", str(bad), "--no-plots", "--out", str(tmp_path)])
    assert code == 2 and "URDF link 'boom_1': negative mass -24" in capsys.readouterr().err


def test_limit_usage_reports_the_peak_fraction_and_joint():
    from helpers.space_arm import limited_plan

    plan = limited_plan("fixed")
    use = checks.limit_usage(plan)
    chain = plan.problem.chain
    fraction, joint = use["velocity"]
    j = chain.joint_names.index(joint)
    assert fraction == pytest.approx(abs(plan.velocities[:, j]).max() / chain.velocity_limits[j], rel=1e-12)
    assert fraction == pytest.approx(max(abs(plan.velocities).max(axis=0) / chain.velocity_limits), rel=1e-12)
    lo, hi = chain.lower_limits, chain.upper_limits
    f_pos, j_pos = use["position"]
    k = chain.joint_names.index(j_pos)
    assert f_pos == pytest.approx(abs(plan.positions[:, k] - (lo[k] + hi[k]) / 2).max() / ((hi[k] - lo[k]) / 2))
    unbounded = chain_from_urdf(ARM_URDF.read_text(), tip="end_effector")
    free = checks.limit_usage(type(plan)(**{**plan.__dict__, "problem": type(plan.problem)(
        **{**plan.problem.__dict__, "chain": unbounded})}))
    assert free["acceleration"] is None  # no acceleration limits in the URDF


def test_the_pose_task_from_the_command_line(tmp_path, capsys):
    """--task pose --goal-orientation on the space arm: the JSON carries the task, the table the orientation error."""
    from scipy.spatial.transform import Rotation

    from base_reaction_planner import parameters
    from base_reaction_planner.core.model.kinematics import end_effector_pose
    from helpers.cli_run import table_rows

    params = parameters.read_params_file(ARM_PARAMS, overrides={"robot_description": ARM_URDF.read_text()})
    start = end_effector_pose(parameters.build_chain(params), params["start_positions"])[:3, :3]
    goal = (Rotation.from_rotvec([0.0, 0.0, 0.2]) * Rotation.from_matrix(start)).as_quat()
    code = cli.main(["--config", str(ARM_PARAMS), "--urdf", str(ARM_URDF), "--method", "fixed,global", "--cost",
                     "force", "--task", "pose", "--goal-orientation", *map(str, goal), "--no-plots",
                     "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0, out
    for method in ("fixed", "global"):
        data = json.loads((tmp_path / f"{method}_force.json").read_text())
        assert data["task"] == "pose"
        assert abs(abs(sum(a * b for a, b in zip(data["goal_orientation"], goal))) - 1.0) < 1e-12
        assert data["summary"]["max_orientation_error"] <= 1e-9
    rows = {row[0]: row for row in table_rows(out)}
    header = cli.COLUMNS.index(("rot err[rad]", ">"))
    assert float(rows["global"][header]) <= 1e-9
    assert float(rows["global"][6].split()[0]) < float(rows["fixed"][6].split()[0])  # J: global below fixed


@pytest.mark.parametrize("args, code, words", [
    (["--goal-orientation", "0", "0", "0", "1"], 2, ["--goal-orientation turns the tool", "--task pose"]),
    (["--task", "pose", "--goal-orientation", "0", "0", "0.5", "0.5"], 1, ["invalid_request", "not a unit quaternion"]),
    (["--task", "spin"], 2, ["--task", "invalid choice"]),
], ids=["orientation_without_pose", "not_a_unit_quaternion", "unknown_task"])
def test_pose_flag_errors(tmp_path, capsys, args, code, words):
    got = cli.main(["--config", str(ARM_PARAMS), "--urdf", str(ARM_URDF), "--method", "fixed", "--no-plots",
                    "--out", str(tmp_path), *args])
    err = capsys.readouterr().err
    assert got == code, err
    for word in words:
        assert word in err, (word, err)


def test_pose_on_the_report_arm_fails_with_the_reason(tmp_path, capsys):
    code = cli.main(["--task", "pose", "--method", "fixed", "--no-plots", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1 and "invalid_request" in err and "at least 6 joints" in err


def test_figure_9_of_a_pose_plan_draws_the_pose_tasks_redundant_joint():
    """The pose task leaves one redundant joint of the four listed (the shoulder yaw): Figure 9 draws it alone."""
    from base_reaction_planner.cli import figures
    from helpers.space_arm import arm_plan

    fig = figures.figure9(arm_plan("hold", "fixed", "combined"))
    assert [line.get_label() for line in fig.axes[0].get_lines()] == ["q2 (shoulder_yaw_joint), Case 3"]
    assert "q2 of Case 3" in fig.axes[0].get_title()
