"""A serial chain of revolute and prismatic joints on a fixed base.

Conventions (as the report's appendix):

* Standard DH: frame i = frame i−1 · Rot_z(θ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i).
  Joint i moves along/about the z axis of frame i−1. For a revolute joint
  θ_i = q_i + θ-offset; for a prismatic one d_i = q_i + d-offset.
* Frame 0 = ``base_transform`` expressed in the base frame (the report's A₀).
  Everything the core returns is in the base frame, moments about its origin.
* Body i moves with frame i; its centre of mass [m] and inertia about that
  centre [kg m²] are given in frame i.
* The end-effector point E is ``tool_transform`` applied to frame m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

REVOLUTE = "revolute"
PRISMATIC = "prismatic"


@dataclass(frozen=True)
class Link:
    """One joint and the body it moves (body i moves with frame i)."""

    name: str
    joint_type: str = REVOLUTE
    a: float = 0.0
    alpha: float = 0.0
    d: float = 0.0
    theta: float = 0.0
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    lower: float = -np.inf
    upper: float = np.inf
    max_velocity: float = np.inf

    def __post_init__(self) -> None:
        object.__setattr__(self, "com", np.asarray(self.com, dtype=float).reshape(3))
        inertia = np.asarray(self.inertia, dtype=float)
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        object.__setattr__(self, "inertia", inertia.reshape(3, 3))
        if self.joint_type not in (REVOLUTE, PRISMATIC):
            raise ValueError(f"link {self.name!r}: joint_type must be 'revolute' or 'prismatic', not {self.joint_type!r}")
        for label, value in (("a", self.a), ("alpha", self.alpha), ("d", self.d), ("theta", self.theta), ("mass", self.mass)):
            if not np.isfinite(value):
                raise ValueError(f"link {self.name!r}: {label} must be finite, got {value}")
        if self.mass < 0:
            raise ValueError(f"link {self.name!r}: mass must be >= 0, got {self.mass}")
        if not np.all(np.isfinite(self.com)) or not np.all(np.isfinite(self.inertia)):
            raise ValueError(f"link {self.name!r}: centre of mass and inertia must be finite")
        if not np.allclose(self.inertia, self.inertia.T, atol=1e-12):
            raise ValueError(f"link {self.name!r}: inertia tensor must be symmetric")
        if np.min(np.linalg.eigvalsh(self.inertia)) < -1e-12:
            raise ValueError(f"link {self.name!r}: inertia tensor must be positive semi-definite")
        if not self.lower <= self.upper:
            raise ValueError(f"link {self.name!r}: lower limit {self.lower} exceeds upper limit {self.upper}")
        if not self.max_velocity > 0:
            raise ValueError(f"link {self.name!r}: max_velocity must be > 0, got {self.max_velocity}")


@dataclass(frozen=True)
class SerialChain:
    """A serial manipulator: links from the base outwards, plus fixed transforms."""

    links: tuple[Link, ...]
    base_transform: np.ndarray = field(default_factory=lambda: np.eye(4))
    tool_transform: np.ndarray = field(default_factory=lambda: np.eye(4))
    gravity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    base_frame: str = "base_link"

    def __post_init__(self) -> None:
        object.__setattr__(self, "links", tuple(self.links))
        for name in ("base_transform", "tool_transform"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (4, 4) or not np.all(np.isfinite(value)):
                raise ValueError(f"{name} must be a finite 4x4 matrix")
            object.__setattr__(self, name, value)
        gravity = np.asarray(self.gravity, dtype=float).reshape(3)
        if not np.all(np.isfinite(gravity)):
            raise ValueError("gravity must be finite")
        object.__setattr__(self, "gravity", gravity)
        if not self.links:
            raise ValueError("a chain needs at least one link")
        names = [link.name for link in self.links]
        if len(set(names)) != len(names):
            raise ValueError(f"joint names must be unique, got {names}")

    @property
    def dof(self) -> int:
        """Number of joints m."""
        return len(self.links)

    @cached_property
    def joint_names(self) -> list[str]:
        return [link.name for link in self.links]

    @cached_property
    def is_revolute(self) -> np.ndarray:
        return np.array([link.joint_type == REVOLUTE for link in self.links])

    @cached_property
    def dh_table(self) -> np.ndarray:
        """(m, 4) rows a, α, d, θ (offsets for the joint variable)."""
        return np.array([[link.a, link.alpha, link.d, link.theta] for link in self.links])

    @cached_property
    def lower_limits(self) -> np.ndarray:
        return np.array([link.lower for link in self.links])

    @cached_property
    def upper_limits(self) -> np.ndarray:
        return np.array([link.upper for link in self.links])

    @cached_property
    def velocity_limits(self) -> np.ndarray:
        return np.array([link.max_velocity for link in self.links])

    @cached_property
    def total_mass(self) -> float:
        return float(sum(link.mass for link in self.links))

    @cached_property
    def masses(self) -> np.ndarray:
        return np.array([link.mass for link in self.links])

    @cached_property
    def centres_of_mass(self) -> np.ndarray:
        """(m, 3) centre of mass of each body in its own frame [m]."""
        return np.array([link.com for link in self.links])

    @cached_property
    def inertias(self) -> np.ndarray:
        """(m, 3, 3) inertia of each body about its centre of mass, own frame axes [kg m²]."""
        return np.array([link.inertia for link in self.links])
