"""Homogeneous transforms: URDF's xyz/rpy, rotation about an axis, the DH product (A.2)–(A.6).

Rotations act on column vectors; a transform T maps coordinates in its child
frame to coordinates in its parent frame: p_parent = R p_child + t.
"""

from __future__ import annotations

import numpy as np


def rpy_rotation(rpy) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll), URDF's convention [rad]."""
    r, p, w = (float(v) for v in rpy)
    cr, sr, cp, sp, cw, sw = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(w), np.sin(w)
    return np.array(
        [
            [cw * cp, cw * sp * sr - sw * cr, cw * sp * cr + sw * sr],
            [sw * cp, sw * sp * sr + cw * cr, sw * sp * cr - cw * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def xyz_rpy_transform(xyz, rpy) -> np.ndarray:
    """Homogeneous transform from a translation [m] and roll-pitch-yaw [rad] (URDF ``<origin>``)."""
    out = np.eye(4)
    out[:3, :3] = rpy_rotation(rpy)
    out[:3, 3] = [float(v) for v in xyz]
    return out


def translation(xyz) -> np.ndarray:
    """Pure translation [m]."""
    out = np.eye(4)
    out[:3, 3] = [float(v) for v in xyz]
    return out


def axis_rotations(axis: np.ndarray, angles) -> np.ndarray:
    """Rotations by ``angles`` (N,) about the unit ``axis`` (3,), shape (N, 3, 3) (Rodrigues).

    Complex angles are carried through (complex-step differentiation).
    """
    angles = np.asarray(angles)
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


def dh_transform(a, alpha, d, theta) -> np.ndarray:
    """Standard DH transform Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α), eqs. (A.2)–(A.6).

    Arguments broadcast against each other; the result has shape ``(..., 4, 4)``.
    Lengths in m, angles in rad.
    """
    a, alpha, d, theta = (np.asarray(x) for x in (a, alpha, d, theta))
    shape = np.broadcast_shapes(a.shape, alpha.shape, d.shape, theta.shape)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    out = np.zeros(shape + (4, 4), dtype=np.result_type(a, alpha, d, theta, float))
    out[..., 0, 0] = ct
    out[..., 0, 1] = -st * ca
    out[..., 0, 2] = st * sa
    out[..., 0, 3] = a * ct
    out[..., 1, 0] = st
    out[..., 1, 1] = ct * ca
    out[..., 1, 2] = -ct * sa
    out[..., 1, 3] = a * st
    out[..., 2, 1] = sa
    out[..., 2, 2] = ca
    out[..., 2, 3] = d
    out[..., 3, 3] = 1.0
    return out


def inverse(transform: np.ndarray) -> np.ndarray:
    """Inverse of a rigid homogeneous transform."""
    out = np.eye(4)
    rot = transform[:3, :3]
    out[:3, :3] = rot.T
    out[:3, 3] = -rot.T @ transform[:3, 3]
    return out
