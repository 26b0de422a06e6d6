"""Core kinematics (FK, J, J̇, J̇q̇) against the report's appendix and finite differences.

What these tests prove:

* ``forward_kinematics`` / ``end_effector_pose`` of the report's arm equal the
  closed form (A.7) (with the corrected P_x of docs/equations.md) and the product of the
  printed matrices (A.2)–(A.6), at random configurations, to 1e-12.
* ``jacobian`` of the report's arm equals the printed J_n, J_r (A.9)–(A.10)
  read as docs/equations.md says, to 1e-12.
* For the report's arm and for a 7-joint arm with a prismatic joint, offsets and
  base/tool transforms: J is the derivative of FK, J̇ is the time derivative of J
  along q + t q̇ (central differences), ``bias_acceleration`` is J̇ q̇, and batch
  calls equal per-sample calls.
* The reference start configuration reaches the report's start point r_i.
* Wrongly shaped inputs raise ValueError.

The closed forms below are typed from the report's text, not from our code.
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.chain import PRISMATIC
from helpers.chains import seven_dof_chain

L1, L2, L3 = 0.5, 1.0, 1.0  # docs/reference-arm.md, independent of reference_arm.py


def random_configurations(chain, n, rng):
    """Revolute joints anywhere in (−π, π); prismatic joints in (−0.2, 0.3) m."""
    q = rng.uniform(-np.pi, np.pi, size=(n, chain.dof))
    for i, link in enumerate(chain.links):
        if link.joint_type == PRISMATIC:
            q[:, i] = rng.uniform(-0.2, 0.3, size=n)
    return q


CHAINS = {"nasa_4dof": ref.nasa_4dof, "seven_dof": seven_dof_chain}


def close(actual, expected, atol):
    np.testing.assert_allclose(actual, expected, rtol=0, atol=atol)


def _trig(q):
    q1, q2, q3, q4 = q
    q = np.array([q1, q2, q3, q4])
    return tuple(np.sin(q)), tuple(np.cos(q))


def closed_form_pose(q, l1=L1, l2=L2, l3=L3):
    """T₄ of eq. (A.7); P_x with the S₃ restored (docs/equations.md)."""
    (S1, S2, S3, S4), (C1, C2, C3, C4) = _trig(q)
    n = [
        C1 * (C2 * C3 * C4 + S2 * S4) - S1 * S3 * C4,
        S1 * (C2 * C3 * C4 + S2 * S4) + C1 * S3 * C4,
        -S2 * C3 * C4 + C2 * S4,
    ]
    o = [
        C1 * (S2 * C4 - C3 * C2 * S4) + S1 * S3 * S4,
        S1 * (S2 * C4 - C3 * C2 * S4) - C1 * S3 * S4,
        S2 * C3 * S4 + C2 * C4,
    ]
    a = [
        C1 * C2 * S3 + S1 * C3,
        S1 * C2 * S3 - C1 * C3,
        -S2 * S3,
    ]
    p = [
        C1 * (l3 * (C2 * C3 * C4 + S2 * S4) + l2 * C2) - l3 * C4 * S3 * S1 + l1,
        S1 * (l3 * (C2 * C3 * C4 + S2 * S4) + l2 * C2) + l3 * C4 * S3 * C1,
        l3 * (C2 * S4 - S2 * C3 * C4) - l2 * S2,
    ]
    out = np.eye(4)
    out[:3, 0], out[:3, 1], out[:3, 2], out[:3, 3] = n, o, a, p
    return out


def printed_a_matrices(q, l1=L1, l2=L2, l3=L3):
    """A₀ … A₄ exactly as printed in (A.2)–(A.6)."""
    (S1, S2, S3, S4), (C1, C2, C3, C4) = _trig(q)
    a0 = np.array([[1, 0, 0, l1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float)
    a1 = np.array([[C1, 0, -S1, 0], [S1, 0, C1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
    a2 = np.array([[C2, 0, S2, l2 * C2], [S2, 0, -C2, l2 * S2], [0, 1, 0, 0], [0, 0, 0, 1]])
    a3 = np.array([[C3, 0, S3, 0], [S3, 0, -C3, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    a4 = np.array([[C4, -S4, 0, l3 * C4], [S4, C4, 0, l3 * S4], [0, 0, 1, 0], [0, 0, 0, 1]])
    return a0, a1, a2, a3, a4


def closed_form_jacobian(q, l2=L2, l3=L3):
    """[J_r | J_n] of (A.9)–(A.10), columns q₁ … q₄.

    Printed "1/3" reads l₃, "1/2" and "L₂" read l₂ (docs/equations.md).
    """
    (S1, S2, S3, S4), (C1, C2, C3, C4) = _trig(q)
    j_r = [  # (A.10): column for q1
        -l3 * (S1 * C2 * C3 * C4 + S1 * S2 * S4 + C1 * S3 * C4) - l2 * S1 * C2,
        l3 * (C1 * C2 * C3 * C4 + C1 * S2 * S4 - S1 * S3 * C4) + l2 * C1 * C2,
        0.0,
    ]
    j_n2 = [  # (A.9), first column: q2
        l3 * (C1 * C2 * S4 - C1 * S2 * C3 * C4) - l2 * C1 * S2,
        l3 * (S1 * C2 * S4 - S1 * S2 * C3 * C4) - l2 * S1 * S2,
        -l3 * (S2 * S4 + C2 * C3 * C4) - l2 * C2,
    ]
    j_n3 = [  # (A.9), second column: q3
        -l3 * (C1 * C2 * S3 * C4 + S1 * C3 * C4),
        l3 * (C1 * C3 * C4 - S1 * C2 * S3 * C4),
        l3 * S2 * S3 * C4,
    ]
    j_n4 = [  # the bracket printed after (A.9): q4
        l3 * (C1 * S2 * C4 - C1 * C2 * C3 * S4 + S1 * S3 * S4),
        l3 * (S1 * S2 * C4 - S1 * C2 * C3 * S4 - C1 * S3 * S4),
        l3 * (C2 * C4 + S2 * C3 * S4),
    ]
    return np.column_stack([j_r, j_n2, j_n3, j_n4])


# --- the report's closed forms -------------------------------------------------------------


def test_reference_arm_parameters_match_design_doc():
    chain = ref.nasa_4dof()
    assert (ref.L1, ref.L2, ref.L3) == (L1, L2, L3)
    np.testing.assert_array_equal(chain.base_transform, printed_a_matrices(np.zeros(4))[0])
    # E is the origin of DH frame 4 (no tool offset): the tool pose at q = 0 is the printed product
    np.testing.assert_allclose(kin.end_effector_pose(chain, np.zeros(4)),
                               np.linalg.multi_dot(printed_a_matrices(np.zeros(4))), atol=1e-15)


def test_fk_matches_closed_form_a7():
    chain = ref.nasa_4dof()
    rng = np.random.default_rng(1001)
    qs = random_configurations(chain, 64, rng)
    worst = 0.0
    for q in qs:
        expected = closed_form_pose(q)
        pose = kin.end_effector_pose(chain, q)
        close(kin.forward_kinematics(chain, q), expected[:3, 3], 1e-12)
        close(pose, expected, 1e-12)
        worst = max(worst, np.max(np.abs(pose - expected)))
    assert worst < 1e-12


def test_fk_matches_product_of_printed_a_matrices():
    chain = ref.nasa_4dof()
    rng = np.random.default_rng(1002)
    for q in random_configurations(chain, 50, rng):
        a0, a1, a2, a3, a4 = printed_a_matrices(q)
        close(kin.end_effector_pose(chain, q), a0 @ a1 @ a2 @ a3 @ a4, 1e-12)


def test_jacobian_matches_a9_a10():
    chain = ref.nasa_4dof()
    rng = np.random.default_rng(1003)
    for q in random_configurations(chain, 64, rng):
        close(kin.jacobian(chain, q), closed_form_jacobian(q), 1e-12)


def test_reference_start_reaches_start_point():
    chain = ref.nasa_4dof()
    np.testing.assert_allclose(ref.START_POINT, [1.5, 0.5, 0.5])
    close(kin.forward_kinematics(chain, ref.START_POSITIONS), ref.START_POINT, 1e-7)
    # and the closed form agrees, so this is not only our FK's word
    close(closed_form_pose(ref.START_POSITIONS)[:3, 3], ref.START_POINT, 1e-7)


# --- finite differences, both chains --------------------------------------------------------


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_jacobian_is_derivative_of_fk(name):
    chain = CHAINS[name]()
    rng = np.random.default_rng(2001)
    h = 1e-6
    eye = np.eye(chain.dof)
    for q in random_configurations(chain, 20, rng):
        fk = [(kin.forward_kinematics(chain, q + h * e), kin.forward_kinematics(chain, q - h * e))
              for e in eye]
        fd = np.column_stack([(plus - minus) / (2 * h) for plus, minus in fk])
        close(kin.jacobian(chain, q), fd, 1e-7)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_jacobian_dot_is_rate_of_jacobian(name):
    chain = CHAINS[name]()
    rng = np.random.default_rng(2002)
    h = 1e-6
    qs = random_configurations(chain, 20, rng)
    qds = rng.uniform(-1.5, 1.5, size=qs.shape)
    for q, qd in zip(qs, qds):
        fd = (kin.jacobian(chain, q + h * qd) - kin.jacobian(chain, q - h * qd)) / (2 * h)
        close(kin.jacobian_dot(chain, q, qd), fd, 1e-7)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_bias_acceleration_is_jdot_qdot(name):
    chain = CHAINS[name]()
    rng = np.random.default_rng(2003)
    qs = random_configurations(chain, 30, rng)
    qds = rng.uniform(-1.5, 1.5, size=qs.shape)
    for q, qd in zip(qs, qds):
        close(kin.bias_acceleration(chain, q, qd), kin.jacobian_dot(chain, q, qd) @ qd, 1e-12)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_bias_acceleration_is_second_derivative_of_fk(name):
    """J̇q̇ = d²/dt² g(q + t q̇) at t = 0 (a check that does not go through J̇)."""
    chain = CHAINS[name]()
    rng = np.random.default_rng(2004)
    h = 1e-4
    qs = random_configurations(chain, 20, rng)
    qds = rng.uniform(-1.5, 1.5, size=qs.shape)
    for q, qd in zip(qs, qds):
        g = [kin.forward_kinematics(chain, q + t * qd) for t in (-h, 0.0, h)]
        fd = (g[0] - 2 * g[1] + g[2]) / h**2
        close(kin.bias_acceleration(chain, q, qd), fd, 1e-6)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_batch_equals_per_sample(name):
    chain = CHAINS[name]()
    rng = np.random.default_rng(2005)
    qs = random_configurations(chain, 9, rng)
    qds = rng.uniform(-1.5, 1.5, size=qs.shape)
    batch = {
        "fk": kin.forward_kinematics(chain, qs),
        "pose": kin.end_effector_pose(chain, qs),
        "jac": kin.jacobian(chain, qs),
        "jdot": kin.jacobian_dot(chain, qs, qds),
        "bias": kin.bias_acceleration(chain, qs, qds),
    }
    m = chain.dof
    expected_shapes = {
        "fk": (9, 3), "pose": (9, 4, 4), "jac": (9, 3, m), "jdot": (9, 3, m), "bias": (9, 3)
    }
    for key, shape in expected_shapes.items():
        assert batch[key].shape == shape, key
    for k, (q, qd) in enumerate(zip(qs, qds)):
        single = {
            "fk": kin.forward_kinematics(chain, q),
            "pose": kin.end_effector_pose(chain, q),
            "jac": kin.jacobian(chain, q),
            "jdot": kin.jacobian_dot(chain, q, qd),
            "bias": kin.bias_acceleration(chain, q, qd),
        }
        for key, value in single.items():
            assert value.shape == expected_shapes[key][1:], key
            np.testing.assert_allclose(batch[key][k], value, rtol=0, atol=1e-14, err_msg=key)


def test_seven_dof_chain_is_a_reasonable_arm():
    """Properties later tests rely on: reach of 1–2 m, full rank at q = 0.3·ones."""
    chain = seven_dof_chain()
    assert chain.dof == 7
    assert chain.is_revolute.tolist() == [True, True, True, False, True, True, True]
    q = 0.3 * np.ones(7)
    sv = np.linalg.svd(kin.jacobian(chain, q), compute_uv=False)
    assert sv[-1] > 0.1 * sv[0]
    reach = np.linalg.norm(kin.forward_kinematics(chain, q) - chain.base_transform[:3, 3])
    assert 1.0 < reach < 2.0
    rng = np.random.default_rng(2006)
    points = kin.forward_kinematics(chain, random_configurations(chain, 500, rng))
    dist = np.linalg.norm(points - chain.base_transform[:3, 3], axis=1)
    assert 1.0 < dist.max() < 2.0


# --- input validation ----------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(3,), (5,), (), (2, 5), (2, 2, 4), (4, 1)])
def test_wrong_shaped_q_raises(shape):
    chain = ref.nasa_4dof()
    q = np.zeros(shape)
    for call in (
        lambda: kin.forward_kinematics(chain, q),
        lambda: kin.end_effector_pose(chain, q),
        lambda: kin.jacobian(chain, q),
        lambda: kin.jacobian_dot(chain, q, np.zeros(4)),
        lambda: kin.bias_acceleration(chain, q, np.zeros(4)),
        lambda: kin.chain_motion(chain, q),
    ):
        with pytest.raises(ValueError):
            call()


@pytest.mark.parametrize("shape", [(3,), (5,), (2, 2, 4)])
def test_wrong_shaped_qd_raises(shape):
    chain = ref.nasa_4dof()
    qd = np.zeros(shape)
    with pytest.raises(ValueError):
        kin.jacobian_dot(chain, np.zeros(4), qd)
    with pytest.raises(ValueError):
        kin.bias_acceleration(chain, np.zeros(4), qd)
