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
the grid can follow (``SingularPath``: cond(J_n) above
``near_singular_condition`` there), or a method's motion that is itself too
fast for the grid where J_n is well conditioned (``UnresolvedMotion``). Intervals that hold a velocity jump the plan declares
(``report``) are not judged; one that holds declared acceleration steps
(``local``; ``report`` where its velocity happens not to jump; the
optimised timing laws, whose s̈ steps at their grid nodes and ramps at the
ends) is allowed what the steps explain, h Σ|Δq̈|/2 and h² Σ|Δq̈|/4. A step at
t = 0 (from rest) or at T (back to rest) lies outside every interval: the
first sample carries its after side, the last its before side.
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.errors import SingularPath, UnresolvedMotion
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


def _ratios(plan) -> np.ndarray:
    """(N − 1, m): each interval's and joint's residual relative to what is allowed (0 across declared jumps)."""
    t, q, qd, qdd = plan.time, plan.positions, plan.velocities, plan.accelerations
    h = np.diff(t)[:, None]
    pos = q[1:] - q[:-1] - h / 2 * (qd[:-1] + qd[1:]) - h**2 / 12 * (qdd[:-1] - qdd[1:])
    vel = qd[1:] - qd[:-1] - h / 2 * (qdd[:-1] + qdd[1:])
    pos_tol = POSITION_RESIDUAL * h * float(np.max(np.abs(qd))) + ABSOLUTE_RESIDUAL
    vel_tol = VELOCITY_RESIDUAL * h * float(np.max(np.abs(qdd))) + ABSOLUTE_RESIDUAL
    held = np.zeros(t.size - 1)  # Σ|Δq̈| of the steps each interval holds (several may fall in one)
    for s in plan.acceleration_steps:  # a step at t = 0 (from rest) or T (to rest) lies outside every interval
        if t[0] + 1e-9 < s.time < t[-1] - 1e-9:
            held += _holding(t, [s.time]) * s.size
    held += _law_steps(plan)
    pos_tol = pos_tol + (h**2 / 4) * held[:, None]
    vel_tol = vel_tol + (h / 2) * held[:, None]
    ratio = np.maximum(np.abs(pos) / pos_tol, np.abs(vel) / vel_tol)
    ratio[_holding(t, [j.time for j in plan.jumps])] = 0.0
    return ratio


def worst_interval(plan) -> tuple[int, float]:
    """(k, r): the interval [t_k, t_k+1] where the residuals are largest, r relative to what is allowed."""
    ratio = _ratios(plan).max(axis=1)
    k = int(np.argmax(ratio))
    return k, float(ratio[k])


def check_resolved(plan):
    """The plan itself, or an error if its output grid does not resolve its motion.

    :class:`SingularPath` where cond(J_n) at the worst interval exceeds
    ``near_singular_condition`` (the path passes close to a singularity: the
    joints turn fast whatever the method does), :class:`UnresolvedMotion`
    where J_n is well conditioned (the method's motion itself is too fast
    for ``sample_period``).
    """
    ratios = _ratios(plan)
    k, j = (int(i) for i in np.unravel_index(int(np.argmax(ratios)), ratios.shape))
    ratio = float(ratios[k, j])
    if ratio <= 1.0:
        return plan
    problem = plan.problem
    non = list(problem.split().nonredundant)
    jac = jacobian(problem.chain, plan.positions[k : k + 2])
    cond = float(np.max(np.linalg.cond(jac[:, :, non])))
    t0, t1 = plan.time[k], plan.time[k + 1]
    where = (f"method {plan.method!r}: between t = {t0:.6g} s and {t1:.6g} s the joint motion changes faster than "
             f"the output grid (every {problem.sample_spacing:g} s) resolves (residual {ratio:.3g} times what is "
             "allowed)")
    threshold = problem.settings.near_singular_condition
    if cond > threshold:
        raise SingularPath(
            f"{where}; the line passes close to a singularity there (cond(J_n) = {cond:.3g}, above "
            f"near_singular_condition {threshold:g}). A longer duration, a lower max_acceleration, a smaller "
            "sample_period or another goal avoids it")
    name = problem.chain.joint_names[j]
    qdd = plan.accelerations[k : k + 2, j]
    unit = "rad/s^2" if problem.chain.is_revolute[j] else "m/s^2"
    finer = 0.5 * (t1 - t0) / np.sqrt(ratio)  # the residual relative to its tolerance falls as h²
    raise UnresolvedMotion(
        f"{where}: {name} goes from acceleration {qdd[0]:.4g} to {qdd[1]:.4g} {unit} there, although J_n is well "
        f"conditioned (cond(J_n) = {cond:.3g}, at most near_singular_condition {threshold:g}): the plan itself is "
        f"too fast for the grid, not the path. A smaller sample_period resolves it (the residual falls about as "
        f"its square: try {finer:.2g} s); an acceleration limit for {name} (joint_limits.{name}.max_acceleration) or another method avoids it")
