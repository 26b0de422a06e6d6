"""Piecewise-polynomial motion of the redundant joints: q̇_r = C f(τ), eqs. (23)–(25).

On segment j, with local time τ = t − t_j and f(τ) = [1, τ, …, τ^k]ᵀ,
q̇_r = C_j f(τ), q_r = q_r(t_j) + C_j F(τ) with F = ∫f, q̈_r = C_j ḟ(τ).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np


def shape_functions(tau, degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(F, f, ḟ), each (N, k+1): ∫f, f = [1, τ, …, τ^k] and its derivative, at τ [s]."""
    tau = np.atleast_1d(np.asarray(tau, dtype=float))[:, None]
    j = np.arange(degree + 1)[None, :]
    f = tau**j
    big_f = tau ** (j + 1) / (j + 1)
    fdot = np.where(j > 0, j * tau ** np.maximum(j - 1, 0), 0.0)
    return big_f, f, fdot


@lru_cache(maxsize=64)
def shape_at(tau: float, degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(F, f, ḟ) at one τ, each (k+1,), read-only and kept: every step of a plan but the last has one length."""
    out = tuple(x[0] for x in shape_functions(tau, degree))
    for x in out:
        x.flags.writeable = False
    return out


@dataclass(frozen=True)
class Segment:
    start: float  # t_j [s]
    end: float  # t_{j+1} [s]
    position: np.ndarray  # q_r(t_j), (r,)
    coefficients: np.ndarray  # C_j, (r, k+1)

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_r, q̇_r, q̈_r), each (N, r), at times t inside the segment."""
        big_f, f, fdot = shape_functions(np.asarray(t) - self.start, self.coefficients.shape[1] - 1)
        c = self.coefficients
        return self.position + big_f @ c.T, f @ c.T, fdot @ c.T

    def end_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_r, q̇_r, q̈_r) at the segment's end (computed once)."""
        return self._end_state

    @cached_property
    def _end_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        big_f, f, fdot = shape_at(float(self.end - self.start), self.coefficients.shape[1] - 1)
        c = self.coefficients
        return self.position + c @ big_f, c @ f, c @ fdot

    def start_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """(q̇_r, q̈_r) at the segment's start, τ = 0: c₀ and c₁ (f(0) = [1, 0, …], ḟ(0) = [0, 1, 0, …])."""
        c = self.coefficients
        return c[:, 0].copy(), (c[:, 1].copy() if c.shape[1] > 1 else np.zeros(c.shape[0]))


def sample_segments(segments: list[Segment], t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Evaluate a chain of segments at t; a time on a boundary (to 1e-9 s) takes the later segment (right limit)."""
    starts = np.array([s.start for s in segments]) - 1e-9
    index = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(segments) - 1)
    r = segments[0].position.size
    out = [np.empty((t.size, r)) for _ in range(3)]
    for j, seg in enumerate(segments):
        mask = index == j
        if np.any(mask):
            for arr, value in zip(out, seg.evaluate(t[mask])):
                arr[mask] = value
    return tuple(out)
