"""Redundancy resolution: split q into q_n and q_r, solve q_n along r(t) (§6.1).

Eqs. (18)–(20) in their corrected form (docs/equations.md):

* (18) Δq_n = J_n⁻¹ (Δr − J_r Δq_r), iterated on the residual r(t) − g(q)
  until it is below ``tolerance`` (the exact IK that keeps E on the line);
* (19) q̇_n = J_n⁻¹ (v − J_r q̇_r);
* (20) q̈_n = J_n⁻¹ (v̇ − J̇ q̇ − J_r q̈_r), with J̇ q̇ = J̇_n q̇_n + J̇_r q̇_r.

For n task rows (:mod:`.task`: the tool point, n = 3, or its pose, n = 6;
then r is the pose, v the twist [linear; angular] and Δr the pose error) J_n
is n × n and there are m − n redundant joints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.errors import (
    GoalUnreachable,
    InvalidRequest,
    PlanningError,
    SingularPath,
)
from base_reaction_planner.core.model import compiled, compiled_resolver
from base_reaction_planner.core.model.chain import SerialChain
from base_reaction_planner.core.model.kinematics import (
    ChainFrames,
    ChainMotion,
    chain_frames,
    chain_motion,
    chain_rates,
)
from base_reaction_planner.core.model.newton_euler import Dynamics, inverse_dynamics_of_motion
from base_reaction_planner.core.task import POSITION, TaskSpace

TASK_DIM = 3
"""n of the report's task, the end-effector position."""

TASK_WORDS = {3: "3-D position task", 6: "6-D pose task"}


def matvec_batch(mats: np.ndarray, vecs: np.ndarray) -> np.ndarray:
    """(N, a, b) @ (N, b) → (N, a)."""
    return (mats @ vecs[:, :, None])[:, :, 0]


@dataclass(frozen=True)
class JointSplit:
    """Indices of the redundant joints q_r and the non-redundant joints q_n."""

    redundant: tuple[int, ...]
    nonredundant: tuple[int, ...]

    @classmethod
    def from_names(cls, chain: SerialChain, redundant_names, task_dim: int = TASK_DIM) -> "JointSplit":
        """Split by joint names; needs exactly m − n redundant joints (n = ``task_dim``).

        The position task needs at least one; a pose task may have none (the motion is then unique).
        """
        names = chain.joint_names
        redundant_names = list(redundant_names)
        unknown = [n for n in redundant_names if n not in names]
        if unknown:
            raise InvalidRequest(f"unknown redundant joint(s) {unknown}; the chain's joints are {names}")
        if len(set(redundant_names)) != len(redundant_names):
            raise InvalidRequest(f"redundant joints listed twice: {redundant_names}")
        want = chain.dof - task_dim
        words = TASK_WORDS.get(task_dim, f"{task_dim}-D task")
        if want < (1 if task_dim == TASK_DIM else 0):
            raise InvalidRequest(f"a chain of {chain.dof} joints has no redundancy for a {words}")
        if len(redundant_names) != want:
            raise InvalidRequest(
                f"a {chain.dof}-joint chain needs {want} redundant joint(s) for a {words}, got {redundant_names}"
            )
        red = tuple(sorted(names.index(n) for n in redundant_names))
        non = tuple(i for i in range(chain.dof) if i not in red)
        return cls(red, non)


TRACK_COARSE_POINTS = 8
""":meth:`Resolver.track` continues sequentially over about this many samples, then solves all at once."""


