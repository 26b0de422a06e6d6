"""Compiled inverse kinematics and joint rates of the position task (Numba); :class:`..redundancy.Resolver` is
their NumPy reference.

:func:`solve` is :meth:`Resolver.solve` for the tool point (n = 3): Newton on eq. (18), every sample of a
batch stepped until all of them are within the tolerance, as the NumPy batch does (a sample that converged
early takes the same extra steps), then J at the solution and a bound on cond(J_n). :func:`complete` adds
eqs. (19)–(20) and Newton–Euler at the solution (:func:`.compiled.path_outputs`' recursions), which is
:meth:`Resolver.complete` followed by :func:`.newton_euler.inverse_dynamics`.

Per sample the work is a few 3-vectors per joint, so in NumPy it is all call overhead; here one compiled
loop does it. A kernel never raises: it says whether it succeeded, and where it did not (a singular or
non-converging Newton step, anything not finite) the caller runs the NumPy path, which then raises the
planner's error with its message (or succeeds where the kernel's test was only conservative). The per-row
functions (:func:`_newton_row`, :func:`_outputs_row`) are the building blocks of the other compiled
methods (:mod:`..methods.compiled_pinv`, :mod:`..methods.stepwise.compiled_search`).
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.model import compiled as base
from base_reaction_planner.core.model.kinematics import ChainFrames


def _solve3(a, b, x) -> bool:
    """x = A⁻¹ b for A (3, 3) (overwritten) by Gaussian elimination with partial pivoting, as LAPACK's gesv;
    False when a pivot is exactly zero (A singular: gesv's error)."""
    r0, r1, r2 = b[0], b[1], b[2]
    # column 0
    p = 0
    if abs(a[1, 0]) > abs(a[p, 0]):
        p = 1
    if abs(a[2, 0]) > abs(a[p, 0]):
        p = 2
    if a[p, 0] == 0.0:
        return False
    if p != 0:
        for j in range(3):
            a[0, j], a[p, j] = a[p, j], a[0, j]
        if p == 1:
            r0, r1 = r1, r0
        else:
            r0, r2 = r2, r0
    l1 = a[1, 0] / a[0, 0]
    l2 = a[2, 0] / a[0, 0]
    a[1, 1] -= l1 * a[0, 1]
    a[1, 2] -= l1 * a[0, 2]
    a[2, 1] -= l2 * a[0, 1]
    a[2, 2] -= l2 * a[0, 2]
    r1 -= l1 * r0
    r2 -= l2 * r0
    # column 1
    if abs(a[2, 1]) > abs(a[1, 1]):
        a[1, 1], a[2, 1] = a[2, 1], a[1, 1]
        a[1, 2], a[2, 2] = a[2, 2], a[1, 2]
        r1, r2 = r2, r1
    if a[1, 1] == 0.0:
        return False
    l2 = a[2, 1] / a[1, 1]
    a[2, 2] -= l2 * a[1, 2]
    r2 -= l2 * r1
    if a[2, 2] == 0.0:
        return False
    x[2] = r2 / a[2, 2]
    x[1] = (r1 - a[1, 2] * x[2]) / a[1, 1]
    x[0] = (r0 - a[0, 1] * x[1] - a[0, 2] * x[2]) / a[0, 0]
    return True


def _inverse3(a, out) -> float:
    """out = A⁻¹ (3, 3) by the adjugate; returns det A (0: out is not set)."""
    c00 = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
    c01 = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
    c02 = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
    det = a[0, 0] * c00 + a[0, 1] * c01 + a[0, 2] * c02
    if det == 0.0:
        return det
    inv = 1.0 / det
    out[0, 0] = c00 * inv
    out[1, 0] = c01 * inv
    out[2, 0] = c02 * inv
    out[0, 1] = (a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]) * inv
    out[1, 1] = (a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]) * inv
    out[2, 1] = (a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]) * inv
    out[0, 2] = (a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]) * inv
    out[1, 2] = (a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]) * inv
    out[2, 2] = (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]) * inv
    return det


