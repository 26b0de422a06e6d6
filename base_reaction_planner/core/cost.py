"""The cost B = RᵀQR with R = [F₀ N₀]ᵀ and Q = diag(w₁ I, w₂ I), eqs. (29)–(39), and what a plan minimises.

Beside the report's three cases, ``momentum``: B = w₃|L|² with L the arm's angular momentum about the base origin
(base held, base axes), the momentum the attitude control must absorb; ∫B dt in N² m² s³ for w₃ = 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.errors import InvalidRequest

COST_CASES = ("force", "moment", "combined", "momentum")
"""Case 1 (33)–(35), Case 2 (36)–(37), Case 3 (38)–(39), and ∫|L|² dt (not the report's)."""

WRENCH_COSTS = ("force", "moment", "combined")
"""The cases whose B is a function of the base wrench alone (what the per-step methods and the optimised speed
laws minimise)."""


@dataclass(frozen=True)
class CostWeights:
    """w₁ [1/N²] on |F₀|² and w₂ [1/(N m)²] on |N₀|², eq. (31); w₃ [1/(N m s)²] on |L|² (``momentum``)."""

    force: float
    moment: float
    momentum: float = 0.0

    def __post_init__(self) -> None:
        for name in ("force", "moment", "momentum"):
            w = getattr(self, name)
            if not np.isfinite(w) or w < 0.0:
                raise InvalidRequest(f"cost weight {name} must be finite and >= 0, got {w}")
        if self.force == 0.0 and self.moment == 0.0 and self.momentum == 0.0:
            raise InvalidRequest("at least one cost weight must be > 0")

    def evaluate(self, force, moment, angular_momentum=None) -> np.ndarray:
        """B = w₁|F₀|² + w₂|N₀|² (+ w₃|L|²) for arrays of shape (..., 3), eq. (32).

        ``angular_momentum`` L [N m s] is needed where w₃ > 0 (and ignored where it is 0).
        """
        force, moment = np.asarray(force), np.asarray(moment)
        value = self.force * np.sum(force * force, axis=-1) + self.moment * np.sum(moment * moment, axis=-1)
        if self.momentum == 0.0:
            return value
        if angular_momentum is None:
            raise ValueError("the momentum cost needs the angular momentum L")
        angular_momentum = np.asarray(angular_momentum)
        return value + self.momentum * np.sum(angular_momentum * angular_momentum, axis=-1)

    @property
    def wrench_only(self) -> bool:
        """Whether B depends on the base wrench alone (w₃ = 0)."""
        return self.momentum == 0.0


FORCE = CostWeights(1.0, 0.0)
MOMENT = CostWeights(0.0, 1.0)
MOMENTUM = CostWeights(0.0, 0.0, 1.0)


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
    """Weights of the cases that need no other plan (``force``, ``moment``, ``momentum``)."""
    if case == "force":
        return FORCE
    if case == "moment":
        return MOMENT
    if case == "momentum":
        return MOMENTUM
    raise InvalidRequest(f"cost case {case!r} has no fixed weights; known cases: {COST_CASES}")


MOMENTUM_METHODS = ("method 'global' with timing 'cycloid' optimises it, 'local' with timing 'cycloid' (shape_degree "
                    "<= 2) minimises it at each step's end; 'fixed' and 'pinv' (whose motion ignores the cost) answer "
                    "it with their own motion under timing 'cycloid' or 'time_optimal'")
"""Who takes the ``momentum`` cost, as the refusals say it."""


def refuse_momentum(weights: CostWeights, what: str, why: str) -> None:
    """:class:`InvalidRequest` if ``weights`` weigh |L|² (the ``momentum`` cost) and ``what`` cannot minimise it."""
    if not weights.wrench_only:
        raise InvalidRequest(f"cost 'momentum' is not offered by {what}: {why}; {MOMENTUM_METHODS}")
