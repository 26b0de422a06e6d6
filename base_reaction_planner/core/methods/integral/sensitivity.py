"""The motion, base wrench and their derivatives along the path for given redundant-joint motion.

At each time t_n the redundant joints' state z_n = (q_r, q̇_r, q̈_r) fixes the
whole arm's state: q_n by exact IK on r(t_n) (eq. 18), q̇_n and q̈_n by
eqs. (19)–(20). The outputs y_n = [F₀, N₀, q, q̇, q̈, τ] (6 + 4m values; τ the
joint efforts) are therefore functions of z_n alone (3r values), and every
derivative the optimiser needs is per time:

* ∂y/∂q̇_r and ∂y/∂q̈_r are differences of unit steps, exact because y is
  quadratic in q̇_r and affine in q̈_r;
* ∂y/∂q_r is a complex step along the IK tangent [−J_n⁻¹ J_r; I] (q_n follows
  q_r on the path), exact to rounding;
* the curvature ∇²(λᵀy) for given weights λ_n: its q̇–q̇ block exact from unit
  steps, its q̈–q̈ and q̇–q̈ blocks zero, its q_r rows forward differences of
  the exact gradient at q_r + h e_j (IK re-solved there).

Frames (the position-level kinematics) are computed once per configuration
and shared by all the rate variants.
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.errors import PlanningError
from base_reaction_planner.core.model import compiled
from base_reaction_planner.core.model.kinematics import ChainFrames, chain_frames
from base_reaction_planner.core.model.newton_euler import inverse_dynamics_of_motion
from base_reaction_planner.core.problem import PlanningProblem

COMPLEX_STEP = 1e-30  # complex-step size for ∂/∂q_r [rad or m]
CURVATURE_STEP = 1e-6  # forward-difference step in q_r for the curvature's q_r rows [rad or m]
BRANCH_JUMP = 0.5  # a warm-started IK solution farther than this from the last one [rad | m] is re-tracked


def _frames(chain, q: np.ndarray) -> ChainFrames:
    """Body frames of q (real or complex): compiled when Numba is there (:mod:`...model.compiled`)."""
    return compiled.frames(chain, q) if compiled.enabled() else chain_frames(chain, q)


class PathSensitivity:
    """Evaluates y(z) and its derivatives at fixed times ``t`` along the problem's path."""

    def __init__(self, problem: PlanningProblem, t: np.ndarray, q_guess: np.ndarray | None = None):
        self.problem = problem
        self.chain = problem.chain
        self.t = np.asarray(t, dtype=float)
        self.r_path, self.v, self.a = problem.path().evaluate(self.t)
        self.resolver = problem.resolver()
        self.red = list(self.resolver.split.redundant)
        self.non = list(self.resolver.split.nonredundant)
        self.q_last = q_guess
        self.evaluations = 0  # states (q, q̇, q̈) through Newton–Euler

    @property
    def outputs_size(self) -> int:
        return 6 + 4 * self.chain.dof

    def positions(self, qr: np.ndarray) -> tuple[np.ndarray, ChainFrames, np.ndarray]:
        """(q (N, m), its frames, J) on the path with q_r given; warm-started from the last solution.

        Raises :class:`PlanningError` where IK fails or the path is singular at these q_r.
        """
        if self.q_last is not None:
            try:
                q, frames, jac = self.resolver.solve(self.t, self.r_path, qr, self.q_last[:, self.non])
                if np.max(np.abs(q[:, self.non] - self.q_last[:, self.non])) < BRANCH_JUMP:
                    self.q_last = q
                    return q, frames, jac
            except PlanningError:
                pass
        q = self.resolver.track(self.t, self.r_path, qr, self.problem.start_positions)
        self.q_last = q
        frames = _frames(self.chain, q)
        return q, frames, self.resolver.jacobian(frames)

    def _outputs(self, frames: ChainFrames, jac: np.ndarray, q, qdr, qddr) -> np.ndarray:
        """y per row, shape (rows, 6 + 4m): ``count`` = rows / B rate sets (stacked) for each of the B
        configurations of ``frames``/``jac``/``q`` (B a multiple of N, configuration b at time t[b mod N])."""
        configurations = frames.axes.shape[0]
        rows = qdr.shape[0]
        count = rows // configurations
        reps = configurations // self.t.size
        v, a = np.tile(self.v, (reps, 1)), np.tile(self.a, (reps, 1))
        self.evaluations += rows
        if compiled.enabled() and self.resolver.dim == 3:  # the kernel knows the position task only
            node = np.tile(np.arange(configurations), count)
            return compiled.path_outputs(self.chain, frames, jac, node, q, v, a, qdr, qddr, self.red, self.non)
        qd, qdd, motion = self.resolver.rates(frames.tile(count), np.tile(jac, (count, 1, 1)),
                                              np.tile(v, (count, 1)), np.tile(a, (count, 1)), qdr, qddr)
        dyn = inverse_dynamics_of_motion(self.chain, motion)
        return np.hstack([dyn.base_force, dyn.base_moment, np.tile(q, (count, 1)), qd, qdd, dyn.joint_efforts])

    def outputs(self, qr: np.ndarray, qdr: np.ndarray, qddr: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(y (N, 6 + 4m), q (N, m)) for the redundant joints' motion at the times."""
        q, frames, jac = self.positions(qr)
        return self._outputs(frames, jac, q, qdr, qddr), q

    def first_order(self, qr, qdr, qddr) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(y (N, k), ∂y/∂z (N, k, 3r) with z = (q_r, q̇_r, q̈_r), q (N, m))."""
        n, r = qr.shape
        q, frames, jac = self.positions(qr)
        tangent = -np.linalg.solve(jac[:, :, self.non], jac[:, :, self.red])  # ∂q_n/∂q_r, (N, n_non, r)
        eye = np.eye(r)
        blocks_qdr = [qdr] + [qdr + sign * eye[i] for i in range(r) for sign in (1.0, -1.0)] + [qdr] * r
        blocks_qddr = [qddr] * (1 + 2 * r) + [qddr + eye[i] for i in range(r)]
        count = len(blocks_qdr)
        y = self._outputs(frames, jac, q, np.vstack(blocks_qdr), np.vstack(blocks_qddr)).reshape(count, n, -1)
        stepped = np.tile(q.astype(complex), (r, 1)).reshape(r, n, -1)
        for i in range(r):
            stepped[i][:, self.red[i]] += 1j * COMPLEX_STEP
            stepped[i][:, self.non] += 1j * COMPLEX_STEP * tangent[:, :, i]
        stepped = stepped.reshape(r * n, -1)
        frames_c = _frames(self.chain, stepped)
        y_c = self._outputs(frames_c, self.resolver.jacobian(frames_c), stepped,
                            np.tile(qdr, (r, 1)), np.tile(qddr, (r, 1))).reshape(r, n, -1)
        base = y[0]
        dq = y_c.imag / COMPLEX_STEP
        dv = (y[1:1 + 2 * r:2] - y[2:2 + 2 * r:2]) / 2.0
        da = y[1 + 2 * r:] - base
        return base, np.moveaxis(np.concatenate([dq, dv, da]), 0, -1), q

    def curvature(self, qr, qdr, qddr, weights: np.ndarray, jacobian: np.ndarray) -> np.ndarray:
        """∇²_z (λᵀ y) per time, (N, 3r, 3r), for weights λ (N, k) and ∂y/∂z at the point (``jacobian``)."""
        n, r = qr.shape
        out = np.zeros((n, 3 * r, 3 * r))
        # q̇–q̇: y is quadratic in q̇_r, so unit steps give exact second differences
        q, frames, jac = self.positions(qr)
        eye = np.eye(r)
        pairs = [(i, j) for i in range(r) for j in range(r) if i <= j]
        blocks = [qdr] + [qdr + eye[i] for i in range(r)] + [qdr + eye[i] + eye[j] for i, j in pairs]
        count = len(blocks)
        y = self._outputs(frames, jac, q, np.vstack(blocks), np.tile(qddr, (count, 1))).reshape(count, n, -1)
        psi = np.einsum("cnk,nk->cn", y, weights)
        for (i, j), value in zip(pairs, psi[1 + r:]):
            second = value - psi[1 + i] - psi[1 + j] + psi[0]
            out[:, r + i, r + j] = out[:, r + j, r + i] = second
        # q_r rows: forward differences of the exact gradient Dyᵀλ along each q_r
        gradient = np.einsum("nki,nk->ni", jacobian, weights)
        q_saved = self.q_last
        h = CURVATURE_STEP
        rows = np.empty((n, r, 3 * r))
        for j in range(r):
            self.q_last = q
            _, stepped, _ = self.first_order(qr + h * eye[j], qdr, qddr)
            rows[:, j] = (np.einsum("nki,nk->ni", stepped, weights) - gradient) / h
        self.q_last = q_saved
        out[:, :r, r:] = rows[:, :, r:]
        out[:, r:, :r] = np.swapaxes(rows[:, :, r:], 1, 2)
        out[:, :r, :r] = 0.5 * (rows[:, :, :r] + np.swapaxes(rows[:, :, :r], 1, 2))
        return out
