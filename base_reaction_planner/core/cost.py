"""The cost B = RᵀQR with R = [F₀ N₀]ᵀ and Q = diag(w₁ I, w₂ I), eqs. (29)–(39), and what a plan minimises."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.errors import InvalidRequest

COST_CASES = ("force", "moment", "combined")
"""Case 1 (33)–(35), Case 2 (36)–(37), Case 3 (38)–(39)."""


@dataclass(frozen=True)
class CostWeights:
    """w₁ [1/N²] on |F₀|² and w₂ [1/(N m)²] on |N₀|², eq. (31)."""

    force: float
    moment: float

    def __post_init__(self) -> None:
        for name in ("force", "moment"):
            w = getattr(self, name)
            if not np.isfinite(w) or w < 0.0:
                raise InvalidRequest(f"cost weight {name} must be finite and >= 0, got {w}")
        if self.force == 0.0 and self.moment == 0.0:
            raise InvalidRequest("at least one cost weight must be > 0")

    def evaluate(self, force, moment) -> np.ndarray:
        """B = w₁|F₀|² + w₂|N₀|² for arrays of shape (..., 3), eq. (32)."""
        force, moment = np.asarray(force), np.asarray(moment)
        return self.force * np.sum(force * force, axis=-1) + self.moment * np.sum(moment * moment, axis=-1)


FORCE = CostWeights(1.0, 0.0)
MOMENT = CostWeights(0.0, 1.0)


def combined_weights(force_mean_square: float, moment_mean_square: float) -> CostWeights:
    """Case 3, eqs. (38)–(39) as corrected: w₁ = 1/F_avg², w₂ = 1/N_avg².

    F_avg² is the time average of F₀ᵀF₀ over the Case 1 (``force``) plan,
    N_avg² that of N₀ᵀN₀ over the Case 2 (``moment``) plan. A term whose
    optimum exerts no reaction at all (a motion of zero length) keeps weight
    1: there is nothing to scale.
    """
    for value in (force_mean_square, moment_mean_square):
        if not np.isfinite(value) or value < 0.0:
            raise InvalidRequest(f"mean-square reactions must be finite and >= 0, got {value}")
    return CostWeights(1.0 / force_mean_square if force_mean_square > 0.0 else 1.0,
                       1.0 / moment_mean_square if moment_mean_square > 0.0 else 1.0)


@dataclass(frozen=True)
class Objective:
    """What a plan minimises: cost case ``cost`` with ``weights`` (w₁, w₂ of eq. 31).

    ``combined``: the combined case's weights (eq. 39) when they are known, so
    that the plan's summary carries ∫B dt of that case too.
    """

    cost: str
    weights: CostWeights
    combined: CostWeights | None = None


def case_weights(case: str) -> CostWeights:
    """Weights of the cases that need no other plan (``force``, ``moment``)."""
    if case == "force":
        return FORCE
    if case == "moment":
        return MOMENT
    raise InvalidRequest(f"cost case {case!r} has no fixed weights; known cases: {COST_CASES}")
