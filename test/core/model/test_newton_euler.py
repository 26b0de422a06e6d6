"""Newton–Euler dynamics and base reaction of the core against Pinocchio and physics identities.

What these tests prove:

* ``newton_euler.inverse_dynamics`` gives the same base reaction (F₀, N₀) and
  joint efforts as Pinocchio's RNEA on an independently built model of the same
  chain, with and without gravity, for the report's arm and for a 7-joint arm
  with a prismatic joint, offsets, base/tool transforms and full inertias.
  Pinocchio's joint placements also confirm our forward kinematics (DH).
* ``newton_euler.momentum`` equals the momentum Pinocchio computes.
* Newton's and Euler's laws hold for the whole arm: F₀ = −dP/dt + M g and
  N₀ = −dL₀/dt + c × M g, the derivatives taken by central differences of the
  momentum (ours and Pinocchio's) along a smooth joint trajectory.
* At rest under gravity the base carries the weight: F₀ = M g, N₀ = c × M g.

Pinocchio model (built here from the chain's DH table, not from our code's joint placements):
our frame i = frame i−1 · Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i). Since Rz and Tz
commute, frame i = frame i−1 · [Rz(θ₀_i) Tz(d₀_i)] · M(q_i) · [Tx(a_i) Rx(α_i)],
with M = Rz(q) (revolute) or Tz(q) (prismatic) and θ₀, d₀ the constant parts.
So Pinocchio joint i sits at placement  C_{i−1} · Rz(θ₀_i) Tz(d₀_i)  in its
parent joint (C₀ = base transform, C_k = Tx(a_k) Rx(α_k)), moves by M(q_i) about
or along its local z, and body i is frame C_i in that joint's frame.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import newton_euler as ne
from helpers.pinocchio_oracle import (
    CHAINS,
    DH_TABLES,
    assert_rel_close,
    pin_base_reaction,
    pin_momentum,
    pinocchio_model,
    random_states,
)

GRAVITIES = {"zero_g": (0.0, 0.0, 0.0), "tilted_g": (1.3, -2.1, -9.81)}


# --- the oracle itself -------------------------------------------------------------------------


def test_force_act_moves_moment_to_world_origin():
    """data.oMi[1].act(f) = (R f, R n + p × R f): the moment is about the world origin."""
    rng = np.random.default_rng(3000)
    placement = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3))
    f = pin.Force(rng.normal(size=3), rng.normal(size=3))
    moved = placement.act(f)
    rot, p = placement.rotation, placement.translation
    np.testing.assert_allclose(moved.linear, rot @ f.linear, atol=1e-14)
    expected = rot @ f.angular + np.cross(p, rot @ f.linear)
    np.testing.assert_allclose(moved.angular, expected, atol=1e-14)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_fk_matches_pinocchio_placements(name):
    chain = CHAINS[name]()
    model, tool = pinocchio_model(name)
    data = model.createData()
    rng = np.random.default_rng(3001)
    q_all, qd_all, _ = random_states(chain, 25, rng)
    for q, qd in zip(q_all, qd_all):
        pin.forwardKinematics(model, data, q, qd)
        pose = (data.oMi[model.njoints - 1] * tool).homogeneous
        np.testing.assert_allclose(kin.end_effector_pose(chain, q), pose, rtol=0, atol=1e-12)
        mo = kin.chain_motion(chain, q, qd)
        for i in range(chain.dof):
            # the joint axis z_{i} of frame i (our axes index i = joint i+1) = pin joint i+1's z
            np.testing.assert_allclose(mo.axes[0, i], data.oMi[i + 1].rotation[:, 2], atol=1e-12)
        # end-effector velocity: pin's spatial velocity of the last joint moved to E
        last = model.njoints - 1
        v_last = data.oMi[last].act(data.v[last])  # world frame, at the world origin
        e = pose[:3, 3]
        v_e = v_last.linear + np.cross(v_last.angular, e)
        np.testing.assert_allclose(mo.ee_velocity[0], v_e, atol=1e-12)


# --- RNEA against Pinocchio ------------------------------------------------------------------


@pytest.mark.parametrize("gname", sorted(GRAVITIES))
@pytest.mark.parametrize("name", sorted(CHAINS))
def test_inverse_dynamics_matches_pinocchio(name, gname):
    chain = CHAINS[name](gravity=GRAVITIES[gname])
    model, _ = pinocchio_model(name, chain.gravity)
    data = model.createData()
    rng = np.random.default_rng(3002)
    qs, qds, qdds = random_states(chain, 24, rng)
    ours = ne.inverse_dynamics(chain, qs, qds, qdds)
    assert ours.base_force.shape == (24, 3) and ours.joint_efforts.shape == (24, chain.dof)
    for k in range(len(qs)):
        force, moment, tau = pin_base_reaction(model, data, qs[k], qds[k], qdds[k])
        assert_rel_close(ours.base_force[k], force, 1e-9, "base force")
        assert_rel_close(ours.base_moment[k], moment, 1e-9, "base moment")
        assert_rel_close(ours.joint_efforts[k], tau, 1e-9, "joint efforts")
        single = ne.inverse_dynamics(chain, qs[k], qds[k], qdds[k])
        for field in ("base_force", "base_moment", "joint_efforts"):
            one, many = getattr(single, field)[0], getattr(ours, field)[k]
            np.testing.assert_allclose(one, many, rtol=0, atol=1e-12, err_msg=field)
        fb, nb = ne.base_wrench(chain, qs[k], qds[k], qdds[k])  # sums over the massive bodies only: vs Pinocchio
        assert_rel_close(fb[0], force, 1e-9, "base_wrench force")
        assert_rel_close(nb[0], moment, 1e-9, "base_wrench moment")


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_gravity_matters_in_the_oracle(name):
    """Guard against a model whose gravity silently is Pinocchio's default or zero."""
    chain = CHAINS[name](gravity=GRAVITIES["tilted_g"])
    model, _ = pinocchio_model(name, chain.gravity)
    np.testing.assert_array_equal(model.gravity.linear, chain.gravity)
    np.testing.assert_array_equal(model.gravity.angular, np.zeros(3))
    q = 0.3 * np.ones(chain.dof)
    zero = np.zeros(chain.dof)
    force, _, _ = pin_base_reaction(model, model.createData(), q, zero, zero)
    assert np.linalg.norm(force) > 1.0