def _jacobian_row(k, axes, points, org, tool, rev, jac):
    """J of row k (3, m) into jac[k]: z_i × (E − p_i) for a revolute joint, z_i for a prismatic one (eq. 10)."""
    m = axes.shape[1]
    e0, e1, e2 = org[k, m, 0] + tool[k, 0], org[k, m, 1] + tool[k, 1], org[k, m, 2] + tool[k, 2]
    for i in range(m):
        z0, z1, z2 = axes[k, i, 0], axes[k, i, 1], axes[k, i, 2]
        if rev[i]:
            l0, l1, l2 = e0 - points[k, i, 0], e1 - points[k, i, 1], e2 - points[k, i, 2]
            jac[k, 0, i] = z1 * l2 - z2 * l1
            jac[k, 1, i] = z2 * l0 - z0 * l2
            jac[k, 2, i] = z0 * l1 - z1 * l0
        else:
            jac[k, 0, i], jac[k, 1, i], jac[k, 2, i] = z0, z1, z2


def _residual(k, targets, org, tool, res) -> float:
    """res = r − g(q) of row k (the residual of eq. 18); returns its length."""
    m = org.shape[1] - 1
    total = 0.0
    for d in range(3):
        res[d] = targets[k, d] - (org[k, m, d] + tool[k, d])
        total += res[d] * res[d]
    return np.sqrt(total)


def _newton_step(k, q, non, jac, res, a, x) -> bool:
    """q_n of row k += J_n⁻¹ (r − g(q)) (eq. 18); False if J_n is singular or the step is not finite."""
    nn = non.shape[0]
    for d in range(3):
        for i in range(nn):
            a[d, i] = jac[k, d, non[i]]
    if not _solve3(a, res, x):
        return False
    for i in range(nn):
        if not np.isfinite(x[i]):
            return False
    for i in range(nn):
        q[k, non[i]] += x[i]
    return True


def _newton_row(k, q, targets, non, kin, tol, max_iterations, frames, jac, work) -> int:
    """Newton on eq. (18) for row k of q (q_r held), from its current q_n: the number of steps after which
    |r − g(q)| <= tol, or −1 (diverged, singular, or not converged in ``max_iterations``). The frames of the
    last iterate are in row k of ``frames``."""
    b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local = kin
    rot, org, axes, points, tool = frames
    jr, a, res, x = work
    for it in range(max_iterations + 1):
        base._frames_row(k, q, b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local,
                         rot, org, axes, points, tool, jr)
        err = _residual(k, targets, org, tool, res)
        if err <= tol:
            return it
        if not np.isfinite(err) or it == max_iterations:
            return -1
        _jacobian_row(k, axes, points, org, tool, rev, jac)
        if not _newton_step(k, q, non, jac, res, a, x):
            return -1
    return -1


def _more_steps(k, q, targets, non, kin, count, frames, jac, work) -> bool:
    """``count`` further Newton steps of row k (frames of its current q in ``frames``), as a batch takes for a
    sample that converged before the others; False if one fails."""
    b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local = kin
    rot, org, axes, points, tool = frames
    jr, a, res, x = work
    for _ in range(count):
        _residual(k, targets, org, tool, res)
        _jacobian_row(k, axes, points, org, tool, rev, jac)
        if not _newton_step(k, q, non, jac, res, a, x):
            return False
        base._frames_row(k, q, b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local,
                         rot, org, axes, points, tool, jr)
    return True


def _condition_bound(k, jac, non, a) -> float:
    """‖J_n‖_F ‖J_n⁻¹‖_F of row k: at least cond₂(J_n) (inf when J_n is singular or not finite)."""
    nn = non.shape[0]
    total = 0.0
    for d in range(3):
        for i in range(nn):
            a[d, i] = jac[k, d, non[i]]
            total += a[d, i] * a[d, i]
    if not np.isfinite(total):
        return np.inf
    c00 = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
    c01 = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
    c02 = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
    c10 = a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]
    c11 = a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]
    c12 = a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]
    c20 = a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]
    c21 = a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]
    c22 = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    det = a[0, 0] * c00 + a[0, 1] * c01 + a[0, 2] * c02
    if det == 0.0:
        return np.inf
    adj = c00 * c00 + c01 * c01 + c02 * c02 + c10 * c10 + c11 * c11 + c12 * c12 + c20 * c20 + c21 * c21 + c22 * c22
    return np.sqrt(total) * np.sqrt(adj) / abs(det)


def _work(dtype):
    return np.zeros((3, 3), dtype), np.zeros((3, 3), dtype), np.zeros(3, dtype), np.zeros(3, dtype)


