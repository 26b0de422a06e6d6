"""A serial chain of revolute and prismatic joints on a fixed base, as URDF and Pinocchio model it.

Conventions:

* Frame 0 is ``base_transform`` expressed in the base frame (the report's A₀;
  the identity for a URDF chain, whose root link is the base frame).
  Everything the core returns is in the base frame, moments about its origin.
* Joint i sits at ``placement`` (its frame in the frame of body i−1 at q = 0,
  a URDF joint ``<origin>``) and turns about / slides along the unit
  ``axis`` given in that joint frame. Body i's frame is the joint frame moved
  by q_i: Rot(axis, q_i) for a revolute joint, Trans(axis · q_i) for a
  prismatic one. So body i's frame = body (i−1)'s · placement_i · motion_i(q_i).
* Body i's mass [kg], centre of mass [m] and inertia about that centre
  [kg m²] are given in body i's frame (:class:`Inertial`).
* The end-effector point E (and tool frame) is ``tool_transform`` in body m's frame.

A standard DH table is one way to build such a chain (:mod:`.dh`), a URDF
another (:mod:`.urdf`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

REVOLUTE = "revolute"
PRISMATIC = "prismatic"
JOINT_TYPES = (REVOLUTE, PRISMATIC)


def _require_finite(owner: str, label: str, value) -> None:
    if not np.all(np.isfinite(value)):
        raise ValueError(f"{owner}: {label} must be finite, got {np.asarray(value).tolist()}")


@dataclass(frozen=True)
class Inertial:
    """Mass [kg], centre of mass [m] and inertia about it [kg m²] of a rigid body, in one frame's coordinates."""

    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    owner: str = "body"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", float(self.mass))
        object.__setattr__(self, "com", np.asarray(self.com, dtype=float).reshape(3))
        inertia = np.asarray(self.inertia, dtype=float)
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        object.__setattr__(self, "inertia", inertia.reshape(3, 3))
        _require_finite(self.owner, "mass", self.mass)
        _require_finite(self.owner, "centre of mass", self.com)
        _require_finite(self.owner, "inertia", self.inertia)
        if self.mass < 0:
            raise ValueError(f"{self.owner}: mass must be >= 0, got {self.mass}")
        scale = max(1.0, float(np.max(np.abs(self.inertia))))
        if not np.allclose(self.inertia, self.inertia.T, atol=1e-12 * scale):
            raise ValueError(f"{self.owner}: inertia tensor must be symmetric")
        if np.min(np.linalg.eigvalsh(self.inertia)) < -1e-12 * scale:
            raise ValueError(f"{self.owner}: inertia tensor must be positive semi-definite, "
                             f"eigenvalues {np.linalg.eigvalsh(self.inertia).tolist()}")

    def expressed_in(self, transform: np.ndarray) -> "Inertial":
        """The same body in the coordinates of a frame in which this frame sits at ``transform``."""
        rot = transform[:3, :3]
        return Inertial(self.mass, rot @ self.com + transform[:3, 3], rot @ self.inertia @ rot.T, self.owner)

    def __add__(self, other: "Inertial") -> "Inertial":
        """Two bodies in the same frame lumped into one (exact: parallel-axis theorem)."""
        mass = self.mass + other.mass
        if mass == 0.0:
            return Inertial(0.0, np.zeros(3), self.inertia + other.inertia, self.owner)
        com = (self.mass * self.com + other.mass * other.com) / mass
        inertia = np.zeros((3, 3))
        for body in (self, other):
            d = body.com - com
            inertia += body.inertia + body.mass * (d @ d * np.eye(3) - np.outer(d, d))
        return Inertial(mass, com, inertia, self.owner)


NO_LIMIT = 1e9
"""A joint limit of this magnitude or more is no limit: :class:`JointLimits` stores it as ±inf (the one way
the model says "none"). Parameter tables write it as ±1e9, as ROS parameter files carry no infinity."""


