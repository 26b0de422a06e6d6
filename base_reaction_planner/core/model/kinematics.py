"""Forward kinematics, positional Jacobian J and its rate J̇ (eqs. (2), (10)–(12)); the angular rows J_ω.

All functions accept one configuration, shape ``(m,)``, or a batch, shape
``(N, m)``, and return arrays with the same leading shape. Everything is in
the base frame; the base is fixed (no motion of frame 0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.model.chain import SerialChain
from base_reaction_planner.core.model.vectors import cross, matvec


@dataclass(frozen=True)
class ChainFrames:
    """Body frames and joint axes along a batch of N configurations (the position level).

    Index k = 0 … m of the second axis of ``rotations``/``origins`` is body
    k's frame (k = 0: frame 0, the base); everything in the base frame.
    """

    rotations: np.ndarray  # (N, m+1, 3, 3)
    origins: np.ndarray  # (N, m+1, 3) [m]
    axes: np.ndarray  # (N, m, 3) joint axes z_i (unit)
    joint_points: np.ndarray  # (N, m, 3) joint frame origins: a point on each axis [m]
    tool_offset: np.ndarray  # (N, 3): E − origin of body m's frame [m]

    @property
    def ee_position(self) -> np.ndarray:
        return self.origins[:, -1] + self.tool_offset

    def tile(self, count: int) -> "ChainFrames":
        """The same frames repeated ``count`` times along the batch axis (for several rate sets)."""
        if count == 1:
            return self
        return ChainFrames(*(np.tile(x, (count,) + (1,) * (x.ndim - 1)) for x in
                             (self.rotations, self.origins, self.axes, self.joint_points, self.tool_offset)))


@dataclass(frozen=True)
class ChainMotion(ChainFrames):
    """Frames plus the velocities and accelerations of the frame origins and the frames' angular rates."""

    omega: np.ndarray = None  # (N, m+1, 3) [rad/s]
    omega_dot: np.ndarray = None  # (N, m+1, 3) [rad/s²]
    velocity: np.ndarray = None  # (N, m+1, 3) [m/s]
    acceleration: np.ndarray = None  # (N, m+1, 3) [m/s²]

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


