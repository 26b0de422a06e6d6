"""Default acceleration (and, on a retry, jerk) bounds for what the ``global`` optimiser is free to choose.

The integral cost alone does not bound q̈_r. A joint that barely moves the
base (a light wrist; a roll whose body's centre of mass lies on its axis),
or a combination of redundant joints that cancels the path's momentum,
leaves J nearly flat in some directions, while four end conditions (q, q̇ at
both ends) are imposed. The optimum then changes speed in a boundary layer
as thin as the spline allows: it steepens with every refinement level (no
minimiser) or ends at rest with hundreds of rad/s² (a step after T), which
neither the output grid nor a controller interpolating between its points
resolves. Effort limits do not help: stall torques against link inertias
allow 40–5e5 rad/s² on real wrists.

So every **redundant joint with a speed limit and no acceleration limit**
gets, in the ``global`` optimisation only, the bound

    a_j = v_j / (RESOLVED_SAMPLES · δ)      (v_j its speed limit, δ the output spacing)

the fastest change of speed the output grid resolves: from rest to the speed
limit in no fewer than RESOLVED_SAMPLES samples, the cycloid's own rule
(:data:`...timing.cycloid.PULSE_INTERVALS`). These are bounds of the
optimiser, not joint limits: :func:`...checks.check_limits` does not apply
them, the non-redundant joints (which follow the path) and the other methods
never see them, and the motion with q_r held (``fixed``) meets them, so they
cannot make a request fail that plans without them. A joint with an
acceleration limit keeps it (``joint_limits.<joint>.max_acceleration``, in
MoveIt's joint_limits.yaml layout, replaces the default); a joint without a
speed limit gets none (nothing to scale it by).

Where the optimum within these bounds is still not resolved by the output
grid — a layer in q̈ rather than in q̇: a nearly reactionless motion, J ≈ 0,
picks bang-bang accelerations — ``global`` solves once more with the jerk of
the same joints bounded by a_j / (RESOLVED_SAMPLES · δ): full acceleration
in no fewer than RESOLVED_SAMPLES samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.cycloid import PULSE_INTERVALS

RESOLVED_SAMPLES = PULSE_INTERVALS
"""A default bound lets a joint go from rest to its speed limit (or from zero to full acceleration) in no fewer
than this many output samples."""


@dataclass(frozen=True)
class OptimiserBounds:
    """What ``global`` bounds besides the joint limits: (m,) accelerations and jerks (inf: none), and which joints
    got a default acceleration bound."""

    accelerations: np.ndarray  # [rad/s² | m/s²]: the chain's limits, defaults where it has none
    jerks: np.ndarray  # [rad/s³ | m/s³]
    defaults: tuple[int, ...]  # joint indices that run on a default acceleration bound

    @property
    def jerk_bounded(self) -> bool:
        return bool(np.any(np.isfinite(self.jerks)))


def optimiser_bounds(problem: PlanningProblem, jerk: bool = False) -> OptimiserBounds:
    """The default bounds of the module docstring; with ``jerk`` the retry's jerk bounds too."""
    chain = problem.chain
    accelerations = chain.acceleration_limits.copy()
    jerks = np.full(chain.dof, np.inf)
    window = RESOLVED_SAMPLES * problem.sample_spacing
    defaults = []
    for j in problem.split().redundant:
        speed = float(chain.velocity_limits[j])
        if np.isinf(accelerations[j]) and np.isfinite(speed):
            accelerations[j] = speed / window
            defaults.append(int(j))
            if jerk:
                jerks[j] = accelerations[j] / window
    return OptimiserBounds(accelerations, jerks, tuple(defaults))


def describe(problem: PlanningProblem, bounds: OptimiserBounds) -> str:
    """The plan's note on the default bounds ('' if none)."""
    if not bounds.defaults:
        return ""
    chain = problem.chain
    units = ["rad/s^2" if chain.is_revolute[j] else "m/s^2" for j in bounds.defaults]
    listed = ", ".join(f"{chain.joint_names[j]} {bounds.accelerations[j]:.4g} {unit}"
                       for j, unit in zip(bounds.defaults, units))
    text = (f"default acceleration bounds (no acceleration limit given): {listed}, speed limit / "
            f"({RESOLVED_SAMPLES:g} x {problem.sample_spacing:g} s), what the output grid resolves; bounds of the "
            "global optimiser on its redundant joints, not joint limits (joint_limits.<joint>.max_acceleration sets "
            "a limit)")
    if bounds.jerk_bounded:
        text += (f"; their jerk bounded too, by acceleration bound / ({RESOLVED_SAMPLES:g} x "
                 f"{problem.sample_spacing:g} s)")
    return text