def _solve_kernel(q, targets, non, kin, tol, max_iterations, frames, jac, cond) -> bool:
    """:meth:`Resolver.solve` of every row of q (q_r set, q_n the guess), in place; J and the condition bound
    at the solution. Every row takes as many steps as the slowest (the NumPy batch's iteration)."""
    n = q.shape[0]
    work = _work(q.dtype)
    steps = np.zeros(n, np.int64)
    most = 0
    for k in range(n):
        s = _newton_row(k, q, targets, non, kin, tol, max_iterations, frames, jac, work)
        if s < 0:
            return False
        steps[k] = s
        most = max(most, s)
    rot, org, axes, points, tool = frames
    rev = kin[5]
    for k in range(n):
        if steps[k] < most:
            if not _more_steps(k, q, targets, non, kin, most - steps[k], frames, jac, work):
                return False
            if not _residual(k, targets, org, tool, work[2]) <= tol:
                return False
        _jacobian_row(k, axes, points, org, tool, rev, jac)
        cond[k] = _condition_bound(k, jac, non, work[1])
    return True


def _outputs_row(k, frames, jac, v, a, qdr, qddr, q, red, non, kin, bodies, jn_inv, jr, out) -> bool:
    """Row k of out (6 + 4m): [F₀, N₀, q, q̇ (eq. 19), q̈ (eq. 20), τ] at the frames and J of row k;
    False if J_n is singular. ``jn_inv`` (rows, 3, 3), ``jr`` (rows, 3, r) are filled for row k."""
    nr, nn = red.shape[0], non.shape[0]
    sub = np.empty((3, 3), jac.dtype)
    for d in range(3):
        for i in range(nn):
            sub[d, i] = jac[k, d, non[i]]
        for i in range(nr):
            jr[k, d, i] = jac[k, d, red[i]]
    if _inverse3(sub, jn_inv[k]) == 0.0:
        return False
    rot, org, axes, points, tool = frames
    masses, coms, inertias, gravity = bodies
    rev = kin[5]
    m = axes.shape[1]
    qd, qdd, w, wd, vel, acc, force, moment, rhs = base._recursion_work(m, out)
    base._joint_velocities(k, k, jn_inv, jr, v, qdr, red, non, qd, rhs)
    base._forward_recursion(k, axes, org, rev, qd, qdd, w, wd, vel, acc)  # q̈ = 0: J̇q̇
    base._joint_accelerations(k, k, tool, a, jn_inv, jr, qddr, red, non, w, wd, acc, qdd, rhs)
    base._forward_recursion(k, axes, org, rev, qd, qdd, w, wd, vel, acc)
    base._body_wrenches(k, rot, org, coms, masses, inertias, gravity, w, wd, acc, force, moment)
    base._base_wrench_and_efforts(k, k, axes, points, rev, force, moment, out)
    for i in range(m):
        out[k, 6 + i] = q[k, i]
        out[k, 6 + m + i] = qd[i]
        out[k, 6 + 2 * m + i] = qdd[i]
    return True


def _complete_kernel(q, targets, v, a, qdr, qddr, red, non, kin, bodies, tol, max_iterations, frames, jac, cond,
                     out) -> bool:
    """:func:`_solve_kernel`, then :func:`_outputs_row` for every row."""
    if not _solve_kernel(q, targets, non, kin, tol, max_iterations, frames, jac, cond):
        return False
    n = q.shape[0]
    jn_inv = np.zeros((n, 3, 3), q.dtype)
    jr = np.zeros((n, 3, red.shape[0]), q.dtype)
    for k in range(n):
        if not _outputs_row(k, frames, jac, v, a, qdr, qddr, q, red, non, kin, bodies, jn_inv, jr, out):
            return False
    return True


def _frames_jacobian_kernel(q, kin, frames, jac):
    """Frames and J of every row of q."""
    b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local = kin
    rot, org, axes, points, tool = frames
    jr = np.zeros((3, 3), q.dtype)
    for k in range(q.shape[0]):
        base._frames_row(k, q, b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local,
                         rot, org, axes, points, tool, jr)
        _jacobian_row(k, axes, points, org, tool, rev, jac)


_FUNCTIONS = ("_solve3", "_inverse3", "_jacobian_row", "_residual", "_newton_step", "_newton_row", "_more_steps",
              "_condition_bound", "_work", "_outputs_row", "_solve_kernel", "_complete_kernel",
              "_frames_jacobian_kernel")


