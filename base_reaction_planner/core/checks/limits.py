"""The joint limits every executable plan respects, and how much of each a plan uses."""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.errors import JointLimitViolation
from base_reaction_planner.core.plan import Plan

UNITS = {"position": ("rad", "m"), "velocity": ("rad/s", "m/s"), "acceleration": ("rad/s^2", "m/s^2"),
         "effort": ("N m", "N")}
"""Units of each limited quantity: (revolute joint, prismatic joint)."""


def check_limits(plan: Plan) -> Plan:
    """Raise :class:`JointLimitViolation` if any sample leaves a position, velocity, acceleration or effort limit.

    Both bounds of each: [lower, upper] for positions, ±limit for the rest.
    Efforts are the plan's own (RNEA of its samples, base held fixed). The
    message names the method, joint, quantity, value, limit and time of the
    first sample out of bounds (quantities in that order).
    """
    chain = plan.problem.chain
    names = chain.joint_names
    for label, values, low, high in (
        ("position", plan.positions, chain.lower_limits, chain.upper_limits),
        ("velocity", plan.velocities, -chain.velocity_limits, chain.velocity_limits),
        ("acceleration", plan.accelerations, -chain.acceleration_limits, chain.acceleration_limits),
        ("effort", plan.joint_efforts, -chain.effort_limits, chain.effort_limits),
    ):
        bad = (values < low) | (values > high)
        if bad.any():
            k, j = divmod(int(bad.argmax()), values.shape[1])
            unit = UNITS[label][0 if chain.is_revolute[j] else 1]
            raise JointLimitViolation(
                f"method {plan.method!r} takes {names[j]} to {label} {values[k, j]:.6g} {unit} at t = "
                f"{plan.time[k]:.4g} s, outside [{low[j]:.6g}, {high[j]:.6g}]"
            )
    return plan


def limit_usage(plan: Plan) -> dict[str, tuple[float, str] | None]:
    """How close the plan comes to each kind of limit: quantity → (largest fraction used, joint), None if no limit.

    Velocity, acceleration, effort: peak |value| / limit; position: peak
    distance from the middle of the range / half the range (1 = on a bound).
    """
    chain = plan.problem.chain
    with np.errstate(invalid="ignore"):  # unbounded joints: inf - inf
        middle, half = (chain.upper_limits + chain.lower_limits) / 2, (chain.upper_limits - chain.lower_limits) / 2
        spans = {
            "position": (np.abs(plan.positions - middle), half),
            "velocity": (np.abs(plan.velocities), chain.velocity_limits),
            "acceleration": (np.abs(plan.accelerations), chain.acceleration_limits),
            "effort": (np.abs(plan.joint_efforts), chain.effort_limits),
        }
    out = {}
    for label, (values, limit) in spans.items():
        limited = np.isfinite(limit)
        if not limited.any():
            out[label] = None
            continue
        fraction = np.where(limited, np.max(values, axis=0) / np.where(limited, limit, 1.0), -np.inf)
        j = int(np.argmax(fraction))
        out[label] = (float(fraction[j]), chain.joint_names[j])
    return out
