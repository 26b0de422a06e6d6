"""Dense strictly convex quadratic programs: min ½ xᵀHx + gᵀx  s.t.  G x ≤ h.

The dual active-set method of Goldfarb and Idnani (Math. Programming 27,
1983): start from the unconstrained minimum −H⁻¹g and add the most violated
constraint, stepping in the primal and dual spaces until it holds, dropping a
constraint whose multiplier would turn negative. Every iterate is dual
feasible; the method ends optimal or with a proof that the constraints are
inconsistent. The factorisation J = L⁻ᵀQ (H = LLᵀ, Q from the QR
factorisation of L⁻¹N for the active normals N = QR) is updated by Givens
rotations, O(n²) per added or dropped constraint. It suits the optimiser's
subproblems: a few hundred variables, many constraints of which few are active.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_triangular

from base_reaction_planner.core import cancellation


@dataclass(frozen=True)
class QPResult:
    x: np.ndarray  # the minimiser
    multipliers: np.ndarray  # (K,) λ ≥ 0 of G x ≤ h, zero for inactive rows
    feasible: bool  # False: the constraints are inconsistent (x, multipliers then meaningless)
    iterations: int


def _rotation(a: float, b: float) -> tuple[float, float]:
    """(c, s) with c a + s b = hypot(a, b), −s a + c b = 0."""
    rho = float(np.hypot(a, b))
    if rho == 0.0:
        return 1.0, 0.0
    return a / rho, b / rho


def _rotate_columns(j_mat: np.ndarray, i: int, k: int, c: float, s: float) -> None:
    ci, ck = j_mat[:, i].copy(), j_mat[:, k].copy()
    j_mat[:, i] = c * ci + s * ck
    j_mat[:, k] = -s * ci + c * ck


def _accepted(tolerance: float, h: np.ndarray, row_norms: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Per row, the violation of G x ≤ h counted as satisfied: ``tolerance`` in the row's own units
    (relative to 1 + |h|), and no finer than the rounding of G x."""
    return tolerance * (1.0 + np.abs(h)) + 1e-14 * row_norms * (1.0 + float(np.linalg.norm(x)))


def _with_active_set(chol: np.ndarray, gradient: np.ndarray, rows: np.ndarray, h: np.ndarray,
                     row_norms: np.ndarray, active: np.ndarray, tolerance: float) -> QPResult | None:
    """The solution if ``active`` is the optimal active set (checked: KKT conditions), else None.

    x = −H⁻¹(g + G_Aᵀλ) with G_A x = h_A, one solve; accepted only if λ ≥ 0 and every row
    holds (:func:`_accepted`, as in :func:`solve_qp`), so the answer is the optimum.
    """
    w = solve_triangular(chol, rows[active].T, lower=True)  # L⁻¹ G_Aᵀ
    u = solve_triangular(chol, gradient, lower=True)  # L⁻¹ g
    try:
        lam_a = np.linalg.solve(w.T @ w, -h[active] - w.T @ u)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(lam_a)) or np.any(lam_a < 0.0):
        return None
    x = -solve_triangular(chol.T, u + w @ lam_a, lower=False)
    if np.any(rows @ x - h > _accepted(tolerance, h, row_norms, x)):
        return None
    multipliers = np.zeros(h.size)
    multipliers[active] = lam_a
    return QPResult(x, multipliers, True, 0)


