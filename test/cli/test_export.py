"""JSON and CSV export of a Plan: exact shape, values equal to the Plan's arrays, round trips."""

from __future__ import annotations

import csv
import dataclasses
import json
import math

import numpy as np
import pytest

from base_reaction_planner import parameters
from base_reaction_planner.cli import export
from base_reaction_planner.core import planner
from base_reaction_planner.core import problem as problem_module
from base_reaction_planner.core.settings import PlannerSettings
from helpers.paths import ROOT

TOP_KEYS = {
    "joint_names", "base_frame", "points", "base_wrench", "start_positions", "goal", "duration",
    "max_acceleration", "method", "cost", "timing", "summary", "executable", "notes", "weights", "jumps",
    "task", "goal_orientation", "max_angular_acceleration", "momentum", "free_floating",
}
POINT_KEYS = {"t", "positions", "velocities", "accelerations"}
WRENCH_KEYS = {"t", "force", "torque"}
JUMP_KEYS = {"t", "velocity_before", "velocity_after", "impulse_force", "impulse_moment"}
MOMENTUM_KEYS = {"t", "linear", "angular"}


def _problem(time_step=None):
    params = parameters.read_params_file(ROOT / "config" / "nasa_4dof.yaml")
    return problem_module.PlanningProblem(
        parameters.build_chain(params), params["start_positions"], params["goal"], params["duration"],
        params["max_acceleration"], tuple(params["robot.redundant_joints"]), parameters.build_settings(params, time_step))


@pytest.fixture(scope="module")
def fixed_plan():
    return planner.plan(_problem(), "fixed", "force")


@pytest.fixture(scope="module")
def report_plan():
    """The report's per-step method with a coarse step (0.5 s) to keep it quick; its q̇_r jumps."""
    return planner.plan(_problem(time_step=0.5), "report", "force")


@pytest.fixture(params=["fixed", "report"])
def any_plan(request, fixed_plan, report_plan):
    return fixed_plan if request.param == "fixed" else report_plan


def test_json_has_exactly_the_specified_keys(any_plan):
    data = export.plan_to_dict(any_plan)
    assert set(data) == TOP_KEYS
    assert all(set(p) == POINT_KEYS for p in data["points"])
    assert all(set(w) == WRENCH_KEYS for w in data["base_wrench"])
    assert all(set(j) == JUMP_KEYS for j in data["jumps"])
    assert all(set(p) == MOMENTUM_KEYS for p in data["momentum"])
    assert data["free_floating"] is None  # no base body given
    assert set(data["weights"]) == {"force", "moment", "momentum"}
    assert set(data["summary"]) == set(any_plan.summary.as_dict())


def test_json_per_sample_lengths(any_plan):
    data = export.plan_to_dict(any_plan)
    n, m = any_plan.time.size, len(any_plan.joint_names)
    assert len(data["points"]) == n and len(data["base_wrench"]) == n
    for point in data["points"]:
        assert len(point["positions"]) == m and len(point["velocities"]) == m and len(point["accelerations"]) == m
    for wrench in data["base_wrench"]:
        assert len(wrench["force"]) == 3 and len(wrench["torque"]) == 3
    assert len(data["start_positions"]) == m and len(data["goal"]) == 3


