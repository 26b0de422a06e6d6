"""An outer bound on where a serial chain's end effector can be: a ball about its first joint.

The first joint's point p₁ (its frame origin) is fixed in the base frame. Body
i's frame is the joint frame moved by q_i, so consecutive joint points are
|placement_{i+1}.t| apart for a revolute joint i and at most that plus the
stroke |q_i| for a prismatic one; the end effector E is |tool.t| (plus the
last joint's stroke) from p_m. By the triangle inequality

    |E − p₁| ≤ Σᵢ₌₂ᵐ |placement_i.t| + |tool.t| + Σ_prismatic max(|lower|, |upper|),

for every configuration within the position limits. The bound is exact for
an arm that can stretch out straight (the report's arm: l₂ + l₃ = 2 m). A
prismatic joint without limits makes the sum infinite; the bound is then
MAX_REACH, far beyond any manipulator and well below where the kinematics'
squares would overflow.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.model.chain import PRISMATIC, SerialChain
from base_reaction_planner.core.model.vectors import norm

MAX_REACH = 1e6
"""[m]: no reach bound is larger (a goal 1000 km away is out of reach for any arm)."""


@dataclass(frozen=True)
class ReachBound:
    """Every reachable end-effector point lies within ``radius`` [m] of ``centre`` (base frame)."""

    centre: np.ndarray  # p₁, the first joint's point [m]
    radius: float  # [m], at most MAX_REACH

    def excess(self, point) -> float:
        """How far ``point`` lies outside the ball [m]; ≤ 0 inside."""
        return norm(np.asarray(point, dtype=float) - self.centre) - self.radius


def reach_bound(chain: SerialChain) -> ReachBound:
    """The outer reach bound of ``chain`` (module doc)."""
    first = chain.base_transform @ chain.links[0].placement
    lengths = [float(np.linalg.norm(link.placement[:3, 3])) for link in chain.links[1:]]
    lengths.append(float(np.linalg.norm(chain.tool_transform[:3, 3])))
    strokes = [max(abs(link.limits.lower), abs(link.limits.upper))
               for link in chain.links if link.joint_type == PRISMATIC]
    return ReachBound(first[:3, 3].copy(), min(float(sum(lengths) + sum(strokes)), MAX_REACH))
