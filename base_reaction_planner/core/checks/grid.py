"""Is a sampled plan resolved by its own output grid?

A JointTrajectory (and the wrench samples) say nothing about what happens
between samples, so a plan is returned only if its samples agree with each
other as derivatives do: on every interval of length h,

* q₁ − q₀ − h/2 (q̇₀ + q̇₁) − h²/12 (q̈₀ − q̈₁), the Hermite residual, is within
  POSITION_RESIDUAL · h · max|q̇|, and
* q̇₁ − q̇₀ − h/2 (q̈₀ + q̈₁), the trapezoid residual, within
  VELOCITY_RESIDUAL · h · max|q̈|

(plus ABSOLUTE_RESIDUAL, the IK's own accuracy). The cycloid is bounded so
that it is always resolved (:mod:`..timing.cycloid`); what can still fail is a
line that passes close to a singularity, where the joints turn faster than
the grid can follow. Intervals that hold a velocity jump the plan declares
(``report``) are not judged; one that holds declared acceleration steps
(``local``; ``report`` where its velocity happens not to jump; the
optimised timing laws, whose s̈ steps at their grid nodes and ramps at the
ends) is allowed what the steps explain, h Σ|Δq̈|/2 and h² Σ|Δq̈|/4.
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.errors import SingularPath
from base_reaction_planner.core.model.kinematics import jacobian

POSITION_RESIDUAL = 5e-4
VELOCITY_RESIDUAL = 0.1
ABSOLUTE_RESIDUAL = 1e-10  # [rad | m, rad/s | m/s]


def _holding(t: np.ndarray, times) -> np.ndarray:
    """Per interval (t_k, t_k+1]: does it hold one of ``times`` (to 1e-9 s)?"""
    out = np.zeros(t.size - 1, dtype=bool)
    for s in times:
        out |= (t[:-1] < s - 1e-9) & (s <= t[1:] + 1e-9)
    return out


def _law_steps(plan) -> np.ndarray:
    """Per interval: |Δq̈| the timing law's own s̈ changes explain there (its steps and end ramps).

    The joint path is a function of the arc length s under such a law, so
    q̈ = q′ s̈ + q″ ṡ² steps by q′ Δs̈, with |q′| = |q̇| / ṡ (its largest value
    where the end effector moves at 1 % of its top speed or more).
    """
    t = plan.time
    events = getattr(plan.problem.timing_law, "acceleration_events", None)
    if events is None or t.size < 2:
        return np.zeros(max(t.size - 1, 0))
    times, sizes = events()
    _, sd, _ = plan.problem.timing_law.evaluate(t)
    moving = sd >= 0.01 * float(np.max(sd))
    if not np.any(moving):
        return np.zeros(t.size - 1)
    gain = float(np.max(np.linalg.norm(plan.velocities[moving], axis=1) / sd[moving]))
    held = np.zeros(t.size - 1)
    for time, size in zip(times, sizes):
        held += _holding(t, [time]) * size * gain
    return held


def worst_interval(plan) -> tuple[int, float]:
    """(k, r): the interval [t_k, t_k+1] where the residuals are largest, r relative to what is allowed."""
    t, q, qd, qdd = plan.time, plan.positions, plan.velocities, plan.accelerations
    h = np.diff(t)[:, None]
    pos = q[1:] - q[:-1] - h / 2 * (qd[:-1] + qd[1:]) - h**2 / 12 * (qdd[:-1] - qdd[1:])
    vel = qd[1:] - qd[:-1] - h / 2 * (qdd[:-1] + qdd[1:])
    pos_tol = POSITION_RESIDUAL * h * float(np.max(np.abs(qd))) + ABSOLUTE_RESIDUAL
    vel_tol = VELOCITY_RESIDUAL * h * float(np.max(np.abs(qdd))) + ABSOLUTE_RESIDUAL
    held = np.zeros(t.size - 1)  # Σ|Δq̈| of the steps each interval holds (several may fall in one)
    for s in plan.acceleration_steps:
        held += _holding(t, [s.time]) * s.size
    held += _law_steps(plan)
    pos_tol = pos_tol + (h**2 / 4) * held[:, None]
    vel_tol = vel_tol + (h / 2) * held[:, None]
    ratio = np.maximum(np.abs(pos) / pos_tol, np.abs(vel) / vel_tol).max(axis=1)
    ratio[_holding(t, [j.time for j in plan.jumps])] = 0.0
    k = int(np.argmax(ratio))
    return k, float(ratio[k])


def check_resolved(plan):
    """The plan itself, or :class:`SingularPath` if its output grid does not resolve its motion."""
    k, ratio = worst_interval(plan)
    if ratio <= 1.0:
        return plan
    problem = plan.problem
    non = list(problem.split().nonredundant)
    jac = jacobian(problem.chain, plan.positions[k : k + 2])
    cond = float(np.max(np.linalg.cond(jac[:, :, non])))
    t0, t1 = plan.time[k], plan.time[k + 1]
    raise SingularPath(
        f"method {plan.method!r}: between t = {t0:.6g} s and {t1:.6g} s the joint motion changes faster than the "
        f"output grid (every {problem.sample_spacing:g} s) resolves (residual {ratio:.3g} times what is allowed); "
        f"the line passes close to a singularity there (cond(J_n) = {cond:.3g}). A longer duration, a lower "
        "max_acceleration, a smaller sample_period or another goal avoids it"
    )
