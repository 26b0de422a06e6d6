"""The shipped 7-joint space arm (config/space_arm_7dof.urdf + .yaml): its design claims and its limits.

What these tests prove:

* The params file and URDF load through config as the node loads them: 7
  revolute joints, 4 redundant, acceleration limits from joint_limits.*.
* The design: 100–130 kg, every body's inertia physically realisable
  (triangle inequality), a default goal about 1 m away, |a|max a little above
  the cycloid's minimum, and a start away from singularities (cond(J_n) small
  along the whole default motion).
* ``fixed`` and ``pinv`` plan the default motion within every limit, with
  margin; ``global`` within every limit and no worse than ``fixed``, converged on
  the limits it rides; ``local`` within every limit (its steps bounded by them).
* Why the limits matter: with them removed, ``global`` reaches a much smaller
  ∫|F₀|² dt by whirling the wrist (speeds, accelerations) and loading the
  shoulder beyond what the arm can do; check_limits refuses that plan.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from base_reaction_planner.core import checks, planner
from base_reaction_planner.core.errors import JointLimitViolation
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model.chain import JointLimits
from base_reaction_planner.core.model.urdf import parse_urdf
from base_reaction_planner.core.timing.cycloid import CycloidProfile
from helpers.space_arm import CHAIN, PARAMS, URDF, limited_plan, problem

QUANTITIES = (("velocity", "velocities", "velocity_limits"), ("acceleration", "accelerations", "acceleration_limits"),
              ("effort", "joint_efforts", "effort_limits"))


def without_limits(chain):
    return dataclasses.replace(chain, links=tuple(dataclasses.replace(link, limits=JointLimits())
                                                  for link in chain.links))


def usage(plan, chain=CHAIN) -> dict[str, np.ndarray]:
    """Per quantity, each joint's peak |value| as a fraction of its limit."""
    return {q: np.max(np.abs(getattr(plan, field)), axis=0) / getattr(chain, limits) for q, field, limits in QUANTITIES}


# --- the design --------------------------------------------------------------------------------


def test_the_arm_loads_as_the_node_loads_it():
    assert CHAIN.dof == 7 and all(CHAIN.is_revolute) and CHAIN.base_frame == "base_link"
    assert len(PARAMS["robot.redundant_joints"]) == 4
    np.testing.assert_array_equal(CHAIN.acceleration_limits, [1.5, 1.5, 1.5, 1.5, 2.0, 2.0, 3.0])
    assert np.all(np.isfinite(CHAIN.velocity_limits)) and np.all(np.isfinite(CHAIN.effort_limits))


def test_masses_and_inertias_are_plausible():
    assert 100.0 <= CHAIN.total_mass <= 130.0
    for link in parse_urdf(URDF).links.values():
        if link.inertial.mass == 0.0:
            continue
        a, b, c = np.linalg.eigvalsh(link.inertial.inertia)
        assert a > 0 and a + b >= c * (1 - 1e-9), link.name  # a real rigid body
    wrist_roll = CHAIN.links[-1]
    axial = wrist_roll.axis @ CHAIN.inertias[-1] @ wrist_roll.axis
    assert axial < 0.05  # light about its own axis: the joint a moment optimum would spin


def test_the_default_motion():
    start = kin.forward_kinematics(CHAIN, PARAMS["start_positions"])
    distance = float(np.linalg.norm(np.asarray(PARAMS["goal"]) - start))
    assert 0.9 <= distance <= 1.1
    assert np.linalg.norm(start) > 2.0  # well out from the base: about 4 m reach
    low = 4 * np.pi * distance / (2.2018 * PARAMS["duration"] ** 2)  # max of sqrt(1 - c^2)(2 + c) is 2.2018
    assert 1.1 * low <= PARAMS["max_acceleration"] <= 1.4 * low
    CycloidProfile.solve(PARAMS["duration"], distance, PARAMS["max_acceleration"], "upper")  # feasible


def test_the_start_is_far_from_singularities_along_the_motion():
    plan = limited_plan("fixed")
    split = plan.problem.split()
    jn = kin.jacobian(CHAIN, plan.positions)[:, :, list(split.nonredundant)]
    assert np.max(np.linalg.cond(jn)) < 5.0


# --- limits ------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["fixed", "pinv"])
def test_fixed_and_pinv_keep_within_every_limit_with_margin(method):
    plan = limited_plan(method)
    assert plan.executable
    for quantity, fraction in usage(plan).items():
        assert np.max(fraction) < 0.7, (method, quantity, fraction)
    assert np.all(plan.positions > CHAIN.lower_limits) and np.all(plan.positions < CHAIN.upper_limits)


