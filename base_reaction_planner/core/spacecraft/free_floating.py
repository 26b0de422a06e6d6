"""What a plan does to a free-floating base: the base's pose and the tool's path in inertial space.

The plan is made for a held base. If instead the base floats free with zero
initial momentum while the joints follow the plan (attitude control off, a
free-flying servicer), the momentum of the whole system — base body and arm —
stays zero. In base axes, with ξ = (v, ω) the velocity of the base origin and
the base's angular velocity,

    [ M E    −[S]× ] ξ  =  − [ P_arm ]          S = Σ mᵢ cᵢ  (first moment of every body about the base origin)
    [ [S]×    I_O  ]         [ L_arm ]          I_O: inertia of every body about the base origin

where P_arm, L_arm are the arm's momentum with the base held (about the
base origin, :func:`~base_reaction_planner.core.model.newton_euler.momentum`)
and the sums run over the base body and the arm's bodies at the joint
configuration: the generalized-Jacobian formulation of free-floating
manipulators (Umetani and Yoshida), written with the base's own twist. ξ
depends on the joints' state only, so the base pose follows by quadrature:
ṙ = R v, Ṙ = R [ω]×, integrated by the classical Runge–Kutta method on the
plan's output grid (the joints' state at the midpoints by cubic Hermite
interpolation of q, q̇, q̈). The inertial frame is the base frame at t = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.errors import InvalidRequest
from base_reaction_planner.core.model.chain import SerialChain
from base_reaction_planner.core.model.kinematics import chain_frames
from base_reaction_planner.core.model.newton_euler import momentum
from base_reaction_planner.core.model.rotations import rotation_vector
from base_reaction_planner.core.model.vectors import matvec, skew
from base_reaction_planner.core.spacecraft.base_body import BaseBody


@dataclass(frozen=True)
class FreeFloatingMotion:
    """The base and the tool over the plan's samples if the base floats free (inertial frame: the base frame at 0)."""

    time: np.ndarray  # (N,) [s]
    base_position: np.ndarray  # (N, 3) base frame origin [m], inertial frame
    base_rotation: np.ndarray  # (N, 3, 3) base axes in the inertial frame
    base_velocity: np.ndarray  # (N, 3) velocity of the base origin [m/s], base axes
    base_angular_velocity: np.ndarray  # (N, 3) [rad/s], base axes
    tool_position: np.ndarray  # (N, 3) the tool point [m], inertial frame
    line_deviation: np.ndarray  # (N,) distance of the tool point from the planned line segment [m]
    goal: np.ndarray  # (3,) the planned goal [m], inertial frame

    @property
    def attitude_change(self) -> tuple[float, np.ndarray]:
        """(angle [rad], unit axis in the inertial frame) of the base's rotation from t = 0 to the end."""
        phi = rotation_vector(self.base_rotation[-1][None])[0]
        angle = float(np.linalg.norm(phi))
        return angle, (phi / angle if angle > 0.0 else np.zeros(3))

    @property
    def position_drift(self) -> float:
        """How far the base origin moved [m]."""
        return float(np.linalg.norm(self.base_position[-1]))

    @property
    def max_line_deviation(self) -> float:
        """Largest distance of the tool point from the planned line [m]."""
        return float(np.max(self.line_deviation))

    @property
    def goal_miss(self) -> float:
        """How far from the goal the tool ends [m]."""
        return float(np.linalg.norm(self.tool_position[-1] - self.goal))


def mass_properties(chain: SerialChain, base: BaseBody, q: np.ndarray):
    """(M [kg], S (N, 3) [kg m], I_O (N, 3, 3) [kg m²]) of base body and arm at configurations q (N, m),
    about the base origin, base axes."""
    frames = chain_frames(chain, q)
    rot = frames.rotations[:, 1:]
    centres = frames.origins[:, 1:] + matvec(rot, chain.centres_of_mass[None])
    masses = chain.masses[None, :, None]
    total = base.mass + float(np.sum(chain.masses))
    first = base.mass * base.center_of_mass + np.sum(masses * centres, axis=1)
    inertia = (rot @ chain.inertias[None] @ np.swapaxes(rot, -1, -2)).sum(axis=1)
    inertia = inertia + base.inertia + _point_inertia(base.mass, base.center_of_mass[None])[0]
    inertia = inertia + np.sum(_point_inertia(chain.masses[None, :], centres), axis=1)
    return total, first, inertia


def _point_inertia(mass, c: np.ndarray) -> np.ndarray:
    """m (|c|² E − c cᵀ), batched over the leading axes of c (..., 3)."""
    outer = c[..., :, None] * c[..., None, :]
    square = np.sum(c * c, axis=-1)[..., None, None]
    return np.asarray(mass)[..., None, None] * (square * np.eye(3) - outer)


