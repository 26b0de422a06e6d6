"""The pose path: the tool point on the straight line of eq. (9), the tool frame turning about one fixed axis.

Both move under one normalised speed law σ(t) = s(t)/L ∈ [0, 1], so they
start and stop together:

    r(σ) = r_i + σ (r_f − r_i),   R(σ) = exp(σ [φ]×) R_i,

with φ = θ k̂ the rotation vector of R_f R_iᵀ (the shortest rotation from the
start to the goal orientation, θ ∈ [0, π]; at θ = π either half turn is
shortest and one is taken). The path parameter s is the tool point's arc
length, L = D = |r_f − r_i| [m], or, when the point stays put (D = 0), the
turn angle, L = θ [rad]. In the base frame the twist and its rate are

    v = (r_f − r_i)/L ṡ,  ω = φ/L ṡ,   v̇ = (r_f − r_i)/L s̈,  ω̇ = φ/L s̈

(the axis is fixed, so no other term).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.model.rotations import rotation_matrix, rotation_vector
from base_reaction_planner.core.task import pose_targets
from base_reaction_planner.core.timing.law import TimingLaw


@dataclass(frozen=True)
class PosePath:
    """Tool point and tool orientation from (start, start_rotation) to (goal, goal_rotation), base frame."""

    start: np.ndarray  # r_i [m]
    goal: np.ndarray  # r_f [m]
    start_rotation: np.ndarray  # R_i (3, 3)
    goal_rotation: np.ndarray  # R_f (3, 3)
    timing: TimingLaw | None  # s(t) over [0, L]; None: the geometry only (:meth:`at`)

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", np.asarray(self.start, dtype=float).reshape(3))
        object.__setattr__(self, "goal", np.asarray(self.goal, dtype=float).reshape(3))
        object.__setattr__(self, "start_rotation", np.asarray(self.start_rotation, dtype=float).reshape(3, 3))
        object.__setattr__(self, "goal_rotation", np.asarray(self.goal_rotation, dtype=float).reshape(3, 3))

    @property
    def duration(self) -> float:
        return self.timing.duration

    @property
    def distance(self) -> float:
        """D = |r_f − r_i| [m]."""
        return float(np.linalg.norm(self.goal - self.start))

    @property
    def turn(self) -> np.ndarray:
        """φ = θ k̂ [rad], the rotation vector of R_f R_iᵀ (base frame)."""
        return rotation_vector(self.goal_rotation @ self.start_rotation.T)

    @property
    def angle(self) -> float:
        """θ = |φ| [rad]."""
        return float(np.linalg.norm(self.turn))

    @property
    def length(self) -> float:
        """L: D [m] if the point moves, else θ [rad]."""
        distance = self.distance
        return distance if distance > 0.0 else self.angle

    def tangent(self) -> np.ndarray:
        """(6,) d(r, orientation)/ds = [(r_f − r_i)/L, φ/L] (zero for L = 0)."""
        length = self.length
        if length == 0.0:
            return np.zeros(6)
        return np.concatenate([self.goal - self.start, self.turn]) / length

    def at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(pose targets (K, 12), d/ds of (r, orientation) (K, 6)) at path parameters s: no timing law needed."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        length = self.length
        sigma = s / length if length > 0.0 else np.zeros_like(s)
        positions = self.start + sigma[:, None] * (self.goal - self.start)
        rotations = rotation_matrix(sigma[:, None] * self.turn) @ self.start_rotation
        return pose_targets(positions, rotations), np.tile(self.tangent(), (s.size, 1))

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(targets (N, 12), twist (N, 6), twist rate (N, 6)) at times t [s]: [v; ω] and [v̇; ω̇]."""
        s, sd, sdd = (np.atleast_1d(x) for x in self.timing.evaluate(t))
        targets, tangent = self.at(s)
        return targets, tangent * sd[:, None], tangent * sdd[:, None]