@dataclass(frozen=True)
class JointLimits:
    """Position [rad | m], speed [rad/s | m/s], acceleration [rad/s² | m/s²] and effort [N m | N] limits.

    Infinite means none (a continuous joint has no position limits); a value of magnitude
    :data:`NO_LIMIT` or more is stored as infinite.
    """

    lower: float = -np.inf
    upper: float = np.inf
    velocity: float = np.inf
    acceleration: float = np.inf
    effort: float = np.inf
    owner: str = "joint"

    def __post_init__(self) -> None:
        for name in ("lower", "upper", "velocity", "acceleration", "effort"):
            value = float(getattr(self, name))
            if np.isnan(value):
                raise ValueError(f"{self.owner}: {name} limit must be a number, got nan")
            if abs(value) >= NO_LIMIT:
                value = float(np.copysign(np.inf, value))
            object.__setattr__(self, name, value)
        if not self.lower <= self.upper:
            raise ValueError(f"{self.owner}: lower limit {self.lower} exceeds upper limit {self.upper}")
        for name in ("velocity", "acceleration", "effort"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{self.owner}: {name} limit must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True)
class Link:
    """One joint and the body it moves (body i moves with joint i)."""

    name: str  # the joint's name
    joint_type: str = REVOLUTE
    placement: np.ndarray = field(default_factory=lambda: np.eye(4))  # joint frame in body i−1's frame at q = 0
    axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))  # unit, joint frame
    inertial: Inertial = field(default_factory=Inertial)  # body i, in its own frame
    limits: JointLimits = field(default_factory=JointLimits)
    body_name: str = ""  # the moved body's name (a URDF link), if it has one

    def __post_init__(self) -> None:
        if self.joint_type not in JOINT_TYPES:
            raise ValueError(f"joint {self.name!r}: joint_type must be 'revolute' or 'prismatic', not {self.joint_type!r}")
        placement = np.asarray(self.placement, dtype=float)
        if placement.shape != (4, 4):
            raise ValueError(f"joint {self.name!r}: placement must be a 4x4 transform")
        _require_finite(f"joint {self.name!r}", "placement", placement)
        rot = placement[:3, :3]
        if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-9) or np.linalg.det(rot) < 0:
            raise ValueError(f"joint {self.name!r}: placement rotation is not a rotation matrix")
        object.__setattr__(self, "placement", placement)
        axis = np.asarray(self.axis, dtype=float).reshape(3)
        _require_finite(f"joint {self.name!r}", "axis", axis)
        norm = float(np.linalg.norm(axis))
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(f"joint {self.name!r}: axis must be a unit vector, got {axis.tolist()} (norm {norm:.6g})")
        object.__setattr__(self, "axis", axis / norm)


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
    def placements(self) -> np.ndarray:
        """(m, 4, 4) joint frames in their parent body's frame at q = 0."""
        return np.array([link.placement for link in self.links])

    @cached_property
    def joint_axes(self) -> np.ndarray:
        """(m, 3) unit joint axes in their joint frames."""
        return np.array([link.axis for link in self.links])

    def _limit(self, name: str) -> np.ndarray:
        return np.array([getattr(link.limits, name) for link in self.links])

    @cached_property
    def lower_limits(self) -> np.ndarray:
        return self._limit("lower")

    @cached_property
    def upper_limits(self) -> np.ndarray:
        return self._limit("upper")

    @cached_property
    def velocity_limits(self) -> np.ndarray:
        return self._limit("velocity")

    @cached_property
    def acceleration_limits(self) -> np.ndarray:
        return self._limit("acceleration")

    @cached_property
    def effort_limits(self) -> np.ndarray:
        return self._limit("effort")

    @cached_property
    def dynamic_bodies(self) -> np.ndarray:
        """Indices (0 … m−1) of the bodies with mass or inertia: the only ones that load the base."""
        return np.flatnonzero((self.masses > 0.0) | np.any(self.inertias != 0.0, axis=(1, 2)))

    @cached_property
    def total_mass(self) -> float:
        return float(self.masses.sum())

    @cached_property
    def masses(self) -> np.ndarray:
        return np.array([link.inertial.mass for link in self.links])

    @cached_property
    def centres_of_mass(self) -> np.ndarray:
        """(m, 3) centre of mass of each body in its own frame [m]."""
        return np.array([link.inertial.com for link in self.links])

    @cached_property
    def inertias(self) -> np.ndarray:
        """(m, 3, 3) inertia of each body about its centre of mass, own frame axes [kg m²]."""
        return np.array([link.inertial.inertia for link in self.links])
