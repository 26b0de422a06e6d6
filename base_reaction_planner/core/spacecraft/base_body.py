"""The spacecraft body the arm is mounted on: one rigid body, fixed in the arm's base frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.errors import InvalidRequest


@dataclass(frozen=True)
class BaseBody:
    """Mass [kg], centre of mass [m, base frame] and inertia about it [kg m², base axes] of the base body.

    The arm's chain starts in the base frame; the base body is everything the
    chain's first joint is mounted on (the spacecraft, with whatever is rigidly
    attached to it).
    """

    mass: float
    center_of_mass: np.ndarray  # (3,)
    inertia: np.ndarray  # (3, 3), symmetric, positive definite

    def __post_init__(self) -> None:
        mass = float(self.mass)
        com = np.asarray(self.center_of_mass, dtype=float).reshape(3)
        inertia = np.asarray(self.inertia, dtype=float)
        if inertia.shape == (6,):  # URDF order: ixx ixy ixz iyy iyz izz
            ixx, ixy, ixz, iyy, iyz, izz = inertia
            inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        inertia = inertia.reshape(3, 3)
        if not (np.isfinite(mass) and mass > 0.0):
            raise InvalidRequest(f"base body mass must be finite and > 0 kg, got {mass}")
        if not (np.all(np.isfinite(com)) and np.all(np.isfinite(inertia))):
            raise InvalidRequest("base body centre of mass and inertia must be finite")
        scale = max(1.0, float(np.max(np.abs(inertia))))
        if not np.allclose(inertia, inertia.T, atol=1e-12 * scale):
            raise InvalidRequest("base body inertia must be symmetric")
        if np.min(np.linalg.eigvalsh(inertia)) <= 0.0:
            raise InvalidRequest(f"base body inertia must be positive definite, eigenvalues "
                                 f"{np.linalg.eigvalsh(inertia).tolist()}")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "center_of_mass", com)
        object.__setattr__(self, "inertia", inertia)