def test_global_keeps_within_every_limit_and_is_no_worse_than_fixed():
    plan = limited_plan("global")
    for quantity, fraction in usage(plan).items():
        assert np.max(fraction) <= 1.0, (quantity, fraction)
    assert plan.summary.cost_integral <= limited_plan("fixed").summary.cost_integral * (1 + 1e-9)


@pytest.mark.parametrize("cost", ["force", "moment"])
def test_global_converges_to_an_optimum_on_its_limits(cost):
    """J converged between refinement levels, every limit holding, the optimum on a limit."""
    plan = limited_plan("global") if cost == "force" else planner.plan(problem(), "global", cost)
    notes = " | ".join(plan.notes)
    assert "not converged" not in notes and "found no motion" not in notes, notes
    values = [float(v) for v in re.findall(r"intervals: J = ([-+0-9.e]+)", notes)]
    assert len(values) >= 2, notes
    assert abs(values[-1] - values[-2]) <= plan.problem.settings.global_tolerance * abs(values[-1]), values
    use = usage(plan)
    assert max(np.max(f) for f in use.values()) <= 1.0, use
    active = re.search(r"active limits: ([^|]*)", notes)
    assert active, notes
    joint, quantity = re.match(r"(\w+) (\w+)", active.group(1)).groups()
    assert use[quantity][CHAIN.joint_names.index(joint)] > 0.98, (joint, quantity, use)  # it is reached
    fixed = planner.plan(problem(), "fixed", cost)
    assert plan.summary.cost_integral < 0.95 * fixed.summary.cost_integral


def test_without_limits_global_whirls_the_wrist():
    """What the limits prevent: J falls to half of fixed's, at speeds and accelerations the arm cannot give.

    The wrist roll, whose body's centre of mass lies on its axis, cannot change the base force: the
    optimiser's regularisation keeps it still (it used to drift along that flat direction of J)."""
    free = planner.plan(problem(without_limits(CHAIN), global_intervals=4, global_max_intervals=4), "global", "force")
    fixed = limited_plan("fixed")
    assert free.summary.cost_integral < 0.6 * fixed.summary.cost_integral
    use = usage(free)
    yaw, roll = (CHAIN.joint_names.index(n) for n in ("wrist_yaw_joint", "wrist_roll_joint"))
    assert use["velocity"][yaw] > 1.3 and use["acceleration"][yaw] > 5.0, use
    assert np.max(use["acceleration"]) > 10.0
    assert use["velocity"][roll] < 1e-3 and use["acceleration"][roll] < 1e-3, use
    limited = dataclasses.replace(free, problem=dataclasses.replace(free.problem, chain=CHAIN))
    with pytest.raises(JointLimitViolation, match="wrist_yaw_joint to velocity|to acceleration"):
        checks.check_limits(limited)


@pytest.mark.parametrize("cost", ["force", "moment"])
def test_local_plans_the_space_arm_within_its_limits(cost):
    """The per-step optimum alone spins the light wrist (a reaction wheel) past its limits, or loses the path;
    with the redundant joints' limits as bounds on each step it keeps within every limit and still beats fixed."""
    plan = planner.plan(problem(), "local", cost)
    use = usage(plan)
    assert plan.executable and max(np.max(f) for f in use.values()) <= 1.0, use
    assert np.all(plan.positions >= CHAIN.lower_limits) and np.all(plan.positions <= CHAIN.upper_limits)
    assert max(np.max(use["velocity"]), np.max(use["acceleration"])) > 0.99  # a bound is what holds it
    assert plan.summary.cost_integral < 0.9 * planner.plan(problem(), "fixed", cost).summary.cost_integral


def test_the_extra_points_of_a_global_plan_are_said_and_on_whole_nanoseconds():
    """Where the accelerations turn within less than a sample period the trajectory carries extra points: every
    regular point is there, the extras are counted in a note with the smallest spacing, and each lies on a whole
    nanosecond (ROS time's resolution), so time_from_start is the time its sample was taken at."""
    plan = limited_plan("global")
    regular = plan.problem.sample_times()
    assert np.all(np.isin(regular, plan.time))
    extra = plan.time.size - regular.size
    assert extra > 0
    note = next(n for n in plan.notes if "points besides the output grid" in n)
    assert note.startswith(f"{extra} points besides the output grid (every 0.01 s)")
    assert f"the closest two {float(np.min(np.diff(plan.time))):.3g} s apart" in note
    ns = plan.time * 1e9
    np.testing.assert_allclose(ns, np.round(ns), rtol=0, atol=1e-3)
