"""``pinv``'s integration compiled (Numba): RK4 of q̇ = J⁺v and the IK back onto the path at each sample.

The integration is sequential (each output interval starts where the last ended), so it cannot be batched;
in NumPy it is 8 single-state J⁺v evaluations and one single-sample Newton solve per interval, all call
overhead. :func:`integrate` runs the same loop compiled, for the position task, and stops at the first
interval it cannot finish as the NumPy loop would (J Jᵀ singular, Newton failing, or cond(J_n) possibly
above ``max_condition``): :func:`..pinv.plan_pinv` then runs that interval in NumPy, which raises the
planner's error (or, where the kernel's test was only conservative, continues) and hands back to the kernel.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from base_reaction_planner.core.model import compiled as base
from base_reaction_planner.core.model import compiled_resolver as resolver_kernels


def _rate(state, v, kin, frames, jac, work, gram, y, out) -> bool:
    """out = J⁺v = Jᵀ (J Jᵀ)⁻¹ v at the configuration state[0] (m,); False if J Jᵀ is singular."""
    b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local = kin
    rot, org, axes, points, tool = frames
    base._frames_row(0, state, b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local,
                     rot, org, axes, points, tool, work[0])
    resolver_kernels._jacobian_row(0, axes, points, org, tool, rev, jac)
    m = state.shape[1]
    for a in range(3):
        for b in range(3):
            total = 0.0
            for i in range(m):
                total += jac[0, a, i] * jac[0, b, i]
            gram[a, b] = total
    if not resolver_kernels._solve3(gram, v, y):
        return False
    for i in range(m):
        out[i] = jac[0, 0, i] * y[0] + jac[0, 1, i] * y[1] + jac[0, 2, i] * y[2]
    return True


def _integrate_kernel(t, r, stage_v, q, first, non, kin, substeps, tolerance, max_iterations, max_condition) -> int:
    """Fill q[k + 1] for k = first, first + 1, … (RK4, ``substeps`` steps per interval, then Newton on eq. (18)
    to the sample's target r[k + 1]); returns the interval it stopped at (N − 1: all done)."""
    n, m = q.shape
    dtype = q.dtype
    state = np.empty((1, m), dtype)
    trial = np.empty((1, m), dtype)
    k1, k2, k3, k4 = np.empty(m, dtype), np.empty(m, dtype), np.empty(m, dtype), np.empty(m, dtype)
    target = np.empty((1, 3), dtype)
    frames = (np.empty((1, m + 1, 3, 3), dtype), np.empty((1, m + 1, 3), dtype), np.empty((1, m, 3), dtype),
              np.empty((1, m, 3), dtype), np.empty((1, 3), dtype))
    jac = np.empty((1, 3, m), dtype)
    work = resolver_kernels._work(dtype)
    gram = np.empty((3, 3), dtype)
    y = np.empty(3, dtype)
    for k in range(first, n - 1):
        h = (t[k + 1] - t[k]) / substeps
        for i in range(m):
            state[0, i] = q[k, i]
        for j in range(substeps):
            v0, vm, v1 = stage_v[k, 2 * j], stage_v[k, 2 * j + 1], stage_v[k, 2 * j + 2]
            if not _rate(state, v0, kin, frames, jac, work, gram, y, k1):
                return k
            for i in range(m):
                trial[0, i] = state[0, i] + h / 2 * k1[i]
            if not _rate(trial, vm, kin, frames, jac, work, gram, y, k2):
                return k
            for i in range(m):
                trial[0, i] = state[0, i] + h / 2 * k2[i]
            if not _rate(trial, vm, kin, frames, jac, work, gram, y, k3):
                return k
            for i in range(m):
                trial[0, i] = state[0, i] + h * k3[i]
            if not _rate(trial, v1, kin, frames, jac, work, gram, y, k4):
                return k
            for i in range(m):
                state[0, i] = state[0, i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i])
        for d in range(3):
            target[0, d] = r[k + 1, d]
        if resolver_kernels._newton_row(0, state, target, non, kin, tolerance, max_iterations, frames, jac,
                                        work) < 0:
            return k
        resolver_kernels._jacobian_row(0, frames[2], frames[3], frames[1], frames[4], kin[5], jac)
        if not resolver_kernels._condition_bound(0, jac, non, work[1]) <= max_condition:
            return k
        for i in range(m):
            q[k + 1, i] = state[0, i]
    return n - 1


@cache
def _compiled():
    import numba  # noqa: PLC0415 - optional, and heavy: only when the kernel is used

    resolver_kernels._compiled()
    global _rate
    _rate = numba.njit(cache=True)(_rate)
    return numba.njit(cache=True)(_integrate_kernel)


def enabled(dim: int) -> bool:
    """Whether the compiled integration serves this problem: Numba on, the position task (n = 3)."""
    return resolver_kernels.enabled(dim)


def integrate(chain, resolver, t: np.ndarray, r: np.ndarray, stage_v: np.ndarray, q: np.ndarray, first: int,
              substeps: int) -> int:
    """Fill q (N, m) from row ``first`` on (row ``first`` set) as :func:`..pinv.plan_pinv`'s loop does;
    ``stage_v`` (N − 1, 2 substeps + 1, 3) the path's velocity at the RK4 stages. Returns the interval the
    kernel stopped at (N − 1: all done); the rows after it are not set."""
    return int(_compiled()(np.ascontiguousarray(t, dtype=float), np.ascontiguousarray(r, dtype=float),
                           np.ascontiguousarray(stage_v, dtype=float), q, int(first), resolver._non,
                           base.kinematics_data(chain), int(substeps), float(resolver.tolerance),
                           int(resolver.max_iterations), float(resolver.max_condition)))
