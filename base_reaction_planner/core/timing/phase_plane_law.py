"""A timing law from a phase-plane solution: s̈ constant between grid nodes (TOPP-RA's discretisation).

Between nodes s_k < s_{k+1} the path acceleration is u_k = (β_{k+1} − β_k)/(2Δs_k)
(β = ṡ²), so on that segment s(t) = s_k + √β_k τ + u_k τ²/2 exactly and the
segment lasts Δt_k = 2Δs_k/(√β_k + √β_{k+1}). With ``jerk_ends`` the first and
last segments are constant-jerk ramps from and to rest instead (s = j τ³/6,
j = 2β₁^{3/2}/(9Δs₀²), lasting 3Δs₀/√β₁), so s̈ = 0 at t = 0 and t = T.
:meth:`evaluate` is exact for this discretisation; at a node it gives the
following segment's s̈ (right limit).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class PhasePlaneLaw:
    """Rest-to-rest s(t) through (s_k, ṡ_k² = β_k); β₀ = β_N = 0. Units m, s."""

    nodes: np.ndarray  # s_k (N+1,) [m], 0 … D
    speeds_squared: np.ndarray  # β_k (N+1,) [m²/s²]
    jerk_ends: bool = False
    duration: float = field(init=False)
    distance: float = field(init=False)
    starts: np.ndarray = field(init=False, repr=False)  # t_k (N+1,) [s]

    def __post_init__(self) -> None:
        s = np.asarray(self.nodes, dtype=float)
        beta = np.asarray(self.speeds_squared, dtype=float).copy()
        if s.ndim != 1 or s.size < 3 or beta.shape != s.shape:
            raise ValueError("a phase-plane law needs at least 3 nodes and one β per node")
        if np.any(np.diff(s) <= 0.0) or s[0] != 0.0:
            raise ValueError("phase-plane nodes must increase from 0")
        if np.any(beta[1:-1] <= 0.0) or not np.all(np.isfinite(beta)):
            raise ValueError("β must be finite and > 0 at the inner nodes")
        beta[0] = beta[-1] = 0.0
        object.__setattr__(self, "nodes", s)
        object.__setattr__(self, "speeds_squared", beta)
        times = self.segment_times()
        starts = np.concatenate([[0.0], np.cumsum(times)])
        object.__setattr__(self, "starts", starts)
        object.__setattr__(self, "duration", float(starts[-1]))
        object.__setattr__(self, "distance", float(s[-1]))

    @classmethod
    def with_duration(cls, nodes, speeds_squared, duration: float, jerk_ends: bool = False) -> "PhasePlaneLaw":
        """The law through (nodes, β), slowed or sped up uniformly (β → κβ) to last exactly ``duration``."""
        first = cls(nodes, speeds_squared, jerk_ends)
        kappa = (first.duration / float(duration)) ** 2
        law = cls(nodes, first.speeds_squared * kappa, jerk_ends)
        starts = law.starts * (float(duration) / law.duration)  # rounding: the last start is T exactly
        starts[-1] = float(duration)
        object.__setattr__(law, "starts", starts)
        object.__setattr__(law, "duration", float(duration))
        return law

    # ------------------------------------------------------------------ structure

    @property
    def accelerations(self) -> np.ndarray:
        """u_k (N,): s̈ on each constant-acceleration segment [m/s²] (ramps: their far-end value)."""
        s, beta = self.nodes, self.speeds_squared
        u = np.diff(beta) / (2.0 * np.diff(s))
        if self.jerk_ends:
            u[0] = 2.0 * beta[1] / (3.0 * (s[1] - s[0]))
            u[-1] = -2.0 * beta[-2] / (3.0 * (s[-1] - s[-2]))
        return u

    def segment_times(self) -> np.ndarray:
        s, root = self.nodes, np.sqrt(self.speeds_squared)
        gamma = np.full(s.size - 1, 2.0)
        if self.jerk_ends:
            gamma[0] = gamma[-1] = 3.0
        return gamma * np.diff(s) / (root[:-1] + root[1:])

    def _jerk(self, k: int) -> float:
        ds = self.nodes[k + 1] - self.nodes[k]
        beta = self.speeds_squared[1] if k == 0 else self.speeds_squared[-2]
        return 2.0 * beta**1.5 / (9.0 * ds * ds)

    def acceleration_events(self) -> tuple[np.ndarray, np.ndarray]:
        """(times [s], |Δs̈| [m/s²]): where s̈ steps (the inner nodes) or ramps (the jerk-limited end segments).

        A ramp counts as a change of its full size at its middle and at its
        far end: a sampled plan need not resolve either (:mod:`..checks.grid`).
        """
        u = self.accelerations
        times, sizes = [self.starts[1:-1]], [np.abs(np.diff(u))]
        if self.jerk_ends:
            last = self.nodes.size - 2
            for seg in (0, last):
                lo, hi = self.starts[seg], self.starts[seg + 1]
                times.append(np.array([0.5 * (lo + hi), hi if seg == 0 else lo]))
                sizes.append(np.full(2, abs(u[seg])))
        return np.concatenate(times), np.concatenate(sizes)

    # ------------------------------------------------------------------ TimingLaw

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s [m], ṡ [m/s], s̈ [m/s²]) at t [s], clipped to [0, T]."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        last = self.nodes.size - 2
        k = np.clip(np.searchsorted(self.starts, t, side="right") - 1, 0, last)
        tau = t - self.starts[k]
        s0, beta0 = self.nodes[k], self.speeds_squared[k]
        u = self.accelerations[k]
        root = np.sqrt(beta0)
        s = s0 + root * tau + 0.5 * u * tau * tau
        sd = root + u * tau
        sdd = u.copy()
        if self.jerk_ends:
            for seg, sign in ((0, 1.0), (last, -1.0)):
                mask = k == seg
                if not np.any(mask):
                    continue
                j = self._jerk(seg)
                # time from rest: from the start for the first ramp, to the end for the last
                x = tau[mask] if sign > 0 else (self.starts[seg + 1] - self.starts[seg]) - tau[mask]
                x = np.maximum(x, 0.0)
                s[mask] = j * x**3 / 6.0 if sign > 0 else self.distance - j * x**3 / 6.0
                sd[mask] = 0.5 * j * x * x
                sdd[mask] = sign * j * x
        s = np.clip(s, self.nodes[k], self.nodes[k + 1])
        return s, np.maximum(sd, 0.0), sdd

    def time_at(self, s) -> np.ndarray:
        """t(s) [s] at arc lengths s [m] (the inverse of :meth:`evaluate`'s s(t))."""
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.distance)
        last = self.nodes.size - 2
        k = np.clip(np.searchsorted(self.nodes, s, side="right") - 1, 0, last)
        x = s - self.nodes[k]
        beta0 = self.speeds_squared[k]
        u = self.accelerations[k]
        tau = 2.0 * x / (np.sqrt(beta0) + np.sqrt(np.maximum(beta0 + 2.0 * u * x, 0.0)) + 1e-300)
        if self.jerk_ends:
            for seg, sign in ((0, 1.0), (last, -1.0)):
                mask = k == seg
                if np.any(mask):
                    j = self._jerk(seg)
                    if sign > 0:
                        tau[mask] = np.cbrt(6.0 * x[mask] / j)
                    else:
                        span = self.starts[seg + 1] - self.starts[seg]
                        tau[mask] = span - np.cbrt(6.0 * (self.distance - s[mask]) / j)
        return np.clip(self.starts[k] + tau, 0.0, self.duration)

    def knot_times(self, count: int) -> np.ndarray:
        """``count`` + 1 breakpoints: the times at which s passes D(1 − cos(πi/count))/2, dense at both ends."""
        x = np.arange(count + 1) / count
        out = self.time_at(self.distance * 0.5 * (1.0 - np.cos(np.pi * x)))
        out[0], out[-1] = 0.0, self.duration
        return out
