"""The ``pinv`` baseline: least-norm joint velocities q̇ = J⁺ v (Moore–Penrose) along the path.

q_r is integrated by RK4 on the output grid, q_n from exact IK, and q̇ = J⁺v
exactly at every sample: the textbook redundancy resolution, blind to the base.
"""

from __future__ import annotations

import time

import numpy as np

from base_reaction_planner.core.cost import Objective
from base_reaction_planner.core.errors import SingularPath
from base_reaction_planner.core.methods import compiled_pinv
from base_reaction_planner.core.model.kinematics import chain_frames
from base_reaction_planner.core.plan import JointMotion, Plan, assemble
from base_reaction_planner.core.problem import PlanningProblem

PINV_SUBSTEPS = 2
"""RK4 steps per output interval for the ``pinv`` redundant-joint integration."""


def pinv_rates(problem: PlanningProblem, q: np.ndarray, v: np.ndarray, vdot: np.ndarray | None = None):
    """(q̇, q̈) of q̇ = J⁺ v for batches q (N, m), v (N, n) (n: the task's rows); q̈ = d/dt(J⁺v) when vdot is given."""
    chain = problem.chain
    task = problem.task_space()
    jac = task.jacobian(chain, chain_frames(chain, q))
    jt = np.swapaxes(jac, 1, 2)
    gram = jac @ jt
    y = np.linalg.solve(gram, v[:, :, None])
    qd = (jt @ y)[:, :, 0]
    if vdot is None:
        return qd, None

    jd = task.jacobian_dot(chain, q, qd).reshape(jac.shape)
    gram_dot = jd @ jt + jac @ np.swapaxes(jd, 1, 2)
    ydot = np.linalg.solve(gram, vdot[:, :, None] - gram_dot @ y)
    qdd = (np.swapaxes(jd, 1, 2) @ y + jt @ ydot)[:, :, 0]
    return qd, qdd


def plan_pinv(problem: PlanningProblem, objective: Objective) -> Plan:
    """Least-norm joint velocities q̇ = J⁺ v along the path.

    The whole joint vector is integrated by RK4 (``PINV_SUBSTEPS`` per output
    interval); at each sample q_n is then put back on the path by exact IK,
    and q̇, q̈ are J⁺v and d(J⁺v)/dt at that q. The integration runs compiled for the position task
    (:mod:`.compiled_pinv`), an interval the kernel cannot finish in NumPy (:func:`_interval`).
    """
    started = time.perf_counter()
    path, resolver = problem.path(), problem.resolver()
    red = list(resolver.split.redundant)
    t = problem.sample_times()
    r, v, a = path.evaluate(t)
    q = np.empty((t.size, problem.chain.dof))
    q[0] = problem.start_positions

    substeps = np.arange(PINV_SUBSTEPS * 2 + 1) / (PINV_SUBSTEPS * 2)  # RK4 stage times, in units of an interval
    stage_v = path.evaluate((t[:-1, None] + np.diff(t)[:, None] * substeps[None, :]).ravel())[1]
    stage_v = stage_v.reshape(t.size - 1, substeps.size, v.shape[1])

    compiled = compiled_pinv.enabled(resolver.dim)
    k = 0
    while k < t.size - 1:
        if compiled:
            k = compiled_pinv.integrate(problem.chain, resolver, t, r, stage_v, q, k, PINV_SUBSTEPS)
            if k == t.size - 1:
                break
        _interval(problem, resolver, t, r, stage_v, q, k)
        k += 1
    qd_full, qdd_full = pinv_rates(problem, q, v, a)
    qd, qdd, frames, dynamics = resolver.motion(q, v, a, qd_full[:, red], qdd_full[:, red])
    return assemble(problem, "pinv", objective, JointMotion(t, q, qd, qdd), started, frames=frames,
                    dynamics=dynamics, targets=r)


def _interval(problem: PlanningProblem, resolver, t: np.ndarray, r: np.ndarray, stage_v: np.ndarray, q: np.ndarray,
              k: int) -> None:
    """q[k + 1] from q[k]: ``PINV_SUBSTEPS`` RK4 steps of q̇ = J⁺v, then exact IK onto r(t_{k+1}) (NumPy)."""
    red = list(resolver.split.redundant)
    non = list(resolver.split.nonredundant)

    def rate(state: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        return pinv_rates(problem, state[None], velocity[None])[0][0]

    h = (t[k + 1] - t[k]) / PINV_SUBSTEPS
    state = q[k].copy()
    try:
        for j in range(PINV_SUBSTEPS):
            v0, vm, v1 = stage_v[k, 2 * j], stage_v[k, 2 * j + 1], stage_v[k, 2 * j + 2]
            k1 = rate(state, v0)
            k2 = rate(state + h / 2 * k1, vm)
            k3 = rate(state + h / 2 * k2, vm)
            k4 = rate(state + h * k3, v1)
            state = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    except np.linalg.LinAlgError:
        raise SingularPath(f"J loses rank along the path between t = {t[k]:.4g} s and {t[k + 1]:.4g} s "
                           f"near q = {np.array2string(state, precision=5)}: J⁺ is undefined") from None
    q[k + 1] = resolver.solve_positions(t[k + 1 : k + 2], r[k + 1], state[red], state[non])[0]
