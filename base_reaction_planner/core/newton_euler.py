"""Recursive Newton–Euler dynamics and the base reaction (§6.2).

Forward recursion: :func:`kinematics.chain_motion`. Backward recursion here,
with every force in the base frame and every moment about the base frame's
origin, so that the wrench the base applies to body 1 is read off directly.
The *base reaction* is the wrench the arm exerts **on** the base: its negative
(reference-arm.md). Gravity is the chain's ``gravity`` vector [m/s²].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .chain import SerialChain
from .kinematics import ChainMotion, chain_motion
from .vectors import cross, matvec


@dataclass(frozen=True)
class Dynamics:
    """RNEA results for a batch of N states, base frame, SI units."""

    base_force: np.ndarray  # (N, 3) F₀ [N], by the arm on the base
    base_moment: np.ndarray  # (N, 3) N₀ [N m], about the base origin
    joint_efforts: np.ndarray  # (N, m) τ [N m] or [N]


def _body_terms(chain: SerialChain, mo: ChainMotion) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per body: COM position c_i, net force F_i = m(a_c − g), moment N_i about the COM."""
    n, m = mo.origins.shape[0], chain.dof
    centres = np.empty((n, m, 3))
    forces = np.empty((n, m, 3))
    moments = np.empty((n, m, 3))
    for i, link in enumerate(chain.links):
        rot = mo.rotations[:, i + 1]
        w, wd = mo.omega[:, i + 1], mo.omega_dot[:, i + 1]
        s = rot @ link.com
        centres[:, i] = mo.origins[:, i + 1] + s
        acc = mo.acceleration[:, i + 1] + cross(wd, s) + cross(w, cross(w, s))
        forces[:, i] = link.mass * (acc - chain.gravity)
        inertia = rot @ link.inertia @ np.swapaxes(rot, 1, 2)
        moments[:, i] = matvec(inertia, wd) + cross(w, matvec(inertia, w))
    return centres, forces, moments


def inverse_dynamics(chain: SerialChain, q, qd, qdd) -> Dynamics:
    """Base reaction (F₀, N₀) and joint efforts for states (q, q̇, q̈).

    Shapes ``(m,)`` or ``(N, m)``; the result always has a leading N axis.
    """
    mo = chain_motion(chain, q, qd, qdd)
    centres, forces, moments = _body_terms(chain, mo)
    n, m = forces.shape[:2]
    f = np.zeros((n, 3))
    n_o = np.zeros((n, 3))
    efforts = np.empty((n, m))
    axes = mo.axes
    for i in range(m - 1, -1, -1):
        f = f + forces[:, i]
        n_o = n_o + cross(centres[:, i], forces[:, i]) + moments[:, i]
        if chain.links[i].joint_type == "revolute":
            about_joint = n_o - cross(mo.origins[:, i], f)
            efforts[:, i] = np.einsum("ni,ni->n", axes[:, i], about_joint)
        else:
            efforts[:, i] = np.einsum("ni,ni->n", axes[:, i], f)
    return Dynamics(base_force=-f, base_moment=-n_o, joint_efforts=efforts)


def base_wrench(chain: SerialChain, q, qd, qdd) -> tuple[np.ndarray, np.ndarray]:
    """(F₀, N₀), each (N, 3): the wrench the arm exerts on the base."""
    dyn = inverse_dynamics(chain, q, qd, qdd)
    return dyn.base_force, dyn.base_moment


def momentum(chain: SerialChain, q, qd) -> tuple[np.ndarray, np.ndarray]:
    """Linear momentum P [kg m/s] and angular momentum L₀ about the base origin [kg m²/s].

    Used for jump impulses and as the physics oracle F₀ = −dP/dt, N₀ = −dL₀/dt
    (zero gravity).
    """
    mo = chain_motion(chain, q, qd)
    n = mo.origins.shape[0]
    p = np.zeros((n, 3))
    ang = np.zeros((n, 3))
    for i, link in enumerate(chain.links):
        rot = mo.rotations[:, i + 1]
        w = mo.omega[:, i + 1]
        s = rot @ link.com
        c = mo.origins[:, i + 1] + s
        vc = mo.velocity[:, i + 1] + cross(w, s)
        inertia = rot @ link.inertia @ np.swapaxes(rot, 1, 2)
        p += link.mass * vc
        ang += link.mass * cross(c, vc) + matvec(inertia, w)
    return p, ang
