"""Batched rotations: unit quaternions (x, y, z, w, ROS's order), rotation vectors and matrices.

A rotation vector φ = θ k̂ is the rotation by θ [rad] about the unit axis k̂;
``rotation_vector`` is the inverse of ``rotation_matrix`` with θ ∈ [0, π].
Everything acts on column vectors, in the frame the matrices are expressed in.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

QUATERNION_TOLERANCE = 1e-3
"""A quaternion whose norm differs from 1 by more than this is not taken as a rotation."""


def quaternion_norm_error(quaternion) -> float:
    """| ‖q‖ − 1 | of a quaternion (4,)."""
    return abs(float(np.linalg.norm(np.asarray(quaternion, dtype=float))) - 1.0)


def quaternion_matrix(quaternion) -> np.ndarray:
    """R (3, 3) of the quaternion (x, y, z, w), normalised first."""
    return Rotation.from_quat(np.asarray(quaternion, dtype=float)).as_matrix()


def matrix_quaternion(rotations) -> np.ndarray:
    """(..., 4) quaternions (x, y, z, w) with w ≥ 0 of rotation matrices (..., 3, 3)."""
    rotations = np.asarray(rotations, dtype=float)
    quat = Rotation.from_matrix(rotations.reshape(-1, 3, 3)).as_quat()
    quat *= np.where(quat[:, 3:] < 0.0, -1.0, 1.0)
    return quat.reshape(rotations.shape[:-2] + (4,))


def rotation_vector(rotations) -> np.ndarray:
    """φ (..., 3) [rad] with exp([φ]×) = R for rotation matrices (..., 3, 3); |φ| ≤ π."""
    rotations = np.asarray(rotations, dtype=float)
    vec = Rotation.from_matrix(rotations.reshape(-1, 3, 3)).as_rotvec()
    return vec.reshape(rotations.shape[:-2] + (3,))


def rotation_matrix(vectors) -> np.ndarray:
    """exp([φ]×) (..., 3, 3) of rotation vectors φ (..., 3) [rad]."""
    vectors = np.asarray(vectors, dtype=float)
    return Rotation.from_rotvec(vectors.reshape(-1, 3)).as_matrix().reshape(vectors.shape[:-1] + (3, 3))
