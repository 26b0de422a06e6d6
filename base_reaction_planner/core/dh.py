"""Standard Denavit–Hartenberg transforms, eqs. (A.2)–(A.6)."""

from __future__ import annotations

import numpy as np


def dh_transform(a, alpha, d, theta) -> np.ndarray:
    """Homogeneous transform Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α).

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


def xyz_rpy_transform(xyz, rpy) -> np.ndarray:
    """Homogeneous transform from a translation [m] and roll-pitch-yaw [rad].

    Same convention as URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
    """
    x, y, z = (float(v) for v in xyz)
    r, p, w = (float(v) for v in rpy)
    cr, sr, cp, sp, cw, sw = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(w), np.sin(w)
    rot = np.array(
        [
            [cw * cp, cw * sp * sr - sw * cr, cw * sp * cr + sw * sr],
            [sw * cp, sw * sp * sr + cw * cr, sw * sp * cr - cw * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )
    out = np.eye(4)
    out[:3, :3] = rot
    out[:3, 3] = (x, y, z)
    return out
