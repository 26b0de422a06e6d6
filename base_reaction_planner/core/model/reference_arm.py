"""The report's example arm (§8, appendix) with this project's assumed parameters.

The report gives the kinematics of NASA's 4-DOF traction-drive arm but no
lengths, masses or inertias. The numbers here are **assumptions of this
project** (docs/reference-arm.md), so that every test, benchmark and plot
speaks of the same arm.
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.model.chain import Inertial, SerialChain
from base_reaction_planner.core.model.dh import DHRow, dh_chain
from base_reaction_planner.core.model.transforms import xyz_rpy_transform

L1, L2, L3 = 0.5, 1.0, 1.0
"""Link lengths l₁, l₂, l₃ [m] (assumed)."""

LINK_MASS = 10.0
"""Mass of link 2 and link 3 [kg] (assumed); the joint bodies 1 and 3 are massless."""

LINK_COM = (-0.5, 0.0, 0.0)
LINK_INERTIA = (0.01, 10.0 / 12.0, 10.0 / 12.0)

START_POSITIONS = np.array([0.0, 0.37183426, -1.10714872, 2.1639961])
"""q₀ [rad]: FK(q₀) = r_i to about 1e-8 m (one of four IK branches with q₁ = 0)."""

START_POINT = np.array([1.5, 0.5, 0.5])
GOAL_POINT = np.array([1.2, -0.5, 0.2])
DURATION = 2.0
MAX_ACCELERATION = 2.0
TIME_STEP = 0.1


BASE_TRANSFORM = xyz_rpy_transform((L1, 0.0, 0.0), (0.0, 0.0, 0.0))
"""A₀: frame 0 in the base frame, eq. (A.1)."""


def dh_rows() -> tuple[DHRow, ...]:
    """The DH table of eqs. (A.2)–(A.5) with the assumed inertial parameters (in DH frame i)."""
    arm = Inertial(LINK_MASS, LINK_COM, LINK_INERTIA)
    return (
        DHRow("joint_1", a=0.0, alpha=-np.pi / 2),
        DHRow("joint_2", a=L2, alpha=np.pi / 2, inertial=arm),
        DHRow("joint_3", a=0.0, alpha=np.pi / 2),
        DHRow("joint_4", a=L3, alpha=0.0, inertial=arm),
    )


def nasa_4dof(gravity=(0.0, 0.0, 0.0)) -> SerialChain:
    """The 4-DOF arm of eqs. (A.1)–(A.6): joints ``joint_1`` … ``joint_4``, base ``base_link``."""
    return dh_chain(dh_rows(), base_transform=BASE_TRANSFORM, gravity=gravity, base_frame="base_link")
