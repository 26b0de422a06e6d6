"""The URDF reader against Pinocchio's own URDF parser, on the same URDF text.

What these tests prove:

* ``urdf.chain_from_urdf`` builds a chain whose forward kinematics (tool pose),
  positional Jacobian, base reaction (F₀, N₀) and joint efforts equal those of
  ``pinocchio.buildModelFromXML`` of the same text, to 1e-9 relative, on
  random states, with and without gravity: for the shipped URDFs
  (config/nasa_4dof.urdf, config/space_arm_7dof.urdf) and for test/urdf/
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
  oracle as test_core_dynamics.py).
* config/nasa_4dof.urdf is the DH table of config/nasa_4dof.yaml: same chain
  numbers, and every method plans the same motion to 1e-9.
* Limits: position (none for continuous joints), velocity and effort come
  from ``<limit>``; 0 means none.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from planning_fixtures import report_plan, report_problem

from base_reaction_planner.core import planner
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.urdf import chain_from_urdf

ROOT = Path(__file__).resolve().parents[1]
NASA = (ROOT / "config" / "nasa_4dof.urdf").read_text()
SPACE_ARM = (ROOT / "config" / "space_arm_7dof.urdf").read_text()
TEST_ARM = (ROOT / "test" / "urdf" / "test_arm.urdf").read_text()

# name: (URDF text, root, tip, base frame, tool offset in the tip frame)
CASES = {
    "nasa_4dof": (NASA, "base_link", "end_effector", "base_link", (0.0, 0.0, 0.0)),
    "space_arm_7dof": (SPACE_ARM, "base_link", "end_effector", "base_link", (0.0, 0.0, 0.15)),
    "test_arm": (TEST_ARM, "base_link", "tool0", "base_link", (0.03, -0.02, 0.08)),
    # the chain starts at the URDF's root: the fixed world_to_base joint is folded into j1's placement
    "test_arm_from_world": (TEST_ARM, "world", "tool0", "world", (0.0, 0.0, 0.05)),
    # the wrench and goal in a frame above the chain's root
    "test_arm_base_frame_world": (TEST_ARM, "base_link", "tool0", "world", (0.0, 0.0, 0.05)),
    # ... and in a frame below it, fixed to it
    "test_arm_base_frame_below_root": (TEST_ARM, "world", "tool0", "base_link", (0.0, 0.0, 0.05)),
    # root below the URDF's root, tip with the rest of the arm hanging past it (j4 held at zero)
    "test_arm_inner": (TEST_ARM, "link1", "link3", "link1", (0.1, 0.0, 0.0)),
}
GRAVITIES = {"zero_g": (0.0, 0.0, 0.0), "tilted_g": (1.3, -2.1, -9.81)}


def our_chain(name, gravity=(0.0, 0.0, 0.0)):
    xml, root, tip, base, tool = CASES[name]
    return chain_from_urdf(xml, root, tip, tool_xyz=tool, gravity=gravity, base_frame=base)


class PinocchioArm:
    """Pinocchio's model of the same URDF text, every non-chain joint locked at zero."""

    def __init__(self, name, chain, case=None):
        xml, root, tip, base, tool = case or CASES[name]  # case: (URDF text, root, tip, base, tool) of another arm
        full = pin.buildModelFromXML(xml)
        keep = set(chain.joint_names)
        lock = [full.getJointId(n) for n in full.names[1:] if n not in keep]
        self.model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        self.data = self.model.createData()
        self.joints = [self.model.getJointId(n) for n in chain.joint_names]
        assert self.model.nv == chain.dof and all(j < self.model.njoints for j in self.joints)
        self.tip = self.model.getFrameId(tip)
        self.tool = np.asarray(tool, dtype=float)
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        self.world_base = self.data.oMf[self.model.getFrameId(base)].copy()  # fixed: locked or fixed joints only
        # our gravity is in the base frame, Pinocchio's in its world frame
        self.model.gravity = pin.Motion(self.world_base.rotation @ np.asarray(chain.gravity), np.zeros(3))
        self.data = self.model.createData()

    def configuration(self, q):
        """Pinocchio's q of our joint values: (cos, sin) for a continuous joint."""
        out = pin.neutral(self.model)
        for j, value in zip(self.joints, q):
            joint = self.model.joints[j]
            if joint.nq == 2:
                out[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                out[joint.idx_q] = value
        return out

    def velocity(self, qd):
        out = np.zeros(self.model.nv)
        for j, value in zip(self.joints, qd):
            out[self.model.joints[j].idx_v] = value
        return out

    def ours(self, vector):
        """A Pinocchio velocity-space vector in our joint order."""
        return np.array([vector[self.model.joints[j].idx_v] for j in self.joints])

    def tool_pose(self, q):
        pin.framesForwardKinematics(self.model, self.data, self.configuration(q))
        pose = self.world_base.actInv(self.data.oMf[self.tip]).homogeneous
        pose[:3, 3] += pose[:3, :3] @ self.tool
        return pose

    def point_jacobian(self, q):
        """∂(tool point)/∂q in the base frame, columns in our joint order."""
        qp = self.configuration(q)
        jac = pin.computeFrameJacobian(self.model, self.data, qp, self.tip, pin.LOCAL_WORLD_ALIGNED)
        pin.framesForwardKinematics(self.model, self.data, qp)
        lever = self.data.oMf[self.tip].rotation @ self.tool
        linear = jac[:3] - pin.skew(lever) @ jac[3:]
        linear = self.world_base.rotation.T @ linear
        return np.column_stack([linear[:, self.model.joints[j].idx_v] for j in self.joints])

    def base_reaction(self, q, qd, qdd):
        """(F₀, N₀) in the base frame (moment about its origin) and the joint efforts."""
        qp, vp, ap = self.configuration(q), self.velocity(qd), self.velocity(qdd)
        tau = pin.rnea(self.model, self.data, qp, vp, ap).copy()
        pin.forwardKinematics(self.model, self.data, qp, vp, ap)
        first = self.joints[0]
        world = self.data.oMi[first].act(self.data.f[first])
        in_base = self.world_base.actInv(world)
        return -in_base.linear.copy(), -in_base.angular.copy(), self.ours(tau)


def random_states(chain, n, rng):
    q = rng.uniform(-np.pi, np.pi, size=(n, chain.dof))
    q[:, ~chain.is_revolute] = rng.uniform(-0.3, 0.3, size=(n, int(np.sum(~chain.is_revolute))))
    return q, rng.uniform(-1.5, 1.5, size=(n, chain.dof)), rng.uniform(-3.0, 3.0, size=(n, chain.dof))


def _rel_close(actual, expected, rel, what):
    scale = max(1.0, float(np.max(np.abs(expected))))
    err = float(np.max(np.abs(np.asarray(actual) - np.asarray(expected))))
    assert err <= rel * scale, f"{what}: max error {err:.3e} vs scale {scale:.3e}"


# --- kinematics and dynamics against Pinocchio -----------------------------------------------


@pytest.mark.parametrize("name", sorted(CASES))
def test_tool_pose_and_jacobian_match_pinocchio(name):
    chain = our_chain(name)
    arm = PinocchioArm(name, chain)
    rng = np.random.default_rng(9001)
    qs, _, _ = random_states(chain, 20, rng)
    poses = kin.end_effector_pose(chain, qs)
    jacobians = kin.jacobian(chain, qs)
    for k, q in enumerate(qs):
        _rel_close(poses[k], arm.tool_pose(q), 1e-9, "tool pose")
        _rel_close(jacobians[k], arm.point_jacobian(q), 1e-9, "Jacobian")


@pytest.mark.parametrize("gname", sorted(GRAVITIES))
@pytest.mark.parametrize("name", sorted(CASES))
def test_base_wrench_and_efforts_match_pinocchio(name, gname):
    chain = our_chain(name, GRAVITIES[gname])
    arm = PinocchioArm(name, chain)
    rng = np.random.default_rng(9002)
    qs, qds, qdds = random_states(chain, 20, rng)
    ours = ne.inverse_dynamics(chain, qs, qds, qdds)
    for k in range(len(qs)):
        force, moment, tau = arm.base_reaction(qs[k], qds[k], qdds[k])
        _rel_close(ours.base_force[k], force, 1e-9, "base force")
        _rel_close(ours.base_moment[k], moment, 1e-9, "base moment")
        _rel_close(ours.joint_efforts[k], tau, 1e-9, "joint efforts")


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_oracle_sees_the_whole_moving_mass(name):
    """Pinocchio's reduced model carries exactly the mass our chain counts (not the base's)."""
    chain = our_chain(name)
    arm = PinocchioArm(name, chain)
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


def test_momentum_rates_are_the_base_reaction_on_the_space_arm():
    """F₀ = −dP/dt, N₀ = −dL₀/dt (zero g) for the shipped 7-joint arm: a physics check besides Pinocchio."""
    chain = our_chain("space_arm_7dof")
    rng = np.random.default_rng(9003)
    h = 1e-5
    for q, qd, qdd in zip(*random_states(chain, 5, rng)):
        force, moment = ne.base_wrench(chain, q, qd, qdd)
        (pm, lm), (pp, lp) = (ne.momentum(chain, q + qd * t + 0.5 * qdd * t * t, qd + qdd * t) for t in (-h, h))
        _rel_close(force[0], -(pp - pm)[0] / (2 * h), 1e-7, "F0 vs -dP/dt")
        _rel_close(moment[0], -(lp - lm)[0] / (2 * h), 1e-7, "N0 vs -dL0/dt")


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
