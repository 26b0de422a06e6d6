"""A standard Denavit–Hartenberg table as a :class:`~.chain.SerialChain`, eqs. (A.1)–(A.6).

DH frame i = DH frame i−1 · Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i), with the joint
variable added to θ_i (revolute) or d_i (prismatic); joint i moves about or
along z of DH frame i−1. Rz and Tz commute, so

    DH frame i = DH frame i−1 · [Rz(θ_i) Tz(d_i)] · M(q_i) · [Tx(a_i) Rx(α_i)],

M = Rz(q) or Tz(q). In the chain model body i's frame is the joint frame
after M (DH frame i · [Tx(a_i) Rx(α_i)]⁻¹), so joint i's placement is
Tx(a_{i−1}) Rx(α_{i−1}) · Rz(θ_i) Tz(d_i) (for i = 1 just Rz(θ₁) Tz(d₁),
after the base transform A₀), its axis z, and what the table gives in DH
frame i (centre of mass, inertia, the tool point) is moved into body i's
frame through Tx(a_i) Rx(α_i).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from base_reaction_planner.core.model.chain import (
    REVOLUTE,
    Inertial,
    JointLimits,
    Link,
    SerialChain,
)
from base_reaction_planner.core.model.transforms import dh_transform


@dataclass(frozen=True)
class DHRow:
    """One row of a standard DH table: a [m], α [rad], d [m], θ [rad] (offsets of the joint variable)."""

    name: str
    joint_type: str = REVOLUTE
    a: float = 0.0
    alpha: float = 0.0
    d: float = 0.0
    theta: float = 0.0
    inertial: Inertial = field(default_factory=Inertial)  # body i in DH frame i
    limits: JointLimits = field(default_factory=JointLimits)

    def __post_init__(self) -> None:
        for label in ("a", "alpha", "d", "theta"):
            value = float(getattr(self, label))
            if not np.isfinite(value):
                raise ValueError(f"joint {self.name!r}: DH {label} must be finite, got {value}")
            object.__setattr__(self, label, value)

    def before(self) -> np.ndarray:
        """Rz(θ) Tz(d): the constant part before the joint's motion."""
        return dh_transform(0.0, 0.0, self.d, self.theta)

    def after(self) -> np.ndarray:
        """Tx(a) Rx(α): the constant part after it."""
        return dh_transform(self.a, self.alpha, 0.0, 0.0)


def dh_chain(rows, base_transform=None, tool_transform=None, gravity=(0.0, 0.0, 0.0),
             base_frame: str = "base_link") -> SerialChain:
    """The chain of a DH table; ``tool_transform`` is the tool frame in DH frame m."""
    rows = tuple(rows)
    if not rows:
        raise ValueError("a chain needs at least one link")
    links = []
    previous = np.eye(4)  # Tx(a_{i−1}) Rx(α_{i−1}); the base transform A₀ is the chain's own
    for row in rows:
        after = row.after()
        links.append(Link(row.name, row.joint_type, previous @ row.before(), (0.0, 0.0, 1.0),
                          row.inertial.expressed_in(after), row.limits))
        previous = after
    tool = np.eye(4) if tool_transform is None else np.asarray(tool_transform, dtype=float)
    return SerialChain(tuple(links), np.eye(4) if base_transform is None else base_transform, previous @ tool,
                       np.asarray(gravity, dtype=float), base_frame)