class _DualActiveSet:
    """The state of Goldfarb–Idnani's method: x, the active rows with their multipliers, and the
    factors J = L⁻ᵀQ and R of the active normals, updated as rows are added and dropped."""

    def __init__(self, chol: np.ndarray, gradient: np.ndarray):
        n = gradient.size
        self.j_mat = solve_triangular(chol, np.eye(n), lower=True).T  # L⁻ᵀ
        self.x = -self.j_mat @ (self.j_mat.T @ gradient)
        self.r_mat = np.zeros((n, n))
        self.active: list[int] = []
        self.dual: list[float] = []

    def result(self, count: int, feasible: bool, iterations: int) -> QPResult:
        multipliers = np.zeros(count)
        multipliers[self.active] = self.dual
        return QPResult(self.x, multipliers, feasible, iterations)

    def directions(self, normal: np.ndarray):
        """(d = Jᵀn, the primal step direction, the dual step direction) for adding a row of normal n."""
        q = len(self.active)
        d = self.j_mat.T @ normal
        step_primal = self.j_mat[:, q:] @ d[q:]
        step_dual = solve_triangular(self.r_mat[:q, :q], d[:q]) if q else np.zeros(0)
        return d, step_primal, step_dual

    def blocking(self, step_dual: np.ndarray) -> tuple[float, int]:
        """The longest dual step that keeps every multiplier ≥ 0, and the row it zeroes (−1: none)."""
        partial, blocking = np.inf, -1
        for k in range(len(self.active)):
            if step_dual[k] > 1e-14:
                ratio = self.dual[k] / step_dual[k]
                if ratio < partial:
                    partial, blocking = ratio, k
        return partial, blocking

    def add(self, row: int, normal: np.ndarray, d: np.ndarray, multiplier: float) -> None:
        """Make ``row`` active: reflect d[q:] onto its first entry (Householder) and extend R."""
        q = len(self.active)
        tail = d[q:].copy()
        sigma = float(np.linalg.norm(tail))
        v = tail
        v[0] += np.copysign(sigma, tail[0]) if tail[0] != 0.0 else sigma
        vv = float(v @ v)
        if vv > 0.0:
            self.j_mat[:, q:] -= np.outer(self.j_mat[:, q:] @ v, (2.0 / vv) * v)
        d[q] = float(self.j_mat[:, q] @ normal)
        self.r_mat[:q + 1, q] = d[:q + 1]
        self.active.append(row)
        self.dual.append(multiplier)

    def drop(self, position: int) -> None:
        """Make the active row at ``position`` inactive, restoring R's triangle by Givens rotations."""
        r_mat, q = self.r_mat, len(self.active)
        r_mat[:, position:q - 1] = r_mat[:, position + 1:q].copy()
        r_mat[:, q - 1] = 0.0
        for j in range(position, q - 1):
            c, s = _rotation(r_mat[j, j], r_mat[j + 1, j])
            rj, rk = r_mat[j].copy(), r_mat[j + 1].copy()
            r_mat[j], r_mat[j + 1] = c * rj + s * rk, -s * rj + c * rk
            r_mat[j + 1, j] = 0.0
            _rotate_columns(self.j_mat, j, j + 1, c, s)
        del self.active[position]
        del self.dual[position]


def solve_qp(hessian: np.ndarray, gradient: np.ndarray, g_rows: np.ndarray, h: np.ndarray,
             tolerance: float = 1e-10, max_iterations: int | None = None,
             active_guess: np.ndarray | None = None) -> QPResult:
    """Minimise ½ xᵀHx + gᵀx subject to G x ≤ h, H symmetric positive definite.

    ``active_guess`` (row indices, e.g. the last SQP iteration's active set) is tried first by one
    equality-constrained solve; if the KKT conditions hold there that is the answer (iterations 0),
    otherwise the dual active-set method runs from scratch.

    ``tolerance`` is the violation accepted as satisfied, in each constraint's
    own units, relative to 1 + |h_i| (and no finer than the rounding of
    G_i x): a row with a large norm (a spline's second derivative on a short
    interval) is held as tightly as any other; the most violated row is
    chosen relative to its norm. Raises
    ``numpy.linalg.LinAlgError`` if H is not positive definite.
    """
    n = gradient.size
    normals = -np.asarray(g_rows, dtype=float).reshape(-1, n)  # GI form: nᵢᵀx ≥ bᵢ
    bounds = -np.asarray(h, dtype=float).reshape(-1)
    count = normals.shape[0]
    chol = np.linalg.cholesky(hessian)
    norms = np.linalg.norm(normals, axis=1)
    norms[norms == 0.0] = 1.0
    if active_guess is not None and 0 < len(active_guess) <= n:
        guessed = _with_active_set(chol, np.asarray(gradient, dtype=float), -normals, -bounds, norms,
                                   np.asarray(active_guess, dtype=np.int64), tolerance)
        if guessed is not None:
            return guessed
    state = _DualActiveSet(chol, gradient)
    limit = max_iterations if max_iterations is not None else 10 * (n + count) + 100
    iterations = 0
    while iterations < limit:
        cancellation.check()
        excess = normals @ state.x - bounds
        slack = np.where(excess >= -_accepted(tolerance, bounds, norms, state.x), np.inf, excess / norms)
        if state.active:
            slack[state.active] = np.inf
        if count == 0:
            return state.result(count, True, iterations)
        p = int(np.argmin(slack))
        if not np.isfinite(slack[p]):
            return state.result(count, True, iterations)
        normal, bound = normals[p], bounds[p]
        added = 0.0  # the new constraint's multiplier
        while True:
            iterations += 1
            d, step_primal, step_dual = state.directions(normal)
            partial, blocking = state.blocking(step_dual)
            curvature = float(step_primal @ normal)
            if curvature > 1e-12 * float(d @ d):
                full = -(float(normal @ state.x) - bound) / curvature
            else:
                full = np.inf
            if not np.isfinite(full) and not np.isfinite(partial):
                return state.result(count, False, iterations)
            step = min(full, partial)
            if np.isfinite(full):
                state.x = state.x + step * step_primal
            for k in range(len(state.active)):
                state.dual[k] -= step * step_dual[k]
            added += step
            if step == full:
                state.add(p, normal, d, added)
                break
            state.drop(blocking)
            if iterations >= limit:
                return state.result(count, False, iterations)
    return state.result(count, False, iterations)
