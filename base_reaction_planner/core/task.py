"""The task the end effector follows: its point (the report's, n = 3) or its whole pose (n = 6).

A :class:`TaskSpace` supplies, for n task rows, what eqs. (18)–(20) need:
the residual of eq. (18), the Jacobian J (n × m) and the bias J̇ q̇ of eq. (20).

* ``position``: targets (N, 3), the tool point r [m] in the base frame; J the
  positional Jacobian; residual r − g(q).
* ``pose``: targets (N, 12), the tool point [m] then the tool frame's
  rotation matrix R (row-major) in the base frame; J the geometric Jacobian
  (linear rows, then the angular rows z_i for a revolute joint, 0 for a
  prismatic one); residual (r − g(q), φ) with φ [rad] the rotation vector of
  R_target R(q)ᵀ, so a Newton step J Δq = residual turns the tool onto the
  target to first order; the angular bias is the tool frame's ω̇ at q̈ = 0.

The tool frame is the last body's frame times ``chain.tool_transform``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.model.chain import SerialChain
from base_reaction_planner.core.model.kinematics import (
    ChainFrames,
    ChainMotion,
    angular_jacobian_dot,
    angular_jacobian_of_motion,
    chain_motion,
    jacobian_dot,
    jacobian_of_motion,
)
from base_reaction_planner.core.model.rotations import matrix_quaternion, rotation_vector

POSITION = "position"
POSE = "pose"
TASKS = (POSITION, POSE)
"""Task names a request may give."""

DIMENSIONS = {POSITION: 3, POSE: 6}
"""n, the task's number of rows (of J, of the residual)."""


def pose_targets(positions: np.ndarray, rotations: np.ndarray) -> np.ndarray:
    """(N, 12) pose targets from positions (N, 3) [m] and rotation matrices (N, 3, 3)."""
    positions = np.asarray(positions, dtype=float).reshape(-1, 3)
    return np.hstack([positions, np.asarray(rotations, dtype=float).reshape(positions.shape[0], 9)])


@dataclass(frozen=True)
class TaskSpace:
    """Task ``name`` (one of :data:`TASKS`) of a chain whose tool frame is ``tool_rotation`` in the last body."""

    name: str
    tool_rotation: np.ndarray  # (3, 3)

    @classmethod
    def of(cls, name: str, chain: SerialChain) -> "TaskSpace":
        if name not in TASKS:
            raise ValueError(f"unknown task {name!r}; known tasks: {', '.join(TASKS)}")
        return cls(name, np.array(chain.tool_transform[:3, :3], dtype=float))

    @property
    def dim(self) -> int:
        """n: rows of J and of the residual."""
        return DIMENSIONS[self.name]

    @property
    def width(self) -> int:
        """Numbers per target: 3 (position) or 12 (position and rotation matrix)."""
        return 3 if self.name == POSITION else 12

    def targets(self, targets) -> np.ndarray:
        """``targets`` as an (N, width) array."""
        return np.asarray(targets, dtype=float).reshape(-1, self.width)

    def tool_rotations(self, frames: ChainFrames) -> np.ndarray:
        """(N, 3, 3): the tool frame's orientation in the base frame."""
        return frames.rotations[:, -1] @ self.tool_rotation

    def coordinates(self, frames: ChainFrames) -> np.ndarray:
        """(N, width): where the tool is, laid out as targets are."""
        if self.name == POSITION:
            return frames.ee_position
        return pose_targets(frames.ee_position, self.tool_rotations(frames))

    def error(self, targets, frames: ChainFrames) -> np.ndarray:
        """(N, n) residual of eq. (18): target − actual (for the pose, φ of R_target R(q)ᵀ [rad])."""
        targets = self.targets(targets)
        linear = targets[:, :3] - frames.ee_position
        if self.name == POSITION:
            return linear
        goal = targets[:, 3:].reshape(-1, 3, 3)
        return np.hstack([linear, rotation_vector(goal @ np.swapaxes(self.tool_rotations(frames), 1, 2))])

    def error_norm(self, residual: np.ndarray) -> np.ndarray:
        """(N,): the larger of |position error| [m] and |orientation error| [rad]."""
        out = np.linalg.norm(residual[:, :3], axis=1)
        if self.name == POSE:
            out = np.maximum(out, np.linalg.norm(residual[:, 3:], axis=1))
        return out

    def orientation_error(self, targets, frames: ChainFrames) -> np.ndarray:
        """(N,) angle [rad] between the target and the actual tool orientation (0 for the position task)."""
        if self.name == POSITION:
            return np.zeros(frames.origins.shape[0])
        return np.linalg.norm(self.error(targets, frames)[:, 3:], axis=1)

    def difference(self, targets) -> np.ndarray:
        """(N − 1, n): displacement from each target to the next (φ of R_{k+1} R_kᵀ for the rotation)."""
        targets = self.targets(targets)
        linear = np.diff(targets[:, :3], axis=0)
        if self.name == POSITION:
            return linear
        rot = targets[:, 3:].reshape(-1, 3, 3)
        return np.hstack([linear, rotation_vector(rot[1:] @ np.swapaxes(rot[:-1], 1, 2))])

    def jacobian(self, chain: SerialChain, frames: ChainFrames) -> np.ndarray:
        """J (N, n, m) at the frames (complex frames give a complex J)."""
        linear = jacobian_of_motion(chain, frames)
        if self.name == POSITION:
            return linear
        return np.concatenate([linear, angular_jacobian_of_motion(chain, frames)], axis=1)

    def jacobian_dot(self, chain: SerialChain, q, qd) -> np.ndarray:
        """J̇ (N, n, m) at states (q, q̇)."""
        linear = jacobian_dot(chain, q, qd).reshape(-1, 3, chain.dof)
        if self.name == POSITION:
            return linear
        return np.concatenate([linear, angular_jacobian_dot(chain, chain_motion(chain, q, qd))], axis=1)

    def bias(self, motion: ChainMotion) -> np.ndarray:
        """J̇ q̇ (N, n): the task acceleration of the motion's rates at q̈ = 0 (motion computed with q̈ = 0)."""
        if self.name == POSITION:
            return motion.ee_acceleration
        return np.hstack([motion.ee_acceleration, motion.omega_dot[:, -1]])

    def describe(self, target) -> str:
        """A target in words, for messages."""
        target = np.asarray(target, dtype=float).reshape(self.width)
        where = f"the end effector at {np.array2string(target[:3], precision=4)} m"
        if self.name == POSITION:
            return where
        quat = matrix_quaternion(target[3:].reshape(3, 3))
        return f"{where} with orientation (x, y, z, w) = {np.array2string(quat, precision=4)}"
