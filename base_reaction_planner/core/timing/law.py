"""Timing laws: distance s(t) travelled along a path, its speed and acceleration.

A timing law is any object with ``duration``, ``distance`` and ``evaluate(t)``
returning ``(s, ṡ, s̈)``; :class:`cycloid.CycloidProfile` is the report's (§5).
Other laws slot in by meeting :class:`TimingLaw`.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

TIMING_LAWS = ("cycloid", "optimal", "min_peak", "time_optimal")
"""Speed laws a request may ask for: the report's cycloid, or one optimised along the path (core/timing)."""


class TimingLaw(Protocol):
    """Rest-to-rest scalar motion from s = 0 at t = 0 to s = distance at t = duration."""

    duration: float  # T [s]
    distance: float  # D [m]

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s [m], ṡ [m/s], s̈ [m/s²]) at times t [s], clipped to [0, T]."""
        ...


def knot_times(law, count: int) -> np.ndarray:
    """Breakpoints for a spline over [0, T]: the law's own (``knot_times``) if it has them, else even in t."""
    own = getattr(law, "knot_times", None)
    if own is not None:
        return np.asarray(own(count), dtype=float)
    return np.linspace(0.0, law.duration, count + 1)


def check_duration(duration: float) -> float:
    """A finite, positive duration [s], or ``ValueError``."""
    duration = float(duration)
    if not np.isfinite(duration) or duration <= 0.0:
        raise ValueError(f"duration must be a finite number > 0 s, got {duration}")
    return duration