# --- momentum and Newton–Euler laws ----------------------------------------------------------


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_momentum_matches_pinocchio(name):
    chain = CHAINS[name]()
    model, _ = pinocchio_model(name, chain.gravity)
    data = model.createData()
    rng = np.random.default_rng(3003)
    qs, qds, _ = random_states(chain, 20, rng)
    p, ang = ne.momentum(chain, qs, qds)
    for k in range(len(qs)):
        pp, pl = pin_momentum(model, data, qs[k], qds[k])
        assert_rel_close(p[k], pp, 1e-12, "linear momentum")
        assert_rel_close(ang[k], pl, 1e-12, "angular momentum")
        # Pinocchio's centroidal momentum, moved from the COM to the origin: a second route
        hg = pin.computeCentroidalMomentum(model, data, qs[k], qds[k])
        com = data.com[0]
        assert_rel_close(hg.linear, pp, 1e-12, "centroidal linear momentum")
        assert_rel_close(hg.angular + np.cross(com, hg.linear), pl, 1e-12, "centroidal angular momentum")


def _centre_of_mass(chain, q):
    mo = kin.chain_motion(chain, q)
    total = np.zeros(3)
    for i, link in enumerate(chain.links):
        total += link.inertial.mass * (mo.origins[0, i + 1] + mo.rotations[0, i + 1] @ link.inertial.com)
    return total / chain.total_mass


@pytest.mark.parametrize("gname", sorted(GRAVITIES))
@pytest.mark.parametrize("name", sorted(CHAINS))
def test_base_reaction_is_rate_of_momentum(name, gname):
    """F₀ = −dP/dt + M g, N₀ = −dL₀/dt + c × M g along q(t) = q + q̇t + ½q̈t²."""
    chain = CHAINS[name](gravity=GRAVITIES[gname])
    g = chain.gravity
    model, _ = pinocchio_model(name, chain.gravity)
    data = model.createData()
    mass = sum(row.inertial.mass for row in DH_TABLES[name][0]())
    assert mass > 0
    rng = np.random.default_rng(3004)
    h = 1e-5
    for q, qd, qdd in zip(*random_states(chain, 20, rng)):
        force, moment = ne.base_wrench(chain, q, qd, qdd)
        states = [(q + qd * t + 0.5 * qdd * t * t, qd + qdd * t) for t in (-h, h)]
        ours = [ne.momentum(chain, qt, qdt) for qt, qdt in states]
        theirs = [pin_momentum(model, data, qt, qdt) for qt, qdt in states]
        c_ours = _centre_of_mass(chain, q)
        c_pin = pin.centerOfMass(model, data, q).copy()
        weight = mass * g
        for ((pm, lm), (pp, lp)), c, who in ((ours, c_ours, "ours"), (theirs, c_pin, "pinocchio")):
            dp = (np.ravel(pp) - np.ravel(pm)) / (2 * h)
            dl = (np.ravel(lp) - np.ravel(lm)) / (2 * h)
            assert_rel_close(force[0], -dp + weight, 1e-7, f"F0 vs -dP/dt ({who})")
            assert_rel_close(moment[0], -dl + np.cross(c, weight), 1e-7, f"N0 vs -dL0/dt ({who})")


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_static_base_carries_the_weight(name):
    g = np.array(GRAVITIES["tilted_g"])
    chain = CHAINS[name](gravity=g)
    model, _ = pinocchio_model(name, chain.gravity)
    data = model.createData()
    mass = sum(row.inertial.mass for row in DH_TABLES[name][0]())
    rng = np.random.default_rng(3005)
    qs, _, _ = random_states(chain, 20, rng)
    zero = np.zeros_like(qs)
    dyn = ne.inverse_dynamics(chain, qs, zero, zero)
    for k, q in enumerate(qs):
        c = pin.centerOfMass(model, data, q)  # Pinocchio's overall COM: independent of our frames
        np.testing.assert_allclose(_centre_of_mass(chain, q), c, rtol=0, atol=1e-12)
        assert_rel_close(dyn.base_force[k], mass * g, 1e-12, "static F0")
        assert_rel_close(dyn.base_moment[k], np.cross(c, mass * g), 1e-12, "static N0")
