"""The straight end-effector line r(t) = r_i + s(t) u, eq. (9)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.model.vectors import norm
from base_reaction_planner.core.timing.law import TimingLaw


@dataclass(frozen=True)
class StraightLinePath:
    """End-effector point moving along a line in the base frame under a timing law."""

    start: np.ndarray  # r_i [m]
    goal: np.ndarray  # r_f [m]
    timing: TimingLaw

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", np.asarray(self.start, dtype=float).reshape(3))
        object.__setattr__(self, "goal", np.asarray(self.goal, dtype=float).reshape(3))

    @property
    def duration(self) -> float:
        return self.timing.duration

    @property
    def direction(self) -> np.ndarray:
        """Unit vector u from r_i to r_f (zero for D = 0)."""
        delta = self.goal - self.start
        length = norm(delta)
        return delta / length if length > 0.0 else np.zeros(3)

    def at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(r, dr/ds), each (K, 3), at arc lengths s [m]: the geometry alone, no timing law needed."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        u = self.direction
        return self.start + s[:, None] * u, np.tile(u, (s.size, 1))

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(r, v, v̇), each (N, 3), at times t [s] (a scalar gives N = 1)."""
        s, sd, sdd = (np.atleast_1d(x) for x in self.timing.evaluate(t))
        u = self.direction
        return self.start + s[:, None] * u, sd[:, None] * u, sdd[:, None] * u