@dataclass(frozen=True)
class Resolver:
    """Completes joint motion from the redundant joints' motion along a path.

    ``task`` (default: the tool point) fixes n and the layout of targets, v and v̇ (:mod:`.task`).
    """

    chain: SerialChain
    split: JointSplit
    tolerance: float = 1e-10  # |r − g(q)| target [m]; for a pose also the orientation error [rad]
    max_condition: float = 1e8  # bound on cond(J_n)
    max_iterations: int = 30
    task: TaskSpace | None = None

    def __post_init__(self) -> None:
        if self.task is None:
            object.__setattr__(self, "task", TaskSpace.of(POSITION, self.chain))
        # index arrays for the compiled kernels (not fields: they follow from split)
        object.__setattr__(self, "_red", np.array(self.split.redundant, dtype=np.int64))
        object.__setattr__(self, "_non", np.array(self.split.nonredundant, dtype=np.int64))

    @property
    def dim(self) -> int:
        """n, the task's rows."""
        return self.task.dim

    def jacobian(self, frames: ChainFrames) -> np.ndarray:
        """The task's J (N, n, m) at the frames."""
        return self.task.jacobian(self.chain, frames)

    def _check_condition(self, jn: np.ndarray, t: np.ndarray, q: np.ndarray) -> None:
        finite = np.all(np.isfinite(jn), axis=(1, 2))
        cond = np.full(jn.shape[0], np.inf)
        if np.any(finite):
            cond[finite] = np.linalg.cond(jn[finite])
        bad = ~(cond <= self.max_condition)
        if np.any(bad):
            k = int(np.argmax(bad))
            raise SingularPath(
                f"J_n ({self.dim}x{self.dim}, {TASK_WORDS[self.dim]}) is singular along the path at t = {t[k]:.4g} s "
                f"(condition number {cond[k]:.3g} > "
                f"{self.max_condition:.3g}) at q = {np.array2string(q[k], precision=5)}"
            )

    def _check_bound(self, bound: np.ndarray, jac: np.ndarray, t: np.ndarray, q: np.ndarray) -> None:
        """:meth:`_check_condition` of the samples whose bound on cond(J_n) (the compiled kernels') exceeds
        ``max_condition``: only there can the exact condition number exceed it."""
        rows = ~(bound <= self.max_condition)
        if np.any(rows):
            self._check_condition(jac[rows][:, :, self._non], t[rows], q[rows])

    def _start(self, targets: np.ndarray, qr, qn_guess) -> np.ndarray:
        red, non = list(self.split.redundant), list(self.split.nonredundant)
        q = np.empty((targets.shape[0], self.chain.dof))
        q[:, red] = np.asarray(qr, dtype=float).reshape(targets.shape[0], len(red))
        q[:, non] = np.asarray(qn_guess, dtype=float).reshape(-1, len(non))
        return q

    def solve(self, t, targets, qr, qn_guess) -> tuple[np.ndarray, ChainFrames, np.ndarray]:
        """(q, its frames, J at q): batch Newton on eq. (18), then the singularity check at the solution.

        The position task runs compiled (:func:`.compiled_resolver.solve`) when Numba is on; where the kernel
        fails, the NumPy iteration below decides (and raises the error).
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        targets = self.task.targets(targets)
        q = self._start(targets, qr, qn_guess)
        if compiled_resolver.enabled(self.dim, q):
            found = compiled_resolver.solve(self.chain, q, targets, self._non, self.tolerance, self.max_iterations)
            if found is not None:
                q_solved, frames, jac, bound = found
                self._check_bound(bound, jac, t, q_solved)
                return q_solved, frames, jac
        return self._solve_numpy(t, targets, q)

    def _solve_numpy(self, t: np.ndarray, targets: np.ndarray, q: np.ndarray
                     ) -> tuple[np.ndarray, ChainFrames, np.ndarray]:
        non = list(self.split.nonredundant)
        for _ in range(self.max_iterations + 1):
            frames = chain_frames(self.chain, q)
            residual = self.task.error(targets, frames)
            err = self.task.error_norm(residual)
            jac = self.jacobian(frames)
            if np.all(err <= self.tolerance):
                self._check_condition(jac[:, :, non], t, q)
                return q, frames, jac
            if not np.all(np.isfinite(err)):
                break  # diverged
            try:
                step = np.linalg.solve(jac[:, :, non], residual[:, :, None])[:, :, 0]
            except np.linalg.LinAlgError:
                self._check_condition(jac[:, :, non], t, q)
                raise
            if not np.all(np.isfinite(step)):
                break  # diverged: no finite Newton step
            q[:, non] += step
        self._check_condition(jac[:, :, non], t, q)
        k = int(np.argmax(err))
        raise GoalUnreachable(
            f"no joint configuration puts {self.task.describe(targets[k])} "
            f"(t = {t[k]:.4g} s): inverse kinematics left {err[k]:.3g} {'m' if self.dim == 3 else 'm or rad'} after "
            f"{self.max_iterations} iterations; the goal is out of reach or the straight line runs (too close to) "
            "outside the workspace"
        )

    def solve_positions(self, t, targets, qr, qn_guess) -> np.ndarray:
        """q (N, m) with g(q) = targets, q_r given, by Newton on eq. (18) from ``qn_guess``.

        All N samples are iterated together (batch Newton). Raises
        :class:`SingularPath` where cond(J_n) exceeds ``max_condition`` and
        :class:`GoalUnreachable` where Newton does not converge.
        """
        return self.solve(t, targets, qr, qn_guess)[0]

    def complete(self, t, r, v, vdot, qr, qdr, qddr, qn_guess) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q̈) on the path from the redundant joints' motion: IK, eq. (19), eq. (20)."""
        return self.complete_motion(t, r, v, vdot, qr, qdr, qddr, qn_guess)[:3]

    def complete_motion(self, t, r, v, vdot, qr, qdr, qddr, qn_guess
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray, ChainFrames, Dynamics]:
        """(q, q̇, q̈, the frames at q, Newton–Euler's base wrench and efforts): :meth:`complete` and the
        dynamics of the result, in one compiled pass for the position task when Numba is on."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        targets = self.task.targets(r)
        n = targets.shape[0]
        red = self._red
        qdr = np.asarray(qdr).reshape(n, red.size)
        qddr = np.asarray(qddr).reshape(n, red.size)
        q = self._start(targets, qr, qn_guess)
        if compiled_resolver.enabled(self.dim, q, qdr, qddr):
            v = np.asarray(v, dtype=float).reshape(n, 3)
            vdot = np.asarray(vdot, dtype=float).reshape(n, 3)
            found = compiled_resolver.complete(self.chain, q, targets, v, vdot, qdr, qddr, red, self._non,
                                               self.tolerance, self.max_iterations)
            if found is not None:
                out, frames, jac, bound = found
                q_solved = out[:, 6:6 + self.chain.dof]
                self._check_bound(bound, jac, t, q_solved)
                return (*_split_outputs(out, self.chain.dof)[:3], frames, _dynamics(out, self.chain.dof))
        q, frames, jac = self.solve(t, targets, q[:, red], q[:, self._non])
        qd, qdd, motion = self.rates(frames, jac, v, vdot, qdr, qddr)
        return q, qd, qdd, frames, inverse_dynamics_of_motion(self.chain, motion)

    def motion(self, q, v, vdot, qdr, qddr) -> tuple[np.ndarray, np.ndarray, ChainFrames, Dynamics]:
        """(q̇, q̈, frames, dynamics) at given positions q (N, m) on the path: eqs. (19)–(20), then
        Newton–Euler; compiled for the position task when Numba is on."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        n = q.shape[0]
        qdr = np.asarray(qdr).reshape(n, self._red.size)
        qddr = np.asarray(qddr).reshape(n, self._red.size)
        if compiled_resolver.enabled(self.dim, q, qdr, qddr):
            frames, jac = compiled_resolver.frames_and_jacobian(self.chain, q)
            out = compiled.path_outputs(self.chain, frames, jac, np.arange(n), q, np.reshape(v, (n, 3)),
                                        np.reshape(vdot, (n, 3)), qdr, qddr, self._red, self._non)
            return (*_split_outputs(out, self.chain.dof)[1:3], frames, _dynamics(out, self.chain.dof))
        frames = chain_frames(self.chain, q)
        qd, qdd, motion = self.rates(frames, self.jacobian(frames), v, vdot, qdr, qddr)
        return qd, qdd, frames, inverse_dynamics_of_motion(self.chain, motion)

    def track(self, t, targets, qr, q_start) -> np.ndarray:
        """q along a sampled path from ``q_start``, on q_start's IK branch (continuation).

        Sequential continuation (:meth:`track_sequential`) over about
        :data:`TRACK_COARSE_POINTS` of the samples, then one batch Newton
        solve of all samples from the interpolated coarse solution. If that
        leaves the branch (a step between samples larger than the joint
        speeds of eq. (19) allow) or fails, every sample is continued in turn.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        targets = self.task.targets(targets)
        qr = np.asarray(qr, dtype=float).reshape(targets.shape[0], len(self.split.redundant))
        n = t.size
        stride = max(1, n // TRACK_COARSE_POINTS)
        if stride == 1:
            return self.track_sequential(t, targets, qr, q_start)
        coarse = np.unique(np.append(np.arange(0, n, stride), n - 1))
        q_coarse = self.track_sequential(t[coarse], targets[coarse], qr[coarse], q_start)
        non = list(self.split.nonredundant)
        guess = np.column_stack([np.interp(t, t[coarse], q_coarse[:, j]) for j in non])
        try:
            q, _, jac = self.solve(t, targets, qr, guess)
        except PlanningError:
            return self.track_sequential(t, targets, qr, q_start)
        if not self._continuous(q, jac, targets):
            return self.track_sequential(t, targets, qr, q_start)
        return q

    def _continuous(self, q: np.ndarray, jac: np.ndarray, targets: np.ndarray) -> bool:
        """No jump between samples: each step of q_n within 3× what the rates of eq. (19) at its ends explain."""
        red, non = list(self.split.redundant), list(self.split.nonredundant)
        dr = self.task.difference(targets)
        dqr = np.diff(q[:, red], axis=0)
        steps = []
        for k in (slice(None, -1), slice(1, None)):  # the first-order step from either end
            rhs = dr - matvec_batch(jac[k][:, :, red], dqr)
            steps.append(np.linalg.solve(jac[k][:, :, non], rhs[:, :, None])[:, :, 0])
        bound = 3.0 * np.maximum(np.abs(steps[0]), np.abs(steps[1])) + 100.0 * self.tolerance + 1e-9
        return bool(np.all(np.abs(np.diff(q[:, non], axis=0)) <= bound))

    def track_sequential(self, t, targets, qr, q_start) -> np.ndarray:
        """q sample by sample from ``q_start``: each sample's Newton starts from the previous solution
        plus the first-order step of eq. (22), which keeps the IK branch of q_start."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        targets = self.task.targets(targets)
        qr = np.asarray(qr, dtype=float).reshape(targets.shape[0], len(self.split.redundant))
        red, non = list(self.split.redundant), list(self.split.nonredundant)
        out = np.empty((targets.shape[0], self.chain.dof))
        prev = np.asarray(q_start, dtype=float).copy()
        if compiled_resolver.enabled(self.dim, prev):
            frames, jacs = compiled_resolver.frames_and_jacobian(self.chain, prev[None])
        else:
            frames = chain_frames(self.chain, prev)
            jacs = self.jacobian(frames)
        jac = jacs[0]
        for k in range(targets.shape[0]):
            jn = jac[:, non]
            dqr = qr[k] - prev[red]
            dr = self.task.error(targets[k], frames)[0]
            try:
                guess = prev[non] + np.linalg.solve(jn, dr - jac[:, red] @ dqr)
            except np.linalg.LinAlgError:
                self._check_condition(jn[None], t[k : k + 1], prev[None])
                raise
            q, frames, jacs = self.solve(t[k : k + 1], targets[k], qr[k], guess)
            prev, jac = q[0], jacs[0]
            out[k] = prev
        return out

    def _velocities(self, jac: np.ndarray, v, qdr) -> np.ndarray:
        red, non = list(self.split.redundant), list(self.split.nonredundant)
        qdr = np.asarray(qdr).reshape(jac.shape[0], len(red))
        qd = np.empty((jac.shape[0], self.chain.dof), dtype=np.result_type(jac, qdr))
        qd[:, red] = qdr
        rhs = np.asarray(v, dtype=float).reshape(-1, self.dim) - matvec_batch(jac[:, :, red], qdr)
        qd[:, non] = np.linalg.solve(jac[:, :, non], rhs[:, :, None])[:, :, 0]
        return qd

    def rates(self, frames: ChainFrames, jac: np.ndarray, v, vdot, qdr, qddr
              ) -> tuple[np.ndarray, np.ndarray, ChainMotion]:
        """(q̇, q̈, the chain's motion) at given frames and J: eq. (19), then eq. (20) with J̇ q̇ from the recursion."""
        red, non = list(self.split.redundant), list(self.split.nonredundant)
        qd = self._velocities(jac, v, qdr)
        bias = self.task.bias(chain_rates(self.chain, frames, qd))  # J̇ q̇
        qddr = np.asarray(qddr).reshape(jac.shape[0], len(red))
        qdd = np.empty(qd.shape, dtype=np.result_type(qd, qddr))
        qdd[:, red] = qddr
        rhs = np.asarray(vdot, dtype=float).reshape(-1, self.dim) - bias - matvec_batch(jac[:, :, red], qddr)
        qdd[:, non] = np.linalg.solve(jac[:, :, non], rhs[:, :, None])[:, :, 0]
        return qd, qdd, chain_rates(self.chain, frames, qd, qdd)

    def velocities(self, q, v, qdr) -> np.ndarray:
        """q̇ (N, m) from eq. (19): q̇_n = J_n⁻¹ (v − J_r q̇_r)."""
        q = np.atleast_2d(q)
        return self._velocities(self.jacobian(chain_frames(self.chain, q)), v, qdr)

    def accelerations(self, q, qd, vdot, qddr) -> np.ndarray:
        """q̈ (N, m) from eq. (20) (corrected): q̈_n = J_n⁻¹ (v̇ − J̇ q̇ − J_r q̈_r)."""
        red, non = list(self.split.redundant), list(self.split.nonredundant)
        q, qd = np.atleast_2d(q), np.atleast_2d(qd)
        mo = chain_motion(self.chain, q, qd)
        jac = self.jacobian(mo)
        qddr = np.asarray(qddr).reshape(q.shape[0], len(red))
        qdd = np.empty(np.broadcast_shapes(q.shape, qd.shape), dtype=np.result_type(q, qd, qddr))
        qdd[:, red] = qddr
        rhs = (
            np.asarray(vdot, dtype=float).reshape(-1, self.dim)
            - self.task.bias(mo)
            - matvec_batch(jac[:, :, red], qddr)
        )
        qdd[:, non] = np.linalg.solve(jac[:, :, non], rhs[:, :, None])[:, :, 0]
        return qdd


def _split_outputs(out: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, q̇, q̈) from the compiled kernels' rows [F₀, N₀, q, q̇, q̈, τ]."""
    return out[:, 6:6 + m], out[:, 6 + m:6 + 2 * m], out[:, 6 + 2 * m:6 + 3 * m]


def _dynamics(out: np.ndarray, m: int) -> Dynamics:
    """Newton–Euler's results from the compiled kernels' rows [F₀, N₀, q, q̇, q̈, τ]."""
    return Dynamics(base_force=out[:, :3], base_moment=out[:, 3:6], joint_efforts=out[:, 6 + 3 * m:])