def test_json_values_equal_the_plan(any_plan):
    plan = any_plan
    data = export.plan_to_dict(plan)
    t = np.array([p["t"] for p in data["points"]])
    np.testing.assert_array_equal(t, plan.time)
    assert np.all(np.diff(t) > 0.0), "sample times must be strictly increasing"
    np.testing.assert_array_equal([p["positions"] for p in data["points"]], plan.positions)
    np.testing.assert_array_equal([p["velocities"] for p in data["points"]], plan.velocities)
    np.testing.assert_array_equal([p["accelerations"] for p in data["points"]], plan.accelerations)
    np.testing.assert_array_equal([w["t"] for w in data["base_wrench"]], plan.time)
    np.testing.assert_array_equal([w["force"] for w in data["base_wrench"]], plan.base_force)
    np.testing.assert_array_equal([w["torque"] for w in data["base_wrench"]], plan.base_moment)
    assert data["joint_names"] == list(plan.joint_names)
    assert data["base_frame"] == plan.base_frame == "base_link"
    np.testing.assert_array_equal(data["start_positions"], plan.problem.start_positions)
    np.testing.assert_array_equal(data["goal"], plan.problem.goal)
    assert data["duration"] == plan.problem.duration and data["max_acceleration"] == plan.problem.max_acceleration
    assert (data["method"], data["cost"], data["executable"]) == (plan.method, plan.cost, plan.executable)
    assert data["notes"] == list(plan.notes)
    assert data["weights"] == {"force": plan.weights.force, "moment": plan.weights.moment,
                               "momentum": plan.weights.momentum}
    assert data["summary"] == plan.summary.as_dict()


def test_json_jumps_equal_the_plan(report_plan, fixed_plan):
    # The report's method re-chooses q̇_r at every step start: its plan is not executable and has jumps.
    assert not report_plan.executable and len(report_plan.jumps) > 0
    data = export.plan_to_dict(report_plan)
    assert len(data["jumps"]) == len(report_plan.jumps)
    for entry, jump in zip(data["jumps"], report_plan.jumps):
        assert entry["t"] == jump.time
        np.testing.assert_array_equal(entry["velocity_before"], jump.velocity_before)
        np.testing.assert_array_equal(entry["velocity_after"], jump.velocity_after)
        np.testing.assert_array_equal(entry["impulse_force"], jump.impulse_force)
        np.testing.assert_array_equal(entry["impulse_moment"], jump.impulse_moment)
    assert export.plan_to_dict(fixed_plan)["jumps"] == []


def test_json_is_plain_types_only(any_plan):
    def walk(value):
        if isinstance(value, dict):
            assert all(isinstance(k, str) for k in value)
            for v in value.values():
                walk(v)
        elif isinstance(value, list):
            for v in value:
                walk(v)
        else:
            assert value is None or type(value) in (str, int, float, bool), type(value)
            if type(value) is float:
                assert math.isfinite(value)

    walk(export.plan_to_dict(any_plan))


def test_write_json_round_trips_strict_json(tmp_path, any_plan):
    path = export.write_json(any_plan, tmp_path / "plan.json")
    text = path.read_text()
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text) == export.plan_to_dict(any_plan)


def test_non_finite_values_become_null(tmp_path, fixed_plan):
    force = fixed_plan.base_force.copy()
    force[3, 1] = np.nan
    bad = dataclasses.replace(fixed_plan, base_force=force)
    data = export.plan_to_dict(bad)
    assert data["base_wrench"][3]["force"][1] is None
    assert data["base_wrench"][3]["force"][0] == fixed_plan.base_force[3, 0]
    json.loads(export.write_json(bad, tmp_path / "bad.json").read_text())  # strict JSON still


def _read_csv(path):
    with open(path, newline="") as stream:
        rows = list(csv.reader(stream))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


def test_csv_header_names_and_units(tmp_path, fixed_plan):
    header, _ = _read_csv(export.write_csv(fixed_plan, tmp_path / "plan.csv"))
    names = fixed_plan.joint_names
    m = len(names)
    assert len(header) == 1 + 3 * m + 3 + 3 + 3 + 3 + 2 + 3 + 3 + 2
    assert header[0] == "t[s]"
    assert header[1:1 + m] == [f"q_{n}[rad]" for n in names]
    assert header[1 + m:1 + 2 * m] == [f"qd_{n}[rad/s]" for n in names]
    assert header[1 + 2 * m:1 + 3 * m] == [f"qdd_{n}[rad/s^2]" for n in names]
    assert header[1 + 3 * m:] == [
        "ee_x[m]", "ee_y[m]", "ee_z[m]", "target_x[m]", "target_y[m]", "target_z[m]",
        "F0_x[N]", "F0_y[N]", "F0_z[N]", "N0_x[N m]", "N0_y[N m]", "N0_z[N m]", "|F0|[N]", "|N0|[N m]",
        "P_x[N s]", "P_y[N s]", "P_z[N s]", "L_x[N m s]", "L_y[N m s]", "L_z[N m s]", "|P|[N s]", "|L|[N m s]",
    ]
    assert len(set(header)) == len(header)


