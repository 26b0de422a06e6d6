"""The report's example arm (§8, appendix) with this project's assumed parameters.

The report gives the kinematics of NASA's 4-DOF traction-drive arm but no
lengths, masses or inertias. The numbers here are **assumptions of this
project**, fixed in ``shared/design/reference-arm.md`` so that every test,
benchmark and plot speaks of the same arm.
"""

from __future__ import annotations

import numpy as np

from .chain import Link, SerialChain
from .dh import xyz_rpy_transform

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


def nasa_4dof(gravity=(0.0, 0.0, 0.0)) -> SerialChain:
    """The 4-DOF arm of eqs. (A.1)–(A.6): joints ``joint_1`` … ``joint_4``, base ``base_link``."""
    arm = dict(mass=LINK_MASS, com=LINK_COM, inertia=LINK_INERTIA)
    links = (
        Link("joint_1", a=0.0, alpha=-np.pi / 2),
        Link("joint_2", a=L2, alpha=np.pi / 2, **arm),
        Link("joint_3", a=0.0, alpha=np.pi / 2),
        Link("joint_4", a=L3, alpha=0.0, **arm),
    )
    return SerialChain(
        links=links,
        base_transform=xyz_rpy_transform((L1, 0.0, 0.0), (0.0, 0.0, 0.0)),
        gravity=np.asarray(gravity, dtype=float),
        base_frame="base_link",
    )
