"""Test chains besides the report's arm (a helper module, not a test).

``seven_dof_chain`` is a made-up 7-joint arm meant to exercise every branch of
the core: one prismatic joint (joint 4), non-zero DH a, α, d and θ offsets on
every link, a base transform and a tool transform that are not the identity,
and on every body a mass, an off-axis centre of mass and a full (non-diagonal,
positive-definite, physically realisable) inertia tensor. Its reach is about
1.5 m and its positional Jacobian has full row rank 3 at q = 0.3·ones.
The numbers are arbitrary test data, not a real robot.
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.model.chain import PRISMATIC, REVOLUTE, Inertial, SerialChain
from base_reaction_planner.core.model.dh import DHRow, dh_chain
from base_reaction_planner.core.model.transforms import xyz_rpy_transform


def _inertia(principal, rpy) -> np.ndarray:
    """R diag(principal) Rᵀ: a full tensor about the COM, in the body's frame."""
    ixx, iyy, izz = principal
    # Triangle inequalities: a real rigid body can have these principal moments.
    assert ixx + iyy > izz and iyy + izz > ixx and izz + ixx > iyy
    rot = xyz_rpy_transform((0.0, 0.0, 0.0), rpy)[:3, :3]
    return rot @ np.diag(principal) @ rot.T


# Per link: joint type; DH a [m], alpha [rad], d [m] (offset, for the prismatic one), theta
# offset [rad]; mass [kg]; COM in the body's own frame [m]; principal moments of inertia
# [kg m²] and the roll-pitch-yaw of their axes in the body's frame [rad].
_LINKS = (
    ("joint_1", REVOLUTE, 0.05, -np.pi / 2, 0.25, 0.10,
     4.0, (0.02, -0.03, 0.10), (0.05, 0.04, 0.03), (0.3, -0.2, 0.5)),
    ("joint_2", REVOLUTE, 0.45, 0.30, 0.05, -0.20,
     6.0, (-0.22, 0.02, 0.03), (0.02, 0.11, 0.12), (-0.4, 0.1, 0.2)),
    ("joint_3", REVOLUTE, 0.10, np.pi / 2, 0.08, 0.15,
     2.5, (-0.04, 0.05, -0.02), (0.015, 0.02, 0.012), (0.7, 0.3, -0.6)),
    ("joint_4", PRISMATIC, 0.05, -np.pi / 2, 0.30, 0.25,
     3.0, (0.01, -0.02, -0.12), (0.04, 0.035, 0.01), (0.1, 0.5, 0.2)),
    ("joint_5", REVOLUTE, 0.30, np.pi / 2, 0.04, -0.10,
     2.0, (-0.14, 0.01, 0.02), (0.004, 0.02, 0.019), (-0.2, -0.3, 0.4)),
    ("joint_6", REVOLUTE, 0.08, -np.pi / 2, 0.12, 0.30,
     1.2, (-0.03, 0.02, 0.04), (0.003, 0.004, 0.0025), (0.9, -0.5, 0.1)),
    ("joint_7", REVOLUTE, 0.10, 0.40, 0.06, -0.05,
     0.8, (-0.04, 0.01, 0.02), (0.0015, 0.002, 0.001), (0.2, 0.6, -0.7)),
)

BASE_TRANSFORM = xyz_rpy_transform((0.10, -0.20, 0.30), (0.20, -0.10, 0.30))
TOOL_TRANSFORM = xyz_rpy_transform((0.05, 0.02, 0.10), (0.10, 0.20, -0.30))


def seven_dof_rows() -> tuple[DHRow, ...]:
    """The DH table of the 7-joint test arm (inertial parameters in DH frame i)."""
    return tuple(
        DHRow(name, kind, a, alpha, d, theta, Inertial(mass, com, _inertia(principal, axes)))
        for name, kind, a, alpha, d, theta, mass, com, principal, axes in _LINKS
    )


def seven_dof_chain(gravity=(0.0, 0.0, 0.0)) -> SerialChain:
    """A 7-joint test arm, joint 4 prismatic.

    Joints ``joint_1`` … ``joint_7``, base frame ``base_link``; ``gravity`` in m/s²;
    the tool frame is ``TOOL_TRANSFORM`` in DH frame 7.
    """
    return dh_chain(seven_dof_rows(), BASE_TRANSFORM, TOOL_TRANSFORM, gravity, "base_link")
