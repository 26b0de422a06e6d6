"""The report's cycloid speed profile, eqs. (3)–(8).

v(p) = b(1 − cos p), t = a(p − c sin p), p ∈ [0, 2π]. With T = 2πa (7),
D = πab(2 + c) (8) and |v̇|max = b / (a√(1 − c²)) (6a), c solves

    h(c) = √(1 − c²)(2 + c) = 4πD / (|v̇|max T²),   |c| < 1,

which has two roots on either side of c* = (√3 − 1)/2, where h peaks at
h* ≈ 2.2018. Both meet (6a)–(8):

* ``"upper"`` (default, the report's, c ≈ 0.79 for §8.1): the speed rises
  fast, the acceleration peaks early (t ≈ 0.055 s for §8.1) and the jerk at
  the start is large;
* ``"lower"`` (c ≈ −0.24 for §8.1): the acceleration peaks later
  (t ≈ 0.65 s) and rises gently; the jerk at the start is much smaller.

A request with 4πD / (|v̇|max T²) > h* has no root: the acceleration bound
is too low for the distance and time.

As D → 0 or |v̇|max ≫ the minimum, |c| → 1 and the profile degenerates: the
acceleration is concentrated in a pulse far shorter than any output grid
(at t ≈ 0 and T for c → 1, at T/2 for c → −1), which a sampled plan would
miss. ``resolution`` (the output sample spacing δ) bounds |c| so that it
cannot. Near |c| = 1 the pulse of v̇ = b sin p / (a(1 − c cos p)) is
√(2(1 − |c|)) wide in p, where p advances at its slowest, dt/dp = a(1 − |c|):
it lasts W = √2 a (1 − |c|)^{3/2}. |c| is kept to W ≥ PULSE_INTERVALS · δ (4 δ). A
root beyond that bound is replaced by the bound itself (``capped``): eq. (8)
then fixes b, and the peak acceleration, eq. (6a), is below the requested
|v̇|max (an upper bound, not a target). The report's example has W = 4.3 δ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from base_reaction_planner.core.errors import InfeasibleTiming, InvalidRequest
from base_reaction_planner.core.timing.law import check_duration

C_STAR = (np.sqrt(3.0) - 1.0) / 2.0
"""The c at which h(c) = √(1 − c²)(2 + c) peaks."""

H_STAR = float(np.sqrt(1.0 - C_STAR**2) * (2.0 + C_STAR))
"""max h(c) on (−1, 1) ≈ 2.2018."""

ROOTS = ("upper", "lower")

PULSE_INTERVALS = 4.0
"""The acceleration pulse spans at least this many output intervals (see ``resolution``)."""


def _h(c: float) -> float:
    return float(np.sqrt(1.0 - c * c) * (2.0 + c))


def minimum_acceleration(distance: float, duration: float) -> float:
    """Smallest |v̇|max [m/s²] for which a cycloid covers ``distance`` in ``duration``."""
    return 4.0 * np.pi * distance / (H_STAR * duration**2)


@dataclass(frozen=True)
class CycloidProfile:
    """Cycloid timing law with constants a [s], b [m/s], c [-]; see the module doc."""

    a: float
    b: float
    c: float
    duration: float
    distance: float
    capped: bool = False  # |c| was bounded for ``resolution``: the peak acceleration is below the request's

    @staticmethod
    def max_abs_c(duration: float, resolution: float) -> float:
        """The bound on |c| for which the acceleration pulse lasts PULSE_INTERVALS outputs of ``resolution`` [s]."""
        a = duration / (2.0 * np.pi)
        return 1.0 - (PULSE_INTERVALS * resolution / (np.sqrt(2.0) * a)) ** (2.0 / 3.0)

    @classmethod
    def solve(cls, duration: float, distance: float, max_acceleration: float, root: str = "upper",
              resolution: float | None = None) -> "CycloidProfile":
        """Constants from T [s], D [m] and |v̇|max [m/s²], eqs. (6a), (7), (8).

        Raises :class:`InfeasibleTiming` (a ``ValueError``) when no c exists,
        naming the smallest feasible |v̇|max, and :class:`InvalidRequest` for
        non-finite or non-positive inputs. D = 0 gives a profile that stays put.
        ``resolution`` [s], the output sample spacing, bounds |c| (module doc);
        it must be at most T / 64, so that the bound is at least 1/2 > c* and
        never makes a feasible request infeasible.
        """
        try:
            duration = check_duration(duration)
        except ValueError as exc:
            raise InvalidRequest(str(exc)) from None
        distance, max_acceleration = float(distance), float(max_acceleration)
        if not np.isfinite(distance) or distance < 0.0:
            raise InvalidRequest(f"distance must be finite and >= 0 m, got {distance}")
        if not np.isfinite(max_acceleration) or max_acceleration <= 0.0:
            raise InvalidRequest(f"max_acceleration must be a finite number > 0 m/s^2, got {max_acceleration}")
        if root not in ROOTS:
            raise InvalidRequest(f"cycloid root must be one of {ROOTS}, got {root!r}")
        # Without a grid, |c| stays a little below 1 all the same: at |c| = 1 the law is singular.
        c_max = 1.0 - 1e-9 if resolution is None else cls.max_abs_c(duration, float(resolution))
        if not 0.5 - 1e-12 <= c_max < 1.0:
            raise InvalidRequest(f"output resolution {resolution} s is too coarse for a cycloid of {duration:g} s")
        a = duration / (2.0 * np.pi)
        if distance == 0.0:
            return cls(a=a, b=0.0, c=0.0, duration=duration, distance=0.0)
        target = 4.0 * np.pi * distance / (max_acceleration * duration**2)
        if target > H_STAR * (1.0 + 1e-12):
            need = minimum_acceleration(distance, duration)
            raise InfeasibleTiming(
                f"max_acceleration {max_acceleration:g} m/s^2 is too low to cover {distance:g} m in {duration:g} s "
                f"with a cycloid: the smallest feasible max_acceleration is {need:.6g} m/s^2"
            )
        if target >= H_STAR:
            c = C_STAR
        elif _h(c_max if root == "upper" else -c_max) > target:  # the root lies beyond the bound
            c = c_max if root == "upper" else -c_max
            b = distance / (np.pi * a * (2.0 + c))  # eq. (8)
            return cls(a=a, b=float(b), c=float(c), duration=duration, distance=distance, capped=True)
        elif root == "upper":
            c = brentq(lambda x: _h(x) - target, C_STAR, 1.0, xtol=1e-15, rtol=4 * np.finfo(float).eps)
        else:
            c = brentq(lambda x: _h(x) - target, -1.0, C_STAR, xtol=1e-15, rtol=4 * np.finfo(float).eps)
        b = max_acceleration * a * np.sqrt(1.0 - c * c)
        return cls(a=a, b=float(b), c=float(c), duration=duration, distance=distance)

    @property
    def max_acceleration(self) -> float:
        """|v̇|max [m/s²], eq. (6a)."""
        return self.b / (self.a * np.sqrt(1.0 - self.c**2))

    @property
    def peak_acceleration_time(self) -> float:
        """t at p = arccos c, where |v̇| peaks [s]."""
        p = np.arccos(self.c)
        return float(self.a * (p - self.c * np.sin(p)))

    def time_at(self, p) -> np.ndarray:
        """t(p) = a(p − c sin p), eq. (4)."""
        p = np.asarray(p, dtype=float)
        return self.a * (p - self.c * np.sin(p))

    def knot_times(self, count: int) -> np.ndarray:
        """``count`` + 1 times splitting [0, T] evenly in p: dense where the profile changes fast."""
        return self.time_at(np.linspace(0.0, 2.0 * np.pi, count + 1))

    def parameter(self, t) -> np.ndarray:
        """p(t) ∈ [0, 2π] solving t = a(p − c sin p), eq. (4), to machine precision."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        target = t / self.a
        c = self.c
        lo = np.zeros_like(target)
        hi = np.full_like(target, 2.0 * np.pi)
        p = target + c * np.sin(target) / (1.0 - c * np.cos(target))  # one fixed-point step as a start
        p = np.clip(p, lo, hi)
        for _ in range(100):
            g = p - c * np.sin(p) - target
            lo = np.where(g < 0.0, p, lo)
            hi = np.where(g > 0.0, p, hi)
            step = g / (1.0 - c * np.cos(p))
            new = p - step
            # outside the bracket: bisect; but a step below rounding (new = p) is convergence, not a way out
            outside = ((new <= lo) | (new >= hi)) & (new != p)
            new = np.where(outside, 0.5 * (lo + hi), new)
            done = np.abs(new - p) <= 4 * np.finfo(float).eps * np.maximum(1.0, np.abs(p))
            p = new
            if np.all(done):
                break
        return p

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(d [m], v [m/s], v̇ [m/s²]) at t [s], eqs. (5), (3), (6)."""
        p = self.parameter(t)
        a, b, c = self.a, self.b, self.c
        s = a * b * ((1.0 + 0.5 * c) * p - (c + 1.0) * np.sin(p) + 0.25 * c * np.sin(2.0 * p))
        v = b * (1.0 - np.cos(p))
        acc = b * np.sin(p) / (a * (1.0 - c * np.cos(p)))
        return s, v, acc