@base.compile_once
def _compiled():
    """The kernels compiled by Numba (on first use); the row functions become compiled functions too, so the
    other compiled methods can call them."""
    import numba  # noqa: PLC0415 - optional, and heavy: only when a kernel is used

    base._compiled()
    names = globals()
    for name in _FUNCTIONS:
        names[name] = numba.njit(cache=True)(names[name])
    return _solve_kernel, _complete_kernel, _frames_jacobian_kernel


def enabled(dim: int, *arrays) -> bool:
    """Whether the compiled path serves this call: Numba on, the position task (n = 3), real arrays."""
    return dim == 3 and base.enabled() and not any(np.iscomplexobj(x) for x in arrays)


def _check_rows(q: np.ndarray, *per_row: np.ndarray) -> None:
    """The kernels index every input by q's rows (Numba does not check bounds): the shapes must agree."""
    for x in per_row:
        if x.ndim != 2 or x.shape[0] != q.shape[0]:
            raise ValueError(f"{q.shape[0]} configurations but {x.shape[0] if x.ndim == 2 else x.shape} targets or "
                             "rates")


def _frames_arrays(n: int, m: int) -> tuple[np.ndarray, ...]:
    return (np.empty((n, m + 1, 3, 3)), np.empty((n, m + 1, 3)), np.empty((n, m, 3)), np.empty((n, m, 3)),
            np.empty((n, 3)))


def solve(chain, q: np.ndarray, targets: np.ndarray, non: np.ndarray, tolerance: float, max_iterations: int
          ) -> tuple[np.ndarray, ChainFrames, np.ndarray, np.ndarray] | None:
    """(q, frames, J, bound on cond(J_n)) at the IK solution from q (N, m) (q_r set, q_n the guess; not
    modified), targets (N, 3); None where the kernel fails (the caller's NumPy path decides)."""
    q = np.array(q, dtype=float, order="C")
    targets = np.ascontiguousarray(targets, dtype=float)
    _check_rows(q, targets)
    n, m = q.shape
    frames = _frames_arrays(n, m)
    jac = np.empty((n, 3, m))
    cond = np.empty(n)
    ok = _compiled()[0](q, targets, non, base.kinematics_data(chain),
                        float(tolerance), int(max_iterations), frames, jac, cond)
    return (q, ChainFrames(*frames), jac, cond) if ok else None


def complete(chain, q: np.ndarray, targets: np.ndarray, v: np.ndarray, a: np.ndarray, qdr: np.ndarray,
             qddr: np.ndarray, red: np.ndarray, non: np.ndarray, tolerance: float, max_iterations: int
             ) -> tuple[np.ndarray, ChainFrames, np.ndarray, np.ndarray] | None:
    """(outputs (N, 6 + 4m) = [F₀, N₀, q, q̇, q̈, τ], frames, J, bound on cond(J_n)) at the IK solution from q
    (as :func:`solve`) for the path's v, v̇ (N, 3) and the redundant rates (N, r); None where the kernel fails."""
    q = np.array(q, dtype=float, order="C")
    targets, v, a, qdr, qddr = (np.ascontiguousarray(x, dtype=float) for x in (targets, v, a, qdr, qddr))
    _check_rows(q, targets, v, a, qdr, qddr)
    n, m = q.shape
    frames = _frames_arrays(n, m)
    jac = np.empty((n, 3, m))
    cond = np.empty(n)
    out = np.empty((n, 6 + 4 * m))
    ok = _compiled()[1](q, targets, v, a, qdr, qddr, red, non, base.kinematics_data(chain), base.body_data(chain),
                        float(tolerance), int(max_iterations), frames, jac, cond, out)
    return (out, ChainFrames(*frames), jac, cond) if ok else None


def frames_and_jacobian(chain, q: np.ndarray) -> tuple[ChainFrames, np.ndarray]:
    """(frames, J (N, 3, m)) of q (N, m), real."""
    q = np.ascontiguousarray(q, dtype=float)
    n, m = q.shape
    frames = _frames_arrays(n, m)
    jac = np.empty((n, 3, m))
    _compiled()[2](q, base.kinematics_data(chain), frames, jac)
    return ChainFrames(*frames), jac
