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
    arr = np.asarray(x)
    arr = arr if np.iscomplexobj(arr) else arr.astype(float)  # complex: complex-step derivatives
    if arr.shape[-1:] != (chain.dof,) or arr.ndim > 2:
        raise ValueError(f"{name} must have shape ({chain.dof},) or (N, {chain.dof}), got {arr.shape}")
    return arr.reshape(-1, chain.dof)


def chain_motion(chain: SerialChain, q, qd=None, qdd=None) -> ChainMotion:
    """Forward recursion of positions, velocities and accelerations (§6.2).

    ``qd``/``qdd`` default to zero. Units: rad or m per joint type. Complex
    inputs are carried through (complex-step differentiation). The
    transforms are chained joint by joint; the rate recursions are sums over
    the joints inboard of each frame, evaluated for all joints at once.
    """
    q = _batch(chain, q, "q")
    n, m = q.shape
    rev = chain.is_revolute
    dh = chain.dh_table
    theta = np.where(rev, q + dh[:, 3], dh[:, 3])
    d = np.where(rev, dh[:, 2], q + dh[:, 2])
    steps = dh_transform(dh[:, 0], dh[:, 1], d, theta)  # (N, m, 4, 4)
    frames = np.empty((n, m + 1, 4, 4), dtype=q.dtype)
    frames[:, 0] = chain.base_transform
    for i in range(m):
        frames[:, i + 1] = frames[:, i] @ steps[:, i]
    rot = frames[:, :, :3, :3]
    org = frames[:, :, :3, 3]
    tool = matvec(rot[:, -1], chain.tool_transform[:3, 3])
    if qd is None and qdd is None:
        zeros = np.zeros((n, m + 1, 3), dtype=q.dtype)
        return ChainMotion(rot, org, zeros, zeros, zeros, zeros, tool)
    qd = np.zeros_like(q) if qd is None else _batch(chain, qd, "qd")
    qdd = np.zeros_like(q) if qdd is None else _batch(chain, qdd, "qdd")
    zeros = np.zeros((n, m + 1, 3), dtype=np.result_type(q, qd, qdd))
    z = rot[:, :-1, :, 2]  # joint axes z_0 … z_{m−1}
    lever = org[:, 1:] - org[:, :-1]  # r_j = p_{j+1} − p_j
    pri = ~rev
    zqd = z * qd[:, :, None]
    zqdd = z * qdd[:, :, None]
    w = zeros.copy()
    w[:, 1:] = np.cumsum(zqd * rev[None, :, None], axis=1)
    wd = zeros.copy()
    wd[:, 1:] = np.cumsum((zqdd + cross(w[:, :-1], zqd)) * rev[None, :, None], axis=1)
    w_out, wd_out = w[:, 1:], wd[:, 1:]  # ω, ω̇ of frame j+1 (= of frame j across a prismatic joint)
    dv = cross(w_out, lever) + zqd * pri[None, :, None]
    da = cross(wd_out, lever) + cross(w_out, cross(w_out, lever))
    da += (2.0 * cross(w_out, zqd) + zqdd) * pri[None, :, None]
    v = zeros.copy()
    v[:, 1:] = np.cumsum(dv, axis=1)
    a = zeros.copy()
    a[:, 1:] = np.cumsum(da, axis=1)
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