def base_twist(chain: SerialChain, base: BaseBody, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """ξ = (v, ω) (N, 6) of the free base, base axes, that keeps the whole system's momentum zero."""
    total, first, inertia = mass_properties(chain, base, q)
    p_arm, l_arm = momentum(chain, q, qd)
    s = skew(first)
    h = np.zeros((q.shape[0], 6, 6))
    h[:, :3, :3] = total * np.eye(3)
    h[:, :3, 3:] = -s
    h[:, 3:, :3] = s
    h[:, 3:, 3:] = inertia
    return np.linalg.solve(h, -np.hstack([p_arm, l_arm])[:, :, None])[:, :, 0]


def _midpoints(t, q, qd, qdd):
    """(q, q̇) at the interval midpoints: cubic Hermite of (q, q̇) and its derivative (q̈ for q̇'s slope)."""
    h = np.diff(t)[:, None]
    q0, q1, v0, v1 = q[:-1], q[1:], qd[:-1], qd[1:]
    qm = (q0 + q1) / 2 + h * (v0 - v1) / 8
    a0, a1 = qdd[:-1], qdd[1:]
    vm = (v0 + v1) / 2 + h * (a0 - a1) / 8
    return qm, vm


def _rk4_pose(t: np.ndarray, xi: np.ndarray, xi_mid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(positions (N, 3), rotations (N, 3, 3)) of ṙ = R v, Ṙ = R [ω]× from r = 0, R = E."""
    n = t.size
    positions, rotations = np.zeros((n, 3)), np.empty((n, 3, 3))
    rotations[0] = np.eye(3)
    v, w = xi[:, :3], skew(xi[:, 3:])
    vm, wm = xi_mid[:, :3], skew(xi_mid[:, 3:])
    r, rot = np.zeros(3), np.eye(3)
    for k in range(n - 1):
        h = t[k + 1] - t[k]
        k1 = rot @ w[k]
        m1 = rot @ v[k]
        r2 = rot + h / 2 * k1
        k2 = r2 @ wm[k]
        m2 = r2 @ vm[k]
        r3 = rot + h / 2 * k2
        k3 = r3 @ wm[k]
        m3 = r3 @ vm[k]
        r4 = rot + h * k3
        k4 = r4 @ w[k + 1]
        m4 = r4 @ v[k + 1]
        rot = rot + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        r = r + h / 6 * (m1 + 2 * m2 + 2 * m3 + m4)
        u, _, vt = np.linalg.svd(rot)  # back onto SO(3): RK4 keeps it to O(h⁵) only
        rot = u @ vt
        positions[k + 1], rotations[k + 1] = r, rot
    return positions, rotations


def _segment_distance(points: np.ndarray, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """Distance of each point (N, 3) from the segment start–goal [m]."""
    d = goal - start
    length = float(d @ d)
    s = np.clip((points - start) @ d / length, 0.0, 1.0) if length > 0.0 else np.zeros(points.shape[0])
    return np.linalg.norm(points - (start + s[:, None] * d), axis=1)


def free_floating_motion(chain: SerialChain, base: BaseBody, t: np.ndarray, q: np.ndarray, qd: np.ndarray,
                         qdd: np.ndarray, tool_base: np.ndarray, start: np.ndarray, goal: np.ndarray
                         ) -> FreeFloatingMotion:
    """The free base's motion for joint motion (t, q, q̇, q̈) and the tool point's path in inertial space.

    ``tool_base`` (N, 3): the tool point in the base frame at each sample (FK of q); ``start``, ``goal``:
    the planned line's ends [m], base frame at t = 0 (= inertial).
    """
    xi = base_twist(chain, base, q, qd)
    qm, vm = _midpoints(t, q, qd, qdd)
    xi_mid = base_twist(chain, base, qm, vm)
    positions, rotations = _rk4_pose(t, xi, xi_mid)
    tool = positions + matvec(rotations, tool_base)
    return FreeFloatingMotion(t, positions, rotations, xi[:, :3], xi[:, 3:], tool,
                              _segment_distance(tool, np.asarray(start, float), np.asarray(goal, float)),
                              np.asarray(goal, dtype=float))




def predict(plan, base: BaseBody) -> FreeFloatingMotion:
    """:func:`free_floating_motion` of a :class:`~base_reaction_planner.core.plan.Plan`: its samples, its tool
    point (FK of q) and its straight line. Momentum is conserved only without gravity: :class:`InvalidRequest`
    for a chain with gravity."""
    problem = plan.problem
    if np.any(problem.chain.gravity != 0.0):
        raise InvalidRequest("a free-floating base conserves momentum only without gravity; robot.gravity is "
                             f"{problem.chain.gravity.tolist()} m/s^2")
    return free_floating_motion(problem.chain, base, plan.time, plan.positions, plan.velocities, plan.accelerations,
                                plan.ee_position, problem.start_point, problem.goal)