def chain_frames(chain: SerialChain, q) -> ChainFrames:
    """Body frames for configurations q, (m,) or (N, m): body i = body i−1 · placement_i · motion_i(q_i).

    Units: rad or m per joint type. Complex inputs are carried through
    (complex-step differentiation).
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
            # R·Rot(k, q) = R + sin q · R K + (1 − cos q) · R K² (Rodrigues), K = [k]×
            skew, skew2 = axis_skews(link.axis)
            s, c = np.sin(q[:, i])[:, None, None], np.cos(q[:, i])[:, None, None]
            rot[:, i + 1] = joint_rot + s * (joint_rot @ skew) + (1.0 - c) * (joint_rot @ skew2)
            org[:, i + 1] = points[:, i]
        else:
            rot[:, i + 1] = joint_rot
            org[:, i + 1] = points[:, i] + axes[:, i] * q[:, i, None]
    tool = matvec(rot[:, -1], chain.tool_transform[:3, 3])
    return ChainFrames(rot, org, axes, points, tool)


def axis_skews(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K, K²) for a unit axis k: K = [k]×, the cross-product matrix of Rodrigues' formula."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return k, k @ k


def chain_rates(chain: SerialChain, frames: ChainFrames, qd=None, qdd=None) -> ChainMotion:
    """Velocities and accelerations of every body for given frames (§6.2), N rate sets for N frames.

    ``qd``/``qdd`` default to zero. The rates are sums over the joints
    inboard of each body, for all joints at once, with ω_{i−1}, ω̇_{i−1} of
    the parent body:

    * ω_i = ω_{i−1} + z_i q̇_i,  ω̇_i = ω̇_{i−1} + z_i q̈_i + ω_{i−1} × z_i q̇_i (revolute);
    * with L_i = o_i − o_{i−1}: v_i = v_{i−1} + ω_{i−1} × L_i (+ z_i q̇_i, prismatic),
      a_i = a_{i−1} + ω̇_{i−1} × L_i + ω_{i−1} × (ω_{i−1} × L_i) (+ 2 ω_{i−1} × z_i q̇_i + z_i q̈_i).
    """
    axes, org = frames.axes, frames.origins
    n, m = axes.shape[:2]
    qd = np.zeros((n, m), dtype=axes.dtype) if qd is None else _batch(chain, qd, "qd")
    qdd = np.zeros_like(qd) if qdd is None else _batch(chain, qdd, "qdd")
    if qd.shape[0] != n or qdd.shape[0] != n:
        raise ValueError(f"{n} frames but {qd.shape[0]} velocity and {qdd.shape[0]} acceleration sets")
    rev = chain.is_revolute[None, :, None]
    pri = ~rev
    zeros = np.zeros((n, m + 1, 3), dtype=np.result_type(axes, qd, qdd))
    zqd = axes * qd[:, :, None]
    zqdd = axes * qdd[:, :, None]
    w = zeros.copy()
    w[:, 1:] = np.cumsum(zqd * rev, axis=1)
    w_in = w[:, :-1]  # ω of each joint's parent body
    wd = zeros.copy()
    wd[:, 1:] = np.cumsum((zqdd + cross(w_in, zqd)) * rev, axis=1)
    wd_in = wd[:, :-1]
    lever = org[:, 1:] - org[:, :-1]
    dv = cross(w_in, lever) + zqd * pri
    da = cross(wd_in, lever) + cross(w_in, cross(w_in, lever))
    da += (2.0 * cross(w_in, zqd) + zqdd) * pri
    v = zeros.copy()
    v[:, 1:] = np.cumsum(dv, axis=1)
    a = zeros.copy()
    a[:, 1:] = np.cumsum(da, axis=1)
    return ChainMotion(frames.rotations, org, axes, frames.joint_points, frames.tool_offset, w, wd, v, a)


def chain_motion(chain: SerialChain, q, qd=None, qdd=None) -> ChainMotion:
    """Frames, velocities and accelerations for states (q, q̇, q̈): :func:`chain_frames` then :func:`chain_rates`."""
    return chain_rates(chain, chain_frames(chain, q), qd, qdd)


def _squeeze(x: np.ndarray, single: bool) -> np.ndarray:
    return x[0] if single else x


def _frames(chain: SerialChain, q) -> ChainFrames:
    """:func:`chain_frames`, by the compiled kernel (:mod:`.compiled`) for real q when Numba is on: the
    problem asks for g(q₀) several times per plan, one state at a time."""
    from base_reaction_planner.core.model import compiled  # noqa: PLC0415 - compiled imports this module

    arr = np.asarray(q)
    if compiled.enabled() and not np.iscomplexobj(arr) and arr.shape[-1:] == (chain.dof,) and arr.ndim <= 2:
        return compiled.frames(chain, arr.reshape(-1, chain.dof))
    return chain_frames(chain, q)


def forward_kinematics(chain: SerialChain, q) -> np.ndarray:
    """End-effector position g(q) in the base frame [m], eq. (2)."""
    single = np.ndim(q) == 1
    return _squeeze(_frames(chain, q).ee_position, single)


def end_effector_pose(chain: SerialChain, q) -> np.ndarray:
    """Homogeneous transform of the tool frame in the base frame, eq. (A.7)."""
    single = np.ndim(q) == 1
    mo = _frames(chain, q)
    out = np.zeros((mo.origins.shape[0], 4, 4))
    out[:, :3, :3] = mo.rotations[:, -1] @ chain.tool_transform[:3, :3]
    out[:, :3, 3] = mo.ee_position
    out[:, 3, 3] = 1.0
    return _squeeze(out, single)


def jacobian_of_motion(chain: SerialChain, mo: ChainFrames) -> np.ndarray:
    """J, shape (N, 3, m), from already computed :class:`ChainFrames` (or a :class:`ChainMotion`)."""
    z = mo.axes
    lever = mo.ee_position[:, None, :] - mo.joint_points
    jac = np.where(chain.is_revolute[None, :, None], cross(z, lever), z)
    return np.swapaxes(jac, 1, 2)


def jacobian(chain: SerialChain, q) -> np.ndarray:
    """Positional Jacobian J(q) = ∂g/∂q, shape (3, m) or (N, 3, m), eq. (10)."""
    single = np.ndim(q) == 1
    return _squeeze(jacobian_of_motion(chain, chain_frames(chain, q)), single)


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


def angular_jacobian_of_motion(chain: SerialChain, mo: ChainFrames) -> np.ndarray:
    """J_ω, shape (N, 3, m): the tool frame's angular velocity per joint rate, z_i (revolute) or 0 (prismatic)."""
    jac = np.where(chain.is_revolute[None, :, None], mo.axes, 0.0)
    return np.swapaxes(jac, 1, 2)


def angular_jacobian_dot(chain: SerialChain, mo: ChainMotion) -> np.ndarray:
    """J̇_ω (N, 3, m) at the motion's rates: ż_i = ω_{i−1} × z_i (revolute), 0 (prismatic)."""
    zdot = cross(mo.omega[:, :-1], mo.axes)
    return np.swapaxes(np.where(chain.is_revolute[None, :, None], zdot, 0.0), 1, 2)
