"""Forward kinematics, positional Jacobian J and its rate J̇ (eqs. (2), (10)–(12)).

All functions accept one configuration, shape ``(m,)``, or a batch, shape
``(N, m)``, and return arrays with the same leading shape. Everything is in
the base frame; the base is fixed (no motion of frame 0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .chain import SerialChain
from .transforms import axis_rotations
from .vectors import cross, matvec


@dataclass(frozen=True)
class ChainMotion:
    """Frames and their motion along a batch of N joint states.

    Index k = 0 … m of the second axis of the frame arrays is body k's frame
    (k = 0: frame 0, the base). Velocities and accelerations are of the frame
    origins and the frames' angular rates; everything in the base frame.
    """

    rotations: np.ndarray  # (N, m+1, 3, 3)
    origins: np.ndarray  # (N, m+1, 3) [m]
    omega: np.ndarray  # (N, m+1, 3) [rad/s]
    omega_dot: np.ndarray  # (N, m+1, 3) [rad/s²]
    velocity: np.ndarray  # (N, m+1, 3) [m/s]
    acceleration: np.ndarray  # (N, m+1, 3) [m/s²]
    axes: np.ndarray  # (N, m, 3) joint axes z_i (unit)
    joint_points: np.ndarray  # (N, m, 3) joint frame origins: a point on each axis [m]
    tool_offset: np.ndarray  # (N, 3): E − origin of body m's frame [m]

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
    inputs are carried through (complex-step differentiation). The frames are
    chained joint by joint (body i = body i−1 · placement_i · motion_i(q_i));
    the rates are sums over the joints inboard of each body, for all joints
    at once, with ω_{i−1}, ω̇_{i−1} of the parent body:

    * ω_i = ω_{i−1} + z_i q̇_i,  ω̇_i = ω̇_{i−1} + z_i q̈_i + ω_{i−1} × z_i q̇_i (revolute);
    * with L_i = o_i − o_{i−1}: v_i = v_{i−1} + ω_{i−1} × L_i (+ z_i q̇_i, prismatic),
      a_i = a_{i−1} + ω̇_{i−1} × L_i + ω_{i−1} × (ω_{i−1} × L_i) (+ 2 ω_{i−1} × z_i q̇_i + z_i q̈_i).
    """
    q = _batch(chain, q, "q")
    n, m = q.shape
    rev = chain.is_revolute
    rot = np.empty((n, m + 1, 3, 3), dtype=q.dtype)
    org = np.empty((n, m + 1, 3), dtype=q.dtype)
    axes = np.empty((n, m, 3), dtype=q.dtype)
    points = np.empty((n, m, 3), dtype=q.dtype)
    rot[:, 0] = chain.base_transform[:3, :3]
    org[:, 0] = chain.base_transform[:3, 3]
    for i, link in enumerate(chain.links):
        joint_rot = rot[:, i] @ link.placement[:3, :3]
        points[:, i] = org[:, i] + rot[:, i] @ link.placement[:3, 3]
        axes[:, i] = joint_rot @ link.axis
        if rev[i]:
            rot[:, i + 1] = joint_rot @ axis_rotations(link.axis, q[:, i])
            org[:, i + 1] = points[:, i]
        else:
            rot[:, i + 1] = joint_rot
            org[:, i + 1] = points[:, i] + axes[:, i] * q[:, i, None]
    tool = matvec(rot[:, -1], chain.tool_transform[:3, 3])
    if qd is None and qdd is None:
        zeros = np.zeros((n, m + 1, 3), dtype=q.dtype)
        return ChainMotion(rot, org, zeros, zeros, zeros, zeros, axes, points, tool)
    qd = np.zeros_like(q) if qd is None else _batch(chain, qd, "qd")
    qdd = np.zeros_like(q) if qdd is None else _batch(chain, qdd, "qdd")
    zeros = np.zeros((n, m + 1, 3), dtype=np.result_type(q, qd, qdd))
    pri = ~rev
    zqd = axes * qd[:, :, None]
    zqdd = axes * qdd[:, :, None]
    w = zeros.copy()
    w[:, 1:] = np.cumsum(zqd * rev[None, :, None], axis=1)
    w_in = w[:, :-1]  # ω of each joint's parent body
    wd = zeros.copy()
    wd[:, 1:] = np.cumsum((zqdd + cross(w_in, zqd)) * rev[None, :, None], axis=1)
    wd_in = wd[:, :-1]
    lever = org[:, 1:] - org[:, :-1]
    dv = cross(w_in, lever) + zqd * pri[None, :, None]
    da = cross(wd_in, lever) + cross(w_in, cross(w_in, lever))
    da += (2.0 * cross(w_in, zqd) + zqdd) * pri[None, :, None]
    v = zeros.copy()
    v[:, 1:] = np.cumsum(dv, axis=1)
    a = zeros.copy()
    a[:, 1:] = np.cumsum(da, axis=1)
    return ChainMotion(rot, org, w, wd, v, a, axes, points, tool)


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
    lever = mo.ee_position[:, None, :] - mo.joint_points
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
    zdot = cross(mo.omega[:, :-1], z)  # the axis turns with the parent body
    lever = mo.ee_position[:, None, :] - mo.joint_points
    lever_dot = mo.ee_velocity[:, None, :] - mo.velocity[:, 1:]  # a revolute joint's point moves with its body
    rev = cross(zdot, lever) + cross(z, lever_dot)
    jd = np.where(chain.is_revolute[None, :, None], rev, zdot)
    return _squeeze(np.swapaxes(jd, 1, 2), single)


def bias_acceleration(chain: SerialChain, q, qd) -> np.ndarray:
    """J̇ q̇: the end-effector acceleration at q̈ = 0 [m/s²], eq. (12)."""
    single = np.ndim(q) == 1
    return _squeeze(chain_motion(chain, q, qd).ee_acceleration, single)
