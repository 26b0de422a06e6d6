"""Recursive Newton–Euler dynamics and the base reaction (§6.2).

Forward recursion: :func:`kinematics.chain_motion`. Backward recursion here,
with every force in the base frame and every moment about the base frame's
origin, so that the wrench the base applies to body 1 is read off directly.
The *base reaction* is the wrench the arm exerts **on** the base: its negative.
Gravity is the chain's ``gravity`` vector [m/s²].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.model.chain import SerialChain
from base_reaction_planner.core.model.kinematics import ChainMotion, chain_motion
from base_reaction_planner.core.model.vectors import cross, matvec


@dataclass(frozen=True)
class Dynamics:
    """RNEA results for a batch of N states, base frame, SI units."""

    base_force: np.ndarray  # (N, 3) F₀ [N], by the arm on the base
    base_moment: np.ndarray  # (N, 3) N₀ [N m], about the base origin
    joint_efforts: np.ndarray  # (N, m) τ [N m] or [N]


def _body_terms(chain: SerialChain, mo: ChainMotion, bodies=slice(None)):
    """Per body i (frame i): COM c_i, its velocity, F_i = m(a_c − g), moment N_i about the COM, I_i ω_i.

    ``bodies`` selects bodies (indices 0 … m−1 of bodies 1 … m), e.g. only those with mass.
    """
    index = np.arange(chain.dof)[bodies] + 1
    rot = mo.rotations[:, index]
    w, wd = mo.omega[:, index], mo.omega_dot[:, index]
    s = matvec(rot, chain.centres_of_mass[None, bodies])
    centres = mo.origins[:, index] + s
    velocity = mo.velocity[:, index] + cross(w, s)
    acc = mo.acceleration[:, index] + cross(wd, s) + cross(w, cross(w, s))
    forces = chain.masses[None, bodies, None] * (acc - chain.gravity)
    # I ω in the base frame as R (I_body (Rᵀ ω)): cheaper than forming R I Rᵀ
    rot_t = np.swapaxes(rot, -1, -2)
    spin = matvec(rot, matvec(chain.inertias[None, bodies], matvec(rot_t, w)))
    moments = matvec(rot, matvec(chain.inertias[None, bodies], matvec(rot_t, wd))) + cross(w, spin)
    return centres, velocity, forces, moments, spin


def _suffix_sum(x: np.ndarray) -> np.ndarray:
    """Σ_{k ≥ i} x_k along axis 1: what body i and those outboard of it carry."""
    return np.cumsum(x[:, ::-1], axis=1)[:, ::-1]


def inverse_dynamics(chain: SerialChain, q, qd, qdd) -> Dynamics:
    """Base reaction (F₀, N₀) and joint efforts for states (q, q̇, q̈).

    Backward recursion f_i = F_i + f_{i+1}, n_i = c_i × F_i + N_i + n_{i+1}
    (moments about the base origin), written as suffix sums over the bodies.
    Shapes ``(m,)`` or ``(N, m)``; the result always has a leading N axis.
    """
    return inverse_dynamics_of_motion(chain, chain_motion(chain, q, qd, qdd))


def inverse_dynamics_of_motion(chain: SerialChain, mo: ChainMotion) -> Dynamics:
    """:func:`inverse_dynamics` of an already computed :class:`ChainMotion`."""
    centres, _, forces, moments, _ = _body_terms(chain, mo)
    f = _suffix_sum(forces)
    n_o = _suffix_sum(cross(centres, forces) + moments)
    axes = mo.axes
    about_joint = n_o - cross(mo.joint_points, f)
    efforts = np.where(chain.is_revolute[None], np.sum(axes * about_joint, axis=2), np.sum(axes * f, axis=2))
    return Dynamics(base_force=-f[:, 0], base_moment=-n_o[:, 0], joint_efforts=efforts)


def base_wrench(chain: SerialChain, q, qd, qdd) -> tuple[np.ndarray, np.ndarray]:
    """(F₀, N₀), each (N, 3): the wrench the arm exerts on the base."""
    return base_wrench_of_motion(chain, chain_motion(chain, q, qd, qdd))


def base_wrench_of_motion(chain: SerialChain, mo: ChainMotion) -> tuple[np.ndarray, np.ndarray]:
    """(F₀, N₀) of an already computed :class:`ChainMotion`: −Σ F_i and −Σ (c_i × F_i + N_i) over the bodies.

    Bodies without mass or inertia carry nothing and are skipped.
    """
    centres, _, forces, moments, _ = _body_terms(chain, mo, chain.dynamic_bodies)
    return -forces.sum(axis=1), -(cross(centres, forces) + moments).sum(axis=1)


def momentum(chain: SerialChain, q, qd) -> tuple[np.ndarray, np.ndarray]:
    """Linear momentum P [kg m/s] and angular momentum L₀ about the base origin [kg m²/s], base axes.

    The arm's own, with the base held. With zero gravity F₀ = −dP/dt and
    N₀ = −dL₀/dt; used for jump impulses and for the spacecraft's momentum budget.
    """
    return momentum_of_motion(chain, chain_motion(chain, q, qd))


def momentum_of_motion(chain: SerialChain, mo: ChainMotion) -> tuple[np.ndarray, np.ndarray]:
    """:func:`momentum` of an already computed :class:`ChainMotion` (its accelerations are not used)."""
    centres, velocity, _, _, spin = _body_terms(chain, mo)
    linear = chain.masses[None, :, None] * velocity
    return linear.sum(axis=1), (cross(centres, linear) + spin).sum(axis=1)
