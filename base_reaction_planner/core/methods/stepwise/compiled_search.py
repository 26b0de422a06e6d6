"""The per-step optimisers of the stepwise methods compiled (Numba), with B(C) at the step end compiled too.

:func:`newton` is :func:`.scheme.newton` and :func:`hooke_jeeves` is :func:`.hooke_jeeves.hooke_jeeves`
applied as :func:`.scheme.minimise_step` does, for the position task: the same iterations, comparisons and
stopping rules, the same evaluation counts (an evaluation the NumPy step would have taken from its one-batch
memory is not counted here either), and a step end evaluated as :meth:`.scheme.StepProblem.residuals`
does: the predictor of eq. (26), IK (a batch stepped as long as its slowest sample), eqs. (19)–(20) and
Newton–Euler (:mod:`..model.compiled_resolver`). Hooke–Jeeves revisits about a third of its points (an
exploratory move back to where it came from); those values come from a table instead of a new evaluation.

Where an evaluation cannot be finished (IK fails, or cond(J_n) may exceed ``max_condition``) the kernel gives
up on the step: the NumPy optimiser then plans that step (and raises the planner's error, if there is one).
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.methods.stepwise import step_limits
from base_reaction_planner.core.model import compiled as base
from base_reaction_planner.core.model import compiled_resolver as kernels

FAILED = -1
"""Status of a step the kernel gave up on."""


def _coefficients(x, fixed, fixed_rate, degree, c):
    """C (r, k+1) from the free vector x: all of C, or c₀ = ``fixed_rate`` and the rest (see StepCoefficients)."""
    r = c.shape[0]
    if fixed:
        for j in range(r):
            c[j, 0] = fixed_rate[j]
            for i in range(degree):
                c[j, 1 + i] = x[j * degree + i]
    else:
        for j in range(r):
            for i in range(degree + 1):
                c[j, i] = x[j * (degree + 1) + i]


def _evaluate(cs, rows, step, model, out) -> bool:
    """Rows 0 … rows − 1 of out (6 + 4m) = [F₀, N₀, q, q̇, q̈, τ] at t₁ for the coefficient matrices cs[k]:
    q_r = q_r(t₀) + C F, q̇_r = C f, q̈_r = C ḟ, IK from the predictor of eq. (26), eqs. (19)–(20),
    Newton–Euler. False where the NumPy path has to decide (IK failed, or cond(J_n) may be too large)."""
    q0, r1, v1, a1, big_f, f, fdot, dr, null, sqrt_w, fixed_rate = step
    red, non, kin, bodies, tol, max_iterations, max_condition = model
    m = q0.shape[0]
    nr, nn = red.shape[0], non.shape[0]
    kk = big_f.shape[0]
    q = np.empty((rows, m))
    targets = np.empty((rows, 3))
    v = np.empty((rows, 3))
    a = np.empty((rows, 3))
    qdr = np.empty((rows, nr))
    qddr = np.empty((rows, nr))
    dqr = np.empty(nr)
    for k in range(rows):
        for j in range(nr):
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            for i in range(kk):
                s0 += cs[k, j, i] * big_f[i]
                s1 += cs[k, j, i] * f[i]
                s2 += cs[k, j, i] * fdot[i]
            dqr[j] = s0
            qdr[k, j] = s1
            qddr[k, j] = s2
            q[k, red[j]] = q0[red[j]] + s0
        for i in range(nn):
            total = 0.0
            for j in range(nr):
                total += dqr[j] * null[i, j]
            q[k, non[i]] = q0[non[i]] + dr[i] + total
        for d in range(3):
            targets[k, d] = r1[d]
            v[k, d] = v1[d]
            a[k, d] = a1[d]
    frames = (np.empty((rows, m + 1, 3, 3)), np.empty((rows, m + 1, 3)), np.empty((rows, m, 3)),
              np.empty((rows, m, 3)), np.empty((rows, 3)))
    jac = np.empty((rows, 3, m))
    cond = np.empty(rows)
    if not kernels._solve_kernel(q, targets, non, kin, tol, max_iterations, frames, jac, cond):
        return False
    jn_inv = np.empty((rows, 3, 3))
    jr = np.empty((rows, 3, nr))
    for k in range(rows):
        if not cond[k] <= max_condition:
            return False
        if not kernels._outputs_row(k, frames, jac, v, a, qdr, qddr, q, red, non, kin, bodies, jn_inv, jr, out):
            return False
    return True


def _predictor(step, model) -> bool:
    """Fill dr = J_n⁻¹ (r₁ − g(q₀)) and null = −J_n⁻¹ J_r at q₀ (eq. 26) in ``step``; False if J_n is singular."""
    q0, r1, dr, null = step[0], step[1], step[7], step[8]
    red, non, kin = model[0], model[1], model[2]
    m = q0.shape[0]
    q = np.empty((1, m))
    q[0] = q0
    frames = (np.empty((1, m + 1, 3, 3)), np.empty((1, m + 1, 3)), np.empty((1, m, 3)), np.empty((1, m, 3)),
              np.empty((1, 3)))
    jac = np.empty((1, 3, m))
    rot, org, axes, points, tool = frames
    b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local = kin
    base._frames_row(0, q, b_rot, b_org, p_rot, p_org, axis, rev, skew, skew2, tool_local, rot, org, axes, points,
                     tool, np.empty((3, 3)))
    kernels._jacobian_row(0, axes, points, org, tool, rev, jac)
    sub = np.empty((3, 3))
    for d in range(3):
        for i in range(non.shape[0]):
            sub[d, i] = jac[0, d, non[i]]
    jn_inv = np.empty((3, 3))
    if kernels._inverse3(sub, jn_inv) == 0.0:
        return False
    error = np.empty(3)
    for d in range(3):
        error[d] = r1[d] - (org[0, m, d] + tool[0, d])
    for i in range(non.shape[0]):
        dr[i] = jn_inv[i, 0] * error[0] + jn_inv[i, 1] * error[1] + jn_inv[i, 2] * error[2]
        for j in range(red.shape[0]):
            null[i, j] = -(jn_inv[i, 0] * jac[0, 0, red[j]] + jn_inv[i, 1] * jac[0, 1, red[j]]
                           + jn_inv[i, 2] * jac[0, 2, red[j]])
    return True


def _cost(out, k, sqrt_w) -> float:
    """B = ‖√Q R‖² of row k."""
    total = 0.0
    for d in range(6):
        e = out[k, d] * sqrt_w[d]
        total += e * e
    return total


def _lu_solve(a, b, out) -> bool:
    """out = A⁻¹ b (A square, overwritten) by Gaussian elimination with partial pivoting, as LAPACK's gesv;
    False when a pivot is exactly zero (gesv's error: numpy raises LinAlgError)."""
    n = a.shape[0]
    x = b.copy()
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(a[i, k]) > abs(a[p, k]):
                p = i
        if a[p, k] == 0.0:
            return False
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
            x[k], x[p] = x[p], x[k]
        for i in range(k + 1, n):
            factor = a[i, k] / a[k, k]
            for j in range(k + 1, n):
                a[i, j] -= factor * a[k, j]
            x[i] -= factor * x[k]
    for i in range(n - 1, -1, -1):
        total = x[i]
        for j in range(i + 1, n):
            total -= a[i, j] * out[j]
        out[i] = total / a[i, i]
    return True


def _positive_definite(a, n) -> bool:
    """Whether the leading n × n block of a has a Cholesky factor (as LAPACK's potrf decides)."""
    low = np.zeros((n, n))
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= low[j, k] * low[j, k]
        if not s > 0.0:
            return False
        low[j, j] = np.sqrt(s)
        for i in range(j + 1, n):
            t = a[i, j]
            for k in range(j):
                t -= low[i, k] * low[j, k]
            low[i, j] = t / low[j, j]
    return True


def _newton_kernel(x0, lo, hi, fixed, degree, max_iterations, step, model, x_out, last_c, last_out):
    """:func:`.scheme.newton`; returns (status, evaluations, rows of the last batch in last_c / last_out)."""
    sqrt_w, fixed_rate = step[9], step[10]
    p = x0.shape[0]
    r = last_c.shape[1]
    rows = 1 + 2 * p
    if not _predictor(step, model):
        return FAILED, 0, 0
    x = np.minimum(np.maximum(x0, lo), hi)
    best_x = x.copy()
    best_cost = np.inf
    predicted = np.inf
    evaluations = 0
    last_rows = 0
    h = np.empty(p)
    batch = np.empty((rows, p))
    res = np.empty((rows, 6))
    jac = np.empty((6, p))
    grad = np.empty(p)
    hessian = np.empty((p, p))
    curvature = np.empty(p)
    dx = np.empty(p)
    for _ in range(max_iterations):
        for i in range(p):
            h[i] = 1e-4 * max(1.0, abs(x[i]))
        for k in range(rows):
            for i in range(p):
                batch[k, i] = x[i]
        for i in range(p):
            batch[1 + i, i] = x[i] + h[i]
            batch[1 + p + i, i] = x[i] - h[i]
        for k in range(rows):
            _coefficients(batch[k], fixed, fixed_rate, degree, last_c[k])
        if not _evaluate(last_c, rows, step, model, last_out):
            return FAILED, evaluations, last_rows
        evaluations += rows
        last_rows = rows
        for k in range(rows):
            for d in range(6):
                res[k, d] = last_out[k, d] * sqrt_w[d]
        cost = 0.0
        for d in range(6):
            cost += res[0, d] * res[0, d]
        if cost >= best_cost:
            if predicted <= 1e-10 * best_cost:  # no real decrease was left: rounding
                break
            for i in range(p):
                x[i] = best_x[i] + 0.5 * (x[i] - best_x[i])
            predicted /= 4.0
            continue
        best_x[:] = x
        best_cost = cost
        for i in range(p):
            curvature[i] = 0.0
            for d in range(6):
                plus, minus = res[1 + i, d], res[1 + p + i, d]
                jac[d, i] = (plus - minus) / (2.0 * h[i])
                curvature[i] += ((plus - 2.0 * res[0, d] + minus) / (h[i] ** 2)) * res[0, d]
        for i in range(p):
            g = 0.0
            for d in range(6):
                g += jac[d, i] * res[0, d]
            grad[i] = g
            for j in range(p):
                total = 0.0
                for d in range(6):
                    total += jac[d, i] * jac[d, j]
                hessian[i, j] = total
            hessian[i, i] += curvature[i]
        free = np.empty(p, np.int64)
        nfree = 0
        for i in range(p):
            if not ((x[i] <= lo[i] and grad[i] > 0.0) or (x[i] >= hi[i] and grad[i] < 0.0)):
                free[nfree] = i
                nfree += 1
        dx[:] = 0.0
        if nfree:
            sub = np.empty((nfree, nfree))
            for i in range(nfree):
                for j in range(nfree):
                    sub[i, j] = hessian[free[i], free[j]]
            g_free = np.empty(nfree)
            for i in range(nfree):
                g_free[i] = grad[free[i]]
            solution = np.empty(nfree)
            if _positive_definite(sub, nfree) and _lu_solve(sub, g_free, solution):
                for i in range(nfree):
                    dx[free[i]] = -solution[i]
            else:  # not positive definite (or singular): the least-norm Gauss–Newton step
                a = np.empty((6, nfree))
                b = np.empty(6)
                for d in range(6):
                    b[d] = -res[0, d]
                    for i in range(nfree):
                        a[d, i] = jac[d, free[i]]
                solution = np.linalg.lstsq(a, b, np.finfo(np.float64).eps * max(6, nfree))[0]
                for i in range(nfree):
                    dx[free[i]] = solution[i]
        predicted = 0.0
        for i in range(p):
            dx[i] = min(max(x[i] + dx[i], lo[i]), hi[i]) - x[i]
            predicted -= grad[i] * dx[i]
        if predicted <= 1e-13 * cost:
            break
        for i in range(p):
            x[i] = x[i] + dx[i]
        if predicted <= 1e-7 * cost:  # quadratic convergence: this step lands within rounding of the minimum
            c = np.empty((1, r, last_c.shape[2]))
            _coefficients(x, fixed, fixed_rate, degree, c[0])
            hit = -1
            for k in range(last_rows):  # the NumPy step's memory of its last batch
                if np.all(last_c[k] == c[0]):
                    hit = k
                    break
            if hit >= 0:
                final = _cost(last_out, hit, sqrt_w)
            else:
                single = np.empty((1, last_out.shape[1]))
                if not _evaluate(c, 1, step, model, single):
                    return FAILED, evaluations, last_rows
                evaluations += 1
                last_c[0] = c[0]
                last_out[0] = single[0]
                last_rows = 1
                final = _cost(last_out, 0, sqrt_w)
            if final <= best_cost:
                x_out[:] = x
            else:
                x_out[:] = best_x
            return 0, evaluations, last_rows
    x_out[:] = best_x
    return 0, evaluations, last_rows


def _key_hash(x) -> int:
    h = np.int64(1469598103934665603)
    for i in range(x.shape[0]):
        bits = np.array([x[i] + 0.0]).view(np.int64)[0]  # +0.0: -0.0 and 0.0 are one key
        h = (h ^ bits) * np.int64(1099511628211)
    return h


def _lookup(keys, slots, x) -> int:
    """The slot of x in the open-addressing table (its entry, or the empty slot where it would go)."""
    mask = slots.shape[0] - 1
    s = _key_hash(x) & mask
    while slots[s] >= 0:
        if np.all(keys[slots[s]] == x):
            return s
        s = (s + 1) & mask
    return s


def _hj_value(x, ctx, state, values, scratch):
    """f of Hooke–Jeeves: B at x projected onto the bounds; counts the call (the budget) and the evaluations
    the NumPy step would count. False in state[1] when the budget is spent (1) or an evaluation failed (2)."""
    lo, hi, fixed, degree, step, model, keys, slots, c, best_x, best_out, last_x = ctx
    if state[0] >= state[3]:
        state[1] = 1
        return np.inf
    state[0] += 1
    sqrt_w, fixed_rate = step[9], step[10]
    px = np.minimum(np.maximum(x, lo), hi)
    if state[4] == 0 or not np.all(px == last_x):  # the NumPy step remembers only its last evaluation
        state[2] += 1
    last_x[:] = px
    state[4] = 1
    s = _lookup(keys, slots, px)
    if slots[s] >= 0:
        value = values[slots[s]]
    else:
        _coefficients(px, fixed, fixed_rate, degree, c[0])
        if not _evaluate(c, 1, step, model, scratch):
            state[1] = 2
            return np.inf
        value = _cost(scratch, 0, sqrt_w)
        entry = state[5]
        keys[entry] = px
        values[entry] = value
        slots[s] = entry
        state[5] += 1
        if value < values[-1]:  # values[-1]: the best value seen
            best_out[:] = scratch[0]
    if value < values[-1]:
        values[-1] = value
        best_x[:] = x
    return value


def _explore(x, fx, step_size, ctx, state, values, scratch, out):
    """Exploratory moves ±step per coordinate from x (kept on success); the end point into out, its f returned."""
    out[:] = x
    trial = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        for sign in (1.0, -1.0):
            trial[:] = out
            trial[i] += sign * step_size
            ft = _hj_value(trial, ctx, state, values, scratch)
            if state[1]:
                return fx
            if ft < fx:
                out[:] = trial
                fx = ft
                break
    return fx


def _hooke_jeeves_kernel(x0, lo, hi, fixed, degree, initial_step, tolerance, max_evaluations, shrink, step, model,
                         x_out, best_out, last_x):
    """:func:`.hooke_jeeves.hooke_jeeves` of B at the projected point; returns (status, calls, evaluations)."""
    p = x0.shape[0]
    r = step[10].shape[0]
    if not _predictor(step, model):
        return FAILED, 0, 0
    cap = 1
    while cap < 2 * max_evaluations + 2:
        cap *= 2
    keys = np.empty((max_evaluations + 1, p))
    values = np.full(max_evaluations + 2, np.inf)  # the last entry: the best value so far
    slots = np.full(cap, -1, np.int64)
    c = np.empty((1, r, degree + 1))
    best_x = x0.copy()
    ctx = (lo, hi, fixed, degree, step, model, keys, slots, c, best_x, best_out, last_x)
    # calls, stop (1 budget, 2 failure), evaluations counted, budget, anything evaluated yet, table entries
    state = np.array([0, 0, 0, max_evaluations, 0, 0], np.int64)
    scratch = np.empty((1, best_out.shape[0]))
    base_x = x0.copy()
    x_new = np.empty(p)
    x_try = np.empty(p)
    pattern = np.empty(p)
    f_base = _hj_value(base_x, ctx, state, values, scratch)
    step_size = initial_step
    while not state[1] and step_size >= tolerance:
        f_new = _explore(base_x, f_base, step_size, ctx, state, values, scratch, x_new)
        if state[1]:
            break
        if f_new < f_base:
            while True:
                for i in range(p):
                    pattern[i] = x_new[i] + (x_new[i] - base_x[i])
                base_x[:] = x_new
                f_base = f_new
                f_pattern = _hj_value(pattern, ctx, state, values, scratch)
                if state[1]:
                    break
                f_try = _explore(pattern, f_pattern, step_size, ctx, state, values, scratch, x_try)
                if state[1]:
                    break
                if f_try < f_base:
                    x_new[:] = x_try
                    f_new = f_try
                else:
                    break
        else:
            step_size *= shrink
    x_out[:] = best_x
    if state[1] == 2:
        return FAILED, state[0], state[2]
    return 0, state[0], state[2]


def _bounds_kernel(q0, qd0, dt, time_to_brake, brake_length, lower, upper, velocity, acceleration, lo, hi):
    """:func:`.step_limits.acceleration_bounds` joint by joint, into lo and hi (see there)."""
    slope = 0.5 * (dt + brake_length)
    for j in range(q0.shape[0]):
        a = abs(acceleration[j])
        room = brake_length / 1.5 + max(time_to_brake, 0.0)
        speed = abs(velocity[j]) if np.isinf(a) else min(abs(velocity[j]), a * room)  # inf x 0: no bound
        low = np.maximum(-a, (-speed - qd0[j]) / dt)  # NaN as NumPy's
        high = np.minimum(a, (speed - qd0[j]) / dt)
        start = q0[j] + 0.5 * qd0[j] * dt
        if np.isfinite(upper[j]):
            target = upper[j] - start
            edge = (2.0 * target / (slope + np.sqrt(slope * slope + 2.0 * abs(target) / a)) - qd0[j]) / dt
            high = np.minimum(high, edge)
        if np.isfinite(lower[j]):
            target = lower[j] - start
            edge = (2.0 * target / (slope + np.sqrt(slope * slope + 2.0 * abs(target) / a)) - qd0[j]) / dt
            low = np.maximum(low, edge)
        if low > high:
            middle = np.minimum(np.maximum(0.5 * (low + high), -a), a)
            low = high = middle
        lo[j] = low
        hi[j] = high


@base.compile_once
def _compiled():
    import numba  # noqa: PLC0415 - optional, and heavy: only when a kernel is used

    kernels._compiled()
    names = globals()
    for name in ("_coefficients", "_evaluate", "_predictor", "_cost", "_lu_solve", "_positive_definite", "_key_hash",
                 "_lookup", "_hj_value", "_explore"):
        names[name] = numba.njit(cache=True)(names[name])
    return (numba.njit(cache=True)(_newton_kernel), numba.njit(cache=True)(_hooke_jeeves_kernel),
            numba.njit(cache=True)(_bounds_kernel))


def acceleration_bounds(q0: np.ndarray, qd0: np.ndarray, dt: float, time_to_brake: float, brake_length: float,
                        lower: np.ndarray, upper: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`.step_limits.acceleration_bounds` compiled."""
    return bounds_within(q0, qd0, dt, time_to_brake, brake_length,
                         *step_limits.moved_inside(lower, upper, velocity, acceleration))


def bounds_within(q0: np.ndarray, qd0: np.ndarray, dt: float, time_to_brake: float, brake_length: float,
                  lower: np.ndarray, upper: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`.step_limits.bounds_within` compiled (one step of ``local`` costs it once)."""
    lo, hi = np.empty(q0.shape[0]), np.empty(q0.shape[0])
    f = np.ascontiguousarray
    _compiled()[2](f(q0, dtype=float), f(qd0, dtype=float), float(dt), float(time_to_brake), float(brake_length),
                   f(lower, dtype=float), f(upper, dtype=float), f(velocity, dtype=float), f(acceleration, dtype=float),
                   lo, hi)
    return lo, hi


def enabled(dim: int) -> bool:
    """Whether the compiled optimisers serve this problem: Numba on, the position task (n = 3)."""
    return kernels.enabled(dim)


def _model(resolver) -> tuple:
    """What the kernels need of the resolver and its chain, built once per resolver (one plan)."""
    model = getattr(resolver, "_search_model", None)
    if model is None:
        model = (resolver._red, resolver._non, base.kinematics_data(resolver.chain), base.body_data(resolver.chain),
                 float(resolver.tolerance), int(resolver.max_iterations), float(resolver.max_condition))
        object.__setattr__(resolver, "_search_model", model)  # not a field: it follows from the others
    return model


def _data(step_problem, build):
    """(step, model) tuples for the kernels from a StepProblem and its StepCoefficients."""
    resolver = step_problem.resolver
    f = np.ascontiguousarray
    fixed_rate = build.fixed_rate if build.fixed_rate is not None else np.zeros(build.r)
    step = (f(step_problem.q0, dtype=float), f(step_problem.r1, dtype=float), f(step_problem.v1, dtype=float),
            f(step_problem.a1, dtype=float), f(step_problem.big_f, dtype=float), f(step_problem.f, dtype=float),
            f(step_problem.fdot, dtype=float), np.empty(resolver._non.size), np.empty((resolver._non.size, build.r)),
            f(step_problem.sqrt_w, dtype=float), f(fixed_rate, dtype=float))
    return step, _model(resolver)


def _bounds(x0: np.ndarray, bounds):
    if bounds is None:
        return np.full(x0.size, -np.inf), np.full(x0.size, np.inf)
    return (np.ascontiguousarray(bounds[0], dtype=float).reshape(x0.size),
            np.ascontiguousarray(bounds[1], dtype=float).reshape(x0.size))


def newton(step_problem, build, x0: np.ndarray, max_iterations: int = 30, bounds=None):
    """:func:`.scheme.newton` compiled: the free coefficients, or None where the kernel gave up (the NumPy
    optimiser then plans the step). Leaves the step problem as the NumPy optimiser would: its evaluation
    count, and its memory of the last batch."""
    x0 = np.ascontiguousarray(x0, dtype=float).ravel()
    lo, hi = _bounds(x0, bounds)
    step, model = _data(step_problem, build)
    p = x0.size
    m = step_problem.chain.dof
    last_c = np.empty((1 + 2 * p, build.r, build.k + 1))
    last_out = np.empty((1 + 2 * p, 6 + 4 * m))
    x = np.empty(p)
    status, evaluations, rows = _compiled()[0](x0, lo, hi, build.fixed_rate is not None, build.k, int(max_iterations),
                                               step, model, x, last_c, last_out)
    if status == FAILED:
        return None
    step_problem.remember(last_c[:rows], last_out[:rows], evaluations)
    return x


def hooke_jeeves(step_problem, build, x0: np.ndarray, options, bounds=None):
    """:func:`.scheme.minimise_step`'s Hooke–Jeeves compiled: the projected best point, or None where the kernel
    gave up. Leaves the step problem as the NumPy search would (its count, its memory of the best point)."""
    x0 = np.ascontiguousarray(x0, dtype=float).ravel()
    lo, hi = _bounds(x0, bounds)
    x0 = np.minimum(np.maximum(x0, lo), hi) if bounds is not None else x0
    step, model = _data(step_problem, build)
    m = step_problem.chain.dof
    x = np.empty(x0.size)
    best_out = np.empty(6 + 4 * m)
    last_x = np.empty(x0.size)
    status, _, evaluations = _compiled()[1](x0, lo, hi, build.fixed_rate is not None, build.k,
                                            float(options.initial_step), float(options.tolerance),
                                            int(options.max_evaluations), 0.5, step, model, x, best_out, last_x)
    if status == FAILED:
        return None
    best = np.minimum(np.maximum(x, lo), hi)
    if not np.array_equal(best, last_x):  # the NumPy step evaluates its best point again for the record
        evaluations += 1
    step_problem.remember(build(best[None]), best_out[None], evaluations)
    return best
