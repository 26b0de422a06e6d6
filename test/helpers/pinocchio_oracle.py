"""Pinocchio as the independent oracle: the same arms built from their DH tables or URDF text.

Pinocchio (``pin`` on PyPI) shares no code with the planner. Its world frame
is our base frame for the DH arms; for a URDF arm, :class:`PinocchioArm`
expresses its results in our base frame (moments about its origin).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.chain import PRISMATIC, REVOLUTE
from helpers.chains import BASE_TRANSFORM as SEVEN_BASE
from helpers.chains import TOOL_TRANSFORM as SEVEN_TOOL
from helpers.chains import seven_dof_chain, seven_dof_rows

CHAINS = {"nasa_4dof": ref.nasa_4dof, "seven_dof": seven_dof_chain}


# The DH tables the chains are built from: (rows, A₀, tool frame in DH frame m). The Pinocchio
# model is built from these, not from the chain's own joint placements.
DH_TABLES = {"nasa_4dof": (ref.dh_rows, ref.BASE_TRANSFORM, np.eye(4)),
             "seven_dof": (seven_dof_rows, SEVEN_BASE, SEVEN_TOOL)}


def _rz(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(alpha):
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _se3(rotation, translation):
    return pin.SE3(np.asarray(rotation, dtype=float), np.asarray(translation, dtype=float))


def _constant_parts(row):
    """(Rz(θ₀) Tz(d₀), Tx(a) Rx(α)) of a DH row as pin.SE3."""
    before = _se3(_rz(row.theta), [0.0, 0.0, row.d])
    after = _se3(_rx(row.alpha), [row.a, 0.0, 0.0])
    return before, after


def pinocchio_model(name, gravity=(0.0, 0.0, 0.0)):
    """An independent Pinocchio model of the DH table ``name``; returns (model, tool placement in the last joint)."""
    rows_of, base, tool = DH_TABLES[name]
    model = pin.Model()
    # pin.Motion(linear, angular); Pinocchio's default would be (0, 0, −9.81)
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    parent = 0
    previous = pin.SE3(base[:3, :3].copy(), base[:3, 3].copy())
    for row in rows_of():
        before, after = _constant_parts(row)
        joint = pin.JointModelRZ() if row.joint_type == REVOLUTE else pin.JointModelPZ()
        assert row.joint_type in (REVOLUTE, PRISMATIC)
        parent = model.addJoint(parent, joint, previous * before, row.name)
        rot = after.rotation
        body = row.inertial
        inertia = pin.Inertia(body.mass, after.act(body.com), rot @ body.inertia @ rot.T)
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
        previous = after
    return model, previous * pin.SE3(tool[:3, :3].copy(), tool[:3, 3].copy())


def random_states(chain, n, rng):
    q = rng.uniform(-np.pi, np.pi, size=(n, chain.dof))
    for i, link in enumerate(chain.links):
        if link.joint_type == PRISMATIC:
            q[:, i] = rng.uniform(-0.2, 0.3, size=n)
    qd = rng.uniform(-1.5, 1.5, size=(n, chain.dof))
    qdd = rng.uniform(-3.0, 3.0, size=(n, chain.dof))
    return q, qd, qdd


def pin_base_reaction(model, data, q, qd, qdd):
    """(F₀, N₀, τ) from Pinocchio: minus the wrench joint 1 transmits, at the world origin."""
    tau = pin.rnea(model, data, q, qd, qdd).copy()
    pin.forwardKinematics(model, data, q, qd, qdd)  # rnea does not refresh data.oMi
    world = data.oMi[1].act(data.f[1])
    return -world.linear.copy(), -world.angular.copy(), tau


def pin_momentum(model, data, q, qd):
    """(P, L₀) summed from Pinocchio's body velocities and inertias.

    World (base) frame, angular momentum about its origin.
    """
    pin.forwardKinematics(model, data, q, qd)
    total = pin.Force.Zero()
    for j in range(1, model.njoints):
        total += data.oMi[j].act(model.inertias[j] * data.v[j])
    return total.linear.copy(), total.angular.copy()


def assert_rel_close(actual, expected, rel, what):
    scale = max(1.0, float(np.max(np.abs(expected))))
    err = float(np.max(np.abs(np.asarray(actual) - np.asarray(expected))))
    assert err <= rel * scale, f"{what}: max error {err:.3e} vs scale {scale:.3e}"
    return err / scale


class PinocchioArm:
    """Pinocchio's model of the same URDF text, every non-chain joint locked at zero."""

    def __init__(self, chain, case):
        xml, root, tip, base, tool = case  # (URDF text, root link, tip link, base frame, tool point in the tip)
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

    def momentum(self, q, qd):
        """(P, L) of the arm, base held, base frame, L about the base origin (Pinocchio's centroidal momentum
        moved from the centre of mass)."""
        qp, vp = self.configuration(q), self.velocity(qd)
        h = pin.computeCentroidalMomentum(self.model, self.data, qp, vp)
        com = pin.centerOfMass(self.model, self.data, qp)
        base = self.world_base
        linear = h.linear
        angular = h.angular + np.cross(com - base.translation, linear)
        return base.rotation.T @ linear, base.rotation.T @ angular


class FreeFlyingArm:
    """Pinocchio's model of a URDF arm on a free-flying base: a free-flyer root joint carrying the base body
    (its inertia replaced by ``base``), the chain's joints, every other joint locked at zero; no gravity."""

    def __init__(self, xml: str, chain, base):
        full = pin.buildModelFromXML(xml, pin.JointModelFreeFlyer())
        keep = set(chain.joint_names) | {"root_joint"}
        lock = [full.getJointId(n) for n in full.names[1:] if n not in keep]
        self.model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        self.model.inertias[1] = pin.Inertia(base.mass, np.asarray(base.center_of_mass), np.asarray(base.inertia))
        self.model.gravity = pin.Motion.Zero()
        self.data = self.model.createData()
        joints = [self.model.joints[self.model.getJointId(n)] for n in chain.joint_names]
        self.q_index, self.v_index = [j.idx_q for j in joints], [j.idx_v for j in joints]

    def configuration(self, position, rotation, q) -> np.ndarray:
        out = pin.neutral(self.model)
        out[:3], out[3:7] = position, pin.Quaternion(np.asarray(rotation)).coeffs()
        out[self.q_index] = q
        return out

    def velocity(self, twist, qd) -> np.ndarray:
        """Pinocchio's v: the base's twist in its own frame (v of its origin, ω), then the joint rates."""
        out = np.zeros(self.model.nv)
        out[:6], out[self.v_index] = twist, qd
        return out

    def total_momentum(self, position, rotation, twist, q, qd) -> np.ndarray:
        """The whole system's momentum (6,), about its centre of mass, world frame."""
        return pin.computeCentroidalMomentum(self.model, self.data, self.configuration(position, rotation, q),
                                             self.velocity(twist, qd)).np.copy()

    def zero_momentum_twist(self, q, qd) -> np.ndarray:
        """The base twist that makes the total momentum zero, from Pinocchio's centroidal momentum matrix."""
        ag = pin.computeCentroidalMap(self.model, self.data, self.configuration(np.zeros(3), np.eye(3), q))
        return -np.linalg.solve(ag[:, :6], ag @ self.velocity(np.zeros(6), qd))