def test_csv_round_trips_to_the_plan(tmp_path, any_plan):
    plan = any_plan
    header, table = _read_csv(export.write_csv(plan, tmp_path / "plan.csv"))
    m = len(plan.joint_names)
    assert table.shape == (plan.time.size, len(header))
    col = iter(range(table.shape[1]))

    def take(width):
        idx = [next(col) for _ in range(width)]
        return table[:, idx]

    tol = dict(rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(take(1)[:, 0], plan.time, **tol)
    np.testing.assert_allclose(take(m), plan.positions, **tol)
    np.testing.assert_allclose(take(m), plan.velocities, **tol)
    np.testing.assert_allclose(take(m), plan.accelerations, **tol)
    np.testing.assert_allclose(take(3), plan.ee_position, **tol)
    np.testing.assert_allclose(take(3), plan.ee_target, **tol)
    force, moment = take(3), take(3)
    np.testing.assert_allclose(force, plan.base_force, **tol)
    np.testing.assert_allclose(moment, plan.base_moment, **tol)
    np.testing.assert_allclose(take(1)[:, 0], np.linalg.norm(plan.base_force, axis=1), **tol)
    np.testing.assert_allclose(take(1)[:, 0], np.linalg.norm(plan.base_moment, axis=1), **tol)
    np.testing.assert_allclose(take(3), plan.linear_momentum, **tol)
    np.testing.assert_allclose(take(3), plan.angular_momentum, **tol)
    np.testing.assert_allclose(take(1)[:, 0], np.linalg.norm(plan.linear_momentum, axis=1), **tol)
    np.testing.assert_allclose(take(1)[:, 0], np.linalg.norm(plan.angular_momentum, axis=1), **tol)
    assert np.all(np.diff(table[:, 0]) > 0.0)


def test_csv_prismatic_joint_units(tmp_path):
    from helpers.chains import seven_dof_chain

    chain = seven_dof_chain()
    q0 = np.full(7, 0.3)
    start = problem_module.PlanningProblem(chain, q0, np.zeros(3), 1.0, 2.0, tuple(chain.joint_names[:4])).start_point
    start = np.ravel(start)
    prob = problem_module.PlanningProblem(chain, q0, start + [0.05, -0.05, 0.05], 1.0, 2.0,
                                          tuple(chain.joint_names[:4]),
                                          PlannerSettings(sample_period=0.05))
    plan = planner.plan(prob, "fixed", "force")
    header, table = _read_csv(export.write_csv(plan, tmp_path / "seven.csv"))
    assert "q_joint_4[m]" in header and "qd_joint_4[m/s]" in header and "qdd_joint_4[m/s^2]" in header
    assert "q_joint_3[rad]" in header
    np.testing.assert_allclose(table[:, header.index("q_joint_4[m]")], plan.positions[:, 3], rtol=0, atol=1e-12)



def test_a_pose_plan_exports_its_task_and_the_tool_orientations(tmp_path):
    """Task pose: JSON says which task and goal orientation; the CSV's quaternion columns are the tool's
    orientation from FK (reached) and the path's (commanded), equal up to the tracking error."""
    from scipy.spatial.transform import Rotation

    from base_reaction_planner.core.model import kinematics as kin
    from helpers.chains import seven_dof_chain

    chain = seven_dof_chain()
    q0 = np.full(7, 0.3)
    start = kin.end_effector_pose(chain, q0)
    goal = Rotation.from_rotvec([0.0, 0.2, 0.1]) * Rotation.from_matrix(start[:3, :3])
    prob = problem_module.PlanningProblem(chain, q0, start[:3, 3] + [0.05, -0.05, 0.05], 1.0, 2.0,
                                          ("joint_2",), PlannerSettings(sample_period=0.05),
                                          task="pose", goal_orientation=goal.as_quat(), max_angular_acceleration=2.0)
    plan = planner.plan(prob, "fixed", "force")
    data = export.plan_to_dict(plan)
    assert data["task"] == "pose" and data["max_angular_acceleration"] == prob.max_angular_acceleration
    quat = np.array(data["goal_orientation"])
    assert quat[3] >= 0 and abs(abs(quat @ goal.as_quat()) - 1.0) < 1e-12  # the same rotation
    header, table = _read_csv(export.write_csv(plan, tmp_path / "pose.csv"))
    names = [f"{who}_q{a}" for who in ("ee", "target") for a in "xyzw"]
    assert header[-8:] == names
    reached = table[:, [header.index(n) for n in names[:4]]]
    commanded = table[:, [header.index(n) for n in names[4:]]]
    fk = Rotation.from_matrix(kin.end_effector_pose(chain, plan.positions)[:, :3, :3])
    assert np.all(np.abs(np.sum(reached * fk.as_quat(), axis=1)) > 1 - 1e-12)
    np.testing.assert_allclose(reached, commanded, rtol=0, atol=1e-9)
    np.testing.assert_allclose(commanded[-1], quat, rtol=0, atol=1e-12)
    assert export.plan_to_dict(planner.plan(_problem(), "fixed", "force"))["goal_orientation"] is None


def test_a_free_floating_prediction_is_exported(tmp_path, fixed_plan):
    """JSON: the prediction's series and figures; CSV: the base pose and the tool in inertial space per sample."""
    import json

    from base_reaction_planner.core.spacecraft.base_body import BaseBody
    from base_reaction_planner.core.spacecraft.free_floating import predict

    base = BaseBody(50.0, [0.0, 0.0, -0.3], [5.0, 0.0, 0.0, 5.0, 0.0, 4.0])
    motion = predict(fixed_plan, base)
    data = json.loads(export.write_json(fixed_plan, tmp_path / "plan.json", motion, base).read_text())
    ff = data["free_floating"]
    assert ff["attitude_change"] == pytest.approx(motion.attitude_change[0], rel=1e-15)
    assert ff["goal_miss"] == pytest.approx(motion.goal_miss, rel=1e-15) and ff["goal_miss"] > 0.0
    np.testing.assert_allclose(ff["tool_position"], motion.tool_position, rtol=0, atol=1e-15)
    assert ff["base"]["mass"] == 50.0 and len(ff["base_orientation"]) == fixed_plan.time.size
    header, table = _read_csv(export.write_csv(fixed_plan, tmp_path / "plan.csv", motion))
    start = header.index("base_x[m]")
    assert header[start:] == ["base_x[m]", "base_y[m]", "base_z[m]", "base_qx", "base_qy", "base_qz", "base_qw",
                              "tool_x[m]", "tool_y[m]", "tool_z[m]"]
    np.testing.assert_allclose(table[:, start:start + 3], motion.base_position, rtol=0, atol=1e-15)
    np.testing.assert_allclose(table[:, -3:], motion.tool_position, rtol=0, atol=1e-15)


def test_json_of_a_momentum_plan_carries_its_weight_and_integral():
    from base_reaction_planner.core import planner
    from helpers.planning_fixtures import report_problem

    plan = planner.plan(report_problem(), "pinv", "momentum")
    data = export.plan_to_dict(plan)
    assert data["cost"] == "momentum" and data["weights"] == {"force": 0.0, "moment": 0.0, "momentum": 1.0}
    assert data["summary"]["cost_integral"] == data["summary"]["cost_integrals"]["momentum"] > 0.0
