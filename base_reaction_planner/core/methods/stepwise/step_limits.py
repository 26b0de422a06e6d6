"""The redundant joints' limits as bounds on one step of ``local`` (shape degree 1).

With q̇_r = c₀ + c₁ τ on a step of length Δt (c₀ fixed: velocity continuity)
the free coefficient c₁ is the joint's acceleration over the step, and every
limit of the redundant joint j is an interval of c₁ⱼ:

* acceleration: |c₁| ≤ a;
* velocity at the step end, q̇₁ = c₀ + c₁ Δt: |q̇₁| ≤ v, and ≤ a (L/1.5 + t_b − t₁)
  so that the arm can still brake: from t₁ it can slow at a until the braking
  phase starts at t_b, whose cubic (q̇ (1 − 3s² + 2s³) over L) peaks at
  1.5 |q̇(t_b)| / L in acceleration;
* position: the step end plus how far the joint may still travel before it
  stops — at most q̇₁² / (2a) slowing down, then |q̇| L / 2 in the braking
  cubic — stays within [lower, upper]. That reach is strictly increasing
  and piecewise quadratic in the end speed, so each bound is a closed-form root.

Infinite limits are none, as elsewhere. The non-redundant
joints follow from IK and are checked on the finished plan only.
"""

from __future__ import annotations

import numpy as np

INSIDE = 1e-9
"""Every limit is moved in by this fraction (of max(1, |limit|) for positions): a step that rides a limit ends on
it to rounding, and the finished plan's check is exact."""


def _end_speed_reaching(target: np.ndarray, slope: float, acceleration: np.ndarray) -> np.ndarray:
    """The end speed y with y |y| / (2a) + b y = R: y = 2R / (b + √(b² + 2|R|/a)) (R / b for a = inf),
    the root of a strictly increasing function, in the form without cancellation."""
    return 2.0 * target / (slope + np.sqrt(slope * slope + 2.0 * np.abs(target) / acceleration))


def moved_inside(lower: np.ndarray, upper: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The limits moved in by :data:`INSIDE` (infinite ones untouched); speeds and accelerations as magnitudes."""
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    lower = lower + np.where(np.isfinite(lower), INSIDE * np.maximum(1.0, np.abs(lower)), 0.0)
    upper = upper - np.where(np.isfinite(upper), INSIDE * np.maximum(1.0, np.abs(upper)), 0.0)
    return lower, upper, np.abs(velocity) * (1.0 - INSIDE), np.abs(acceleration) * (1.0 - INSIDE)


def acceleration_bounds(q0: np.ndarray, qd0: np.ndarray, dt: float, time_to_brake: float, brake_length: float,
                        lower: np.ndarray, upper: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi), each (r,): the interval of c₁ [rad/s² | m/s²] per redundant joint; see the module docstring.

    ``q0``, ``qd0``: q_r and q̇_r at the step start; ``time_to_brake`` = t_b − t₁ ≥ 0 [s];
    ``brake_length`` = L [s]. Where the limits leave no interval (a joint already past
    what it can undo), one value between the conflicting bounds, within ±a, is returned (lo = hi): the step
    does what it can without breaking the acceleration limit, and the finished plan's limit check has the
    last word.
    """
    return bounds_within(q0, qd0, dt, time_to_brake, brake_length,
                         *moved_inside(lower, upper, velocity, acceleration))


def bounds_within(q0: np.ndarray, qd0: np.ndarray, dt: float, time_to_brake: float, brake_length: float,
                  lower: np.ndarray, upper: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`acceleration_bounds` for limits already :func:`moved_inside` (a run of steps moves them once)."""
    room = brake_length / 1.5 + max(time_to_brake, 0.0)  # [s] of braking at a the end speed may need
    with np.errstate(invalid="ignore"):  # no acceleration limit and no room (local_brake_time 0): no bound
        speed = np.minimum(velocity, np.where(np.isinf(acceleration), np.inf, acceleration * room))
    lo = np.maximum(-acceleration, (-speed - qd0) / dt)
    hi = np.minimum(acceleration, (speed - qd0) / dt)
    # The stopping point as a function of the end speed y = q̇₀ + c₁ Δt:
    # q₀ + q̇₀ Δt/2 + y (Δt + L)/2 + y |y| / (2a), strictly increasing in y.
    start, slope = q0 + 0.5 * qd0 * dt, 0.5 * (dt + brake_length)
    for bound, side in ((upper, 1.0), (lower, -1.0)):
        limited = np.isfinite(bound)
        edge = (_end_speed_reaching(np.where(limited, bound - start, 0.0), slope, acceleration) - qd0) / dt
        if side > 0.0:
            hi = np.where(limited, np.minimum(hi, edge), hi)
        else:
            lo = np.where(limited, np.maximum(lo, edge), lo)
    empty = lo > hi  # both bounds finite there
    middle = np.where(empty, 0.5 * (np.where(empty, lo, 0.0) + np.where(empty, hi, 0.0)), 0.0)
    middle = np.clip(middle, -acceleration, acceleration)  # the joint's own limit first: the others are derived
    return np.where(empty, middle, lo), np.where(empty, middle, hi)
