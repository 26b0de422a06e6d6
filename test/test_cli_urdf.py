"""base-reaction-plan with --urdf: the arm from a URDF beside the params file, and the limit-use table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from base_reaction_planner import cli
from base_reaction_planner.core import planner
from base_reaction_planner.core.model.urdf import chain_from_urdf

ROOT = Path(__file__).resolve().parents[1]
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
    from test_core_space_arm import limited_plan

    plan = limited_plan("fixed")
    use = planner.limit_usage(plan)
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
    free = planner.limit_usage(type(plan)(**{**plan.__dict__, "problem": type(plan.problem)(
        **{**plan.problem.__dict__, "chain": unbounded})}))
    assert free["acceleration"] is None  # no acceleration limits in the URDF
