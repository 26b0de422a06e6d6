"""Forward kinematics, positional Jacobian J and its rate J̇ (eqs. (2), (10)–(12)).

All functions accept one configuration, shape ``(m,)``, or a batch, shape
``(N, m)``, and return arrays with the same leading shape. Everything is in
the base frame; the base is fixed (no motion of frame 0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .chain import SerialChain
from .dh import dh_transform
from .vectors import cross, matvec


@dataclass(frozen=True)
class ChainMotion:
    """Frames and their motion along a batch of N joint states.

    Index k = 0 … m of the second axis is frame k (frame 0 = after the base
    transform). Velocities and accelerations are of the frame origins and the
    frames' angular rates, all in the base frame.
    """

    rotations: np.ndarray  # (N, m+1, 3, 3)
    origins: np.ndarray  # (N, m+1, 3) [m]
    omega: np.ndarray  # (N, m+1, 3) [rad/s]
    omega_dot: np.ndarray  # (N, m+1, 3) [rad/s²]
    velocity: np.ndarray  # (N, m+1, 3) [m/s]
    acceleration: np.ndarray  # (N, m+1, 3) [m/s²]
    tool_offset: np.ndarray  # (N, 3): E − origin of frame m [m]

    @property
    def axes(self) -> np.ndarray:
        """Joint axes z_0 … z_{m−1}, shape (N, m, 3)."""
        return self.rotations[:, :-1, :, 2]

    @property
    def ee_position(self) -> np.ndarray:
        return self.origins[:, -1] + self.tool_offset

    @property
    def ee_velocity(self) -> np.ndarray:
        return self.velocity[:, -1] + cross(self.omega[:, -1], self.tool_offset)

    @property
    def ee_acceleration(self) -> np.ndarray:
        w, s = self.omega[:, -1], self.tool_offset
        return self.acceleration[:, -1] + cross(self.omega_dot[:, -1], s) + cross(w, cross(w, s))


def _batch(chain: SerialChain, x, name: str) -> np.ndarray:
    arr = np.asarray(x, dtype=float)
    if arr.shape[-1:] != (chain.dof,) or arr.ndim > 2:
        raise ValueError(f"{name} must have shape ({chain.dof},) or (N, {chain.dof}), got {arr.shape}")
    return arr.reshape(-1, chain.dof)


def chain_motion(chain: SerialChain, q, qd=None, qdd=None) -> ChainMotion:
    """Forward recursion of positions, velocities and accelerations (§6.2).

    ``qd``/``qdd`` default to zero. Units: rad or m per joint type.
    """
    q = _batch(chain, q, "q")
    n = q.shape[0]
    qd = np.zeros_like(q) if qd is None else _batch(chain, qd, "qd")
    qdd = np.zeros_like(q) if qdd is None else _batch(chain, qdd, "qdd")
    m = chain.dof
    rot = np.empty((n, m + 1, 3, 3))
    org = np.empty((n, m + 1, 3))
    w = np.zeros((n, m + 1, 3))
    wd = np.zeros((n, m + 1, 3))
    v = np.zeros((n, m + 1, 3))
    a = np.zeros((n, m + 1, 3))
    rot[:, 0] = chain.base_transform[:3, :3]
    org[:, 0] = chain.base_transform[:3, 3]
    for i, link in enumerate(chain.links):
        if link.joint_type == "revolute":
            step = dh_transform(link.a, link.alpha, link.d, q[:, i] + link.theta)
        else:
            step = dh_transform(link.a, link.alpha, q[:, i] + link.d, link.theta)
        rot[:, i + 1] = rot[:, i] @ step[:, :3, :3]
        org[:, i + 1] = org[:, i] + matvec(rot[:, i], step[:, :3, 3])
        z = rot[:, i, :, 2]
        r = org[:, i + 1] - org[:, i]
        zqd = z * qd[:, i, None]
        if link.joint_type == "revolute":
            w[:, i + 1] = w[:, i] + zqd
            wd[:, i + 1] = wd[:, i] + z * qdd[:, i, None] + cross(w[:, i], zqd)
            v[:, i + 1] = v[:, i] + cross(w[:, i + 1], r)
            a[:, i + 1] = a[:, i] + cross(wd[:, i + 1], r) + cross(w[:, i + 1], cross(w[:, i + 1], r))
        else:
            w[:, i + 1] = w[:, i]
            wd[:, i + 1] = wd[:, i]
            v[:, i + 1] = v[:, i] + cross(w[:, i], r) + zqd
            a[:, i + 1] = (
                a[:, i]
                + cross(wd[:, i], r)
                + cross(w[:, i], cross(w[:, i], r))
                + 2.0 * cross(w[:, i], zqd)
                + z * qdd[:, i, None]
            )
    tool = np.einsum("nij,j->ni", rot[:, -1], chain.tool_transform[:3, 3])
    return ChainMotion(rot, org, w, wd, v, a, tool)


def _squeeze(x: np.ndarray, single: bool) -> np.ndarray:
    return x[0] if single else x


def forward_kinematics(chain: SerialChain, q) -> np.ndarray:
    """End-effector position g(q) in the base frame [m], eq. (2)."""
    single = np.ndim(q) == 1
    return _squeeze(chain_motion(chain, q).ee_position, single)


def end_effector_pose(chain: SerialChain, q) -> np.ndarray:
    """Homogeneous transform of the tool frame in the base frame, eq. (A.7)."""
    single = np.ndim(q) == 1
    mo = chain_motion(chain, q)
    out = np.zeros((mo.origins.shape[0], 4, 4))
    out[:, :3, :3] = mo.rotations[:, -1] @ chain.tool_transform[:3, :3]
    out[:, :3, 3] = mo.ee_position
    out[:, 3, 3] = 1.0
    return _squeeze(out, single)


def jacobian_of_motion(chain: SerialChain, mo: ChainMotion) -> np.ndarray:
    """J, shape (N, 3, m), from an already computed :class:`ChainMotion`."""
    z = mo.axes
    lever = mo.ee_position[:, None, :] - mo.origins[:, :-1]
    jac = np.where(chain.is_revolute[None, :, None], cross(z, lever), z)
    return np.swapaxes(jac, 1, 2)


def jacobian(chain: SerialChain, q) -> np.ndarray:
    """Positional Jacobian J(q) = ∂g/∂q, shape (3, m) or (N, 3, m), eq. (10)."""
    single = np.ndim(q) == 1
    return _squeeze(jacobian_of_motion(chain, chain_motion(chain, q)), single)


def jacobian_dot(chain: SerialChain, q, qd) -> np.ndarray:
    """Analytic time derivative J̇(q, q̇), same shape as :func:`jacobian`."""
    single = np.ndim(q) == 1
    mo = chain_motion(chain, q, qd)
    z = mo.axes
    zdot = cross(mo.omega[:, :-1], z)
    lever = mo.ee_position[:, None, :] - mo.origins[:, :-1]
    lever_dot = mo.ee_velocity[:, None, :] - mo.velocity[:, :-1]
    rev = cross(zdot, lever) + cross(z, lever_dot)
    jd = np.where(chain.is_revolute[None, :, None], rev, zdot)
    return _squeeze(np.swapaxes(jd, 1, 2), single)


def bias_acceleration(chain: SerialChain, q, qd) -> np.ndarray:
    """J̇ q̇: the end-effector acceleration at q̈ = 0 [m/s²], eq. (12)."""
    single = np.ndim(q) == 1
    return _squeeze(chain_motion(chain, q, qd).ee_acceleration, single)
