"""The URDF reader against Pinocchio's own URDF parser, on the same URDF text.

What these tests prove:

* ``urdf.chain_from_urdf`` builds a chain whose forward kinematics (tool pose),
  positional Jacobian, base reaction (F₀, N₀) and joint efforts equal those of
  ``pinocchio.buildModelFromXML`` of the same text, to 1e-9 relative, on
  random states, with and without gravity: for the shipped URDFs
  (config/nasa_4dof.urdf, config/space_arm_7dof.urdf, config/station_arm_7dof.urdf) and for test/data/
  test_arm.urdf, which has fixed joints to merge, a prismatic joint, rotated
  joint origins, tilted axes, URDF's default axis, full inertia tensors with
  rotated inertial frames, a continuous joint, a massless link, and branches:
  off the chain's root (base), on a chain link (a camera, a pan unit) and past
  the tip (fingers, one a mimic joint).
* Every joint that is not a chain joint is locked at zero in Pinocchio
  (``buildReducedModel``); what then hangs off the chain is lumped into the
  chain's bodies by Pinocchio, independently of our lumping. Chains with a
  root below the URDF's root, a base frame above the root, and a tip that is
  not a leaf are covered.
* The base reaction from Pinocchio is minus the wrench the chain's first joint
  transmits, moved to the world origin and then into our base frame (the same
  oracle as test/core/model/test_newton_euler.py).
* config/nasa_4dof.urdf is the DH table of config/nasa_4dof.yaml: same chain
  numbers, and every method plans the same motion to 1e-9.
* Limits: position (none for continuous joints), velocity and effort come
  from ``<limit>``; 0 means none.
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.urdf import chain_from_urdf
from helpers.pinocchio_oracle import PinocchioArm, assert_rel_close, random_states
from helpers.planning_fixtures import report_plan, report_problem
from helpers.urdf_cases import CASES, TEST_ARM

GRAVITIES = {"zero_g": (0.0, 0.0, 0.0), "tilted_g": (1.3, -2.1, -9.81)}


def our_chain(name, gravity=(0.0, 0.0, 0.0)):
    xml, root, tip, base, tool = CASES[name]
    return chain_from_urdf(xml, root, tip, tool_xyz=tool, gravity=gravity, base_frame=base)


# --- kinematics and dynamics against Pinocchio -----------------------------------------------


@pytest.mark.parametrize("name", sorted(CASES))
def test_tool_pose_and_jacobian_match_pinocchio(name):
    chain = our_chain(name)
    arm = PinocchioArm(chain, CASES[name])
    rng = np.random.default_rng(9001)
    qs, _, _ = random_states(chain, 20, rng)
    poses = kin.end_effector_pose(chain, qs)
    jacobians = kin.jacobian(chain, qs)
    for k, q in enumerate(qs):
        assert_rel_close(poses[k], arm.tool_pose(q), 1e-9, "tool pose")
        assert_rel_close(jacobians[k], arm.point_jacobian(q), 1e-9, "Jacobian")


@pytest.mark.parametrize("gname", sorted(GRAVITIES))
@pytest.mark.parametrize("name", sorted(CASES))
def test_base_wrench_and_efforts_match_pinocchio(name, gname):
    chain = our_chain(name, GRAVITIES[gname])
    arm = PinocchioArm(chain, CASES[name])
    rng = np.random.default_rng(9002)
    qs, qds, qdds = random_states(chain, 20, rng)
    ours = ne.inverse_dynamics(chain, qs, qds, qdds)
    for k in range(len(qs)):
        force, moment, tau = arm.base_reaction(qs[k], qds[k], qdds[k])
        assert_rel_close(ours.base_force[k], force, 1e-9, "base force")
        assert_rel_close(ours.base_moment[k], moment, 1e-9, "base moment")
        assert_rel_close(ours.joint_efforts[k], tau, 1e-9, "joint efforts")


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_oracle_sees_the_whole_moving_mass(name):
    """Pinocchio's reduced model carries exactly the mass our chain counts (not the base's)."""
    chain = our_chain(name)
    arm = PinocchioArm(chain, CASES[name])
    theirs = sum(arm.model.inertias[j].mass for j in range(1, arm.model.njoints))
    assert chain.total_mass == pytest.approx(theirs, rel=1e-12)
    assert chain.total_mass > 0


def test_what_hangs_off_the_chain_is_counted_and_the_base_is_not():
    """Masses in test_arm.urdf: base_link 50 and mast 2 (base) are not the arm's; the rest is."""
    arm_links = {"link1": 4.0, "cover1": 1.5, "link3": 2.5, "camera": 0.5, "pan_unit": 0.3, "link4": 1.2,
                 "flange": 0.4, "finger_left": 0.2, "finger_right": 0.2}
    chain = our_chain("test_arm")
    np.testing.assert_allclose(chain.masses, [5.5, 0.0, 3.3, 2.0], rtol=0, atol=1e-12)
    assert chain.total_mass == pytest.approx(sum(arm_links.values()))
    inner = our_chain("test_arm_inner")  # root link1: link1 and its cover are base now; j4 and on hang off link3
    assert inner.joint_names == ["j2", "j3"]
    np.testing.assert_allclose(inner.masses, [0.0, 2.5 + 0.5 + 0.3 + 1.2 + 0.4 + 0.2 + 0.2], rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", ["space_arm_7dof", "station_arm_7dof"])
def test_momentum_rates_are_the_base_reaction_on_the_shipped_arms(name):
    """F₀ = −dP/dt, N₀ = −dL₀/dt (zero g) for the shipped 7-joint arms: a physics check besides Pinocchio."""
    chain = our_chain(name)
    rng = np.random.default_rng(9003)
    h = 1e-5
    for q, qd, qdd in zip(*random_states(chain, 5, rng)):
        force, moment = ne.base_wrench(chain, q, qd, qdd)
        (pm, lm), (pp, lp) = (ne.momentum(chain, q + qd * t + 0.5 * qdd * t * t, qd + qdd * t) for t in (-h, h))
        assert_rel_close(force[0], -(pp - pm)[0] / (2 * h), 1e-7, "F0 vs -dP/dt")
        assert_rel_close(moment[0], -(lp - lm)[0] / (2 * h), 1e-7, "N0 vs -dL0/dt")


# --- the shipped URDF of the report's arm is its DH table ------------------------------------


def test_nasa_urdf_is_the_dh_table():
    urdf, dh = our_chain("nasa_4dof"), ref.nasa_4dof()
    assert urdf.joint_names == dh.joint_names and urdf.base_frame == dh.base_frame == "base_link"
    np.testing.assert_allclose(urdf.masses, dh.masses, rtol=0, atol=0)
    rng = np.random.default_rng(9004)
    qs, qds, qdds = random_states(dh, 50, rng)
    np.testing.assert_allclose(kin.end_effector_pose(urdf, qs), kin.end_effector_pose(dh, qs), rtol=0, atol=1e-14)
    a, b = ne.inverse_dynamics(urdf, qs, qds, qdds), ne.inverse_dynamics(dh, qs, qds, qdds)
    for field in ("base_force", "base_moment", "joint_efforts"):
        np.testing.assert_allclose(getattr(a, field), getattr(b, field), rtol=0, atol=1e-12, err_msg=field)


@pytest.mark.parametrize("method", planner.METHODS)
def test_nasa_urdf_plans_equal_the_dh_plans(method):
    dh_plan = report_plan(method, "force")
    urdf_plan = planner.plan(report_problem(chain=our_chain("nasa_4dof")), method, "force")
    assert urdf_plan.time.shape == dh_plan.time.shape
    for field in ("positions", "velocities", "accelerations", "base_force", "base_moment", "joint_efforts"):
        ours, theirs = getattr(urdf_plan, field), getattr(dh_plan, field)
        scale = max(1.0, float(np.max(np.abs(theirs))))
        assert float(np.max(np.abs(ours - theirs))) <= 1e-9 * scale, (method, field)
    assert urdf_plan.summary.cost_integral == pytest.approx(dh_plan.summary.cost_integral, rel=1e-9)


# --- limits ------------------------------------------------------------------------------------


def test_limits_come_from_the_urdf():
    chain = our_chain("test_arm")
    inf = np.inf
    np.testing.assert_array_equal(chain.lower_limits, [-3.0, -0.5, -inf, -2.5])
    np.testing.assert_array_equal(chain.upper_limits, [3.0, 0.5, inf, 2.5])
    np.testing.assert_array_equal(chain.velocity_limits, [2.5, 0.5, inf, 3.0])  # j3: continuous, no <limit>
    np.testing.assert_array_equal(chain.effort_limits, [120.0, 300.0, inf, 40.0])
    np.testing.assert_array_equal(chain.acceleration_limits, [inf] * 4)  # not in URDF
    assert list(chain.is_revolute) == [True, False, True, True]


def test_a_continuous_joint_keeps_velocity_and_effort_but_no_position_limits():
    xml = TEST_ARM.replace('<joint name="j3" type="continuous">',
                           '<joint name="j3" type="continuous"><limit lower="-1" upper="1" velocity="4" effort="9"/>')
    chain = chain_from_urdf(xml, "base_link", "tool0")
    assert (chain.lower_limits[2], chain.upper_limits[2]) == (-np.inf, np.inf)
    assert (chain.velocity_limits[2], chain.effort_limits[2]) == (4.0, 9.0)


def test_zero_velocity_or_effort_in_the_urdf_means_none():
    xml = TEST_ARM.replace('velocity="2.5" effort="120"', 'velocity="0" effort="0"')
    chain = chain_from_urdf(xml, "base_link", "tool0")
    assert (chain.velocity_limits[0], chain.effort_limits[0]) == (np.inf, np.inf)
    assert (chain.lower_limits[0], chain.upper_limits[0]) == (-3.0, 3.0)


def test_the_chain_names_its_bodies_and_base_frame():
    chain = our_chain("test_arm")
    assert [link.body_name for link in chain.links] == ["link1", "link2", "link3", "link4"]
    assert chain.base_frame == "base_link"
    assert chain_from_urdf(TEST_ARM, tip="tool0").base_frame == "world"  # root defaults to the URDF's root
    assert our_chain("test_arm_base_frame_world").base_frame == "world"
