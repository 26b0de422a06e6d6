"""A damped SQP method for smooth problems  min f(x)  s.t.  c(x) ≤ 0.

Each iteration solves the quadratic model of f with the linearised constraints
(:func:`.qp.solve_qp`), its Hessian damped by λ·diag (Levenberg–Marquardt),
accepts or rejects the step by the ℓ₁ merit function f + ν Σ max(0, c), and
adapts λ by how well the model predicted the merit's change (Nielsen's rule).
When the linearised constraints are inconsistent the subproblem is solved in
a relaxed form (see :func:`_subproblem`). The problem supplies a cheap positive
semi-definite Hessian model (e.g. Gauss–Newton) and the exact Hessian of the
Lagrangian; the method uses the cheap one until a step gains little, then the
exact one, which near a solution it evaluates only every few steps and updates
in between by damped BFGS on the gradient of the Lagrangian (Powell), since an
exact Hessian costs the problem several gradients. An indefinite Hessian is
made positive definite on the active constraints' normals first, by a shift
only as a last resort.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np

from base_reaction_planner.core import cancellation
from base_reaction_planner.core.solvers.qp import solve_qp


class EvaluationFailure(Exception):
    """The problem cannot be evaluated at a trial point (the step is rejected)."""


class SmoothProblem(Protocol):
    def values(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        """(f, c) at x; raises :class:`EvaluationFailure` where undefined."""

    def derivatives(self, x: np.ndarray, multipliers: np.ndarray | None, exact: bool
                    ) -> tuple[float, np.ndarray, np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
        """(f, ∇f, ∇²L, c (K,), (index, ∇c[index])) at x, L = f + Σ multipliers·c (None: zero multipliers).

        Only the constraints in ``index`` enter the subproblems: a problem may
        leave out those far from their bound (the merit function, computed from
        all of c, still rejects a step that violates one). ``exact`` False asks
        for a cheaper positive semi-definite model of ∇²L (e.g. Gauss–Newton).
        """


@dataclass(frozen=True)
class SQPOptions:
    damping: float = 1e-3  # initial λ
    max_iterations: int = 80
    objective_tolerance: float = 1e-9  # stop when the exact model predicts less than this relative gain
    constraint_tolerance: float = 1e-9  # max c accepted as satisfied
    exact_below: float = 1e-3  # switch to the exact Hessian once a step gains less than this, relative
    exact_every: int = 4  # between exact Hessians, at most this many steps on BFGS updates of the last one


@dataclass
class SQPResult:
    x: np.ndarray
    f: float
    c: np.ndarray
    multipliers: np.ndarray
    converged: bool
    iterations: int
    history: list = field(default_factory=list)  # (f, max c) per accepted iterate

    @property
    def violation(self) -> float:
        return float(max(np.max(self.c, initial=0.0), 0.0))


def _violation(c: np.ndarray) -> float:
    return float(np.sum(np.maximum(c, 0.0)))


def _convexified(hessian: np.ndarray, active_rows: np.ndarray) -> np.ndarray:
    """A positive definite model of ∇²L: H + ρ Σ ∇c ∇cᵀ over the active constraints, then eigenvalues mended.

    At a constrained minimum ∇²L need only be positive definite on the
    active constraints' null space; the augmented term ρ AᵀA (zero on that
    space) mends the rest without distorting the model there. Where ∇²L has
    negative curvature even so (far from a minimum), those eigenvalues are
    replaced by their magnitude (a saddle-free Newton model): a shift of all
    eigenvalues would make every step small.
    """
    def positive(matrix):
        try:
            np.linalg.cholesky(matrix)
            return True
        except np.linalg.LinAlgError:
            return False

    if positive(hessian):
        return hessian
    scale = max(float(np.max(np.abs(np.diag(hessian)))), 1e-300)
    candidate = hessian
    if active_rows.size:
        gram = active_rows.T @ active_rows
        rho = scale / max(float(np.max(np.abs(np.diag(gram)))), 1e-300)
        for _ in range(4):
            candidate = hessian + rho * gram
            if positive(candidate):
                return candidate
            rho *= 10.0
    values, vectors = np.linalg.eigh(0.5 * (candidate + candidate.T))
    floor = 1e-10 * max(float(np.max(np.abs(values))), 1e-300)
    mended = np.maximum(np.abs(values), floor)
    return (vectors * mended) @ vectors.T


def _subproblem(hessian, gradient, c, rows, penalty, active_guess=None):
    """(step, multipliers of the rows, linearised violation) of the QP, relaxed if need be; ``active_guess``
    (row positions: the last iterate's active constraints) is tried first (:func:`.qp.solve_qp`).

    When the linearised constraints are inconsistent, the ones violated now
    (c > 0) are relaxed together: c_k + ∇c_k d ≤ θ c_k with 0 ≤ θ ≤ 1 and a
    cost ν θ Σ c_k (d = 0, θ = 1 is feasible); the others stay hard.
    """
    n = gradient.size
    result = solve_qp(hessian, gradient, rows, -c, active_guess=active_guess)
    if result.feasible:
        return result.x, result.multipliers, 0.0
    violated = c > 0.0
    big_h = np.zeros((n + 1, n + 1))
    big_h[:n, :n] = hessian
    big_h[n, n] = 1e-8 * max(1.0, float(np.max(np.abs(np.diag(hessian)))))
    big_g = np.append(gradient, penalty * float(np.sum(c[violated])))
    theta_column = np.where(violated, -c, 0.0)[:, None]
    relaxed_rows = np.vstack([np.hstack([rows, theta_column]), np.eye(1, n + 1, n), -np.eye(1, n + 1, n)])
    result = solve_qp(big_h, big_g, relaxed_rows, np.concatenate([-c, [1.0, 0.0]]))
    if not result.feasible:  # round-off at θ = 1: stay put
        return np.zeros(n), np.zeros(c.size), _violation(c)
    d = result.x[:n]
    return d, result.multipliers[:c.size], _violation(c + rows @ d)


def _bfgs(hessian: np.ndarray, step: np.ndarray, change: np.ndarray) -> np.ndarray:
    """Powell's damped BFGS update of a Hessian model for a step and the change of ∇L over it."""
    hs = hessian @ step
    shs = float(step @ hs)
    if shs <= 0.0:
        return hessian
    sy = float(step @ change)
    theta = 1.0 if sy >= 0.2 * shs else 0.8 * shs / (shs - sy)
    r = theta * change + (1.0 - theta) * hs
    return hessian - np.outer(hs, hs) / shs + np.outer(r, r) / float(step @ r)


def solve_sqp(problem: SmoothProblem, x0: np.ndarray, options: SQPOptions = SQPOptions(),
             multipliers: np.ndarray | None = None, exact: bool = False,
             on_iteration: Callable | None = None) -> SQPResult:
    """Minimise ``problem`` from x0 (where it must evaluate); see the module docstring.

    ``exact`` True uses the exact Hessian from the start (e.g. warm starts near a solution).
    """
    x = np.array(x0, dtype=float)
    f, g, hess, c, jac = problem.derivatives(x, multipliers, exact)
    lam = np.zeros(c.size) if multipliers is None else np.array(multipliers, dtype=float)
    age = 0  # steps since the exact Hessian was evaluated
    damping, growth = options.damping, 2.0
    penalty = 1.0
    history = [(f, float(np.max(c, initial=0.0)))]
    converged = False
    iterations = 0
    while iterations < options.max_iterations:
        iterations += 1
        cancellation.check()
        index, rows = jac
        model = _convexified(hess, rows[lam[index] > 0.0])
        diagonal = np.maximum(np.diag(model), 1e-12 * float(np.max(np.diag(model))))
        d, lam_rows, lin_violation = _subproblem(model + damping * np.diag(diagonal), g, c[index], rows, penalty,
                                                 np.flatnonzero(lam[index] > 0.0))
        lam_new = np.zeros(c.size)
        lam_new[index] = lam_rows
        if lam_new.size and lin_violation == 0.0:  # relaxed multipliers scale with ν itself: no update from them
            penalty = max(penalty, 1.5 * float(np.max(lam_new)))
        violation = _violation(c)
        predicted = -(g @ d + 0.5 * d @ model @ d) + penalty * (violation - lin_violation)
        feasible = max(float(np.max(c, initial=0.0)), 0.0) <= options.constraint_tolerance
        if predicted <= options.objective_tolerance * max(abs(f) + penalty * violation, 1e-300):
            if not exact or age > 0:  # the cheap or updated model has nothing left: judge with the exact one
                exact, age = True, 0
                f, g, hess, c, jac = problem.derivatives(x, lam, exact)
                continue
            if damping <= 1e-2:  # a stationary point of the merit: optimal if feasible, else infeasible
                converged = feasible
                break
        try:
            f_trial, c_trial = problem.values(x + d)
            merit_trial = f_trial + penalty * _violation(c_trial)
        except EvaluationFailure:
            merit_trial = np.inf
        merit = f + penalty * violation
        ratio = (merit - merit_trial) / predicted if predicted > 0.0 else -np.inf
        if ratio >= 1e-3:
            gain = (merit - merit_trial) / max(abs(merit), 1e-300)
            was_exact = exact
            exact = exact or (gain < options.exact_below and feasible)
            update = was_exact and ratio > 0.5 and age + 1 < options.exact_every
            lagrangian_before = g + rows.T @ lam_new[index]
            x = x + d
            lam = lam_new
            if update:  # BFGS on the last model instead of a new exact Hessian
                f, g, _, c, jac = problem.derivatives(x, lam, False)
                index_new, rows_new = jac
                change = g + rows_new.T @ lam[index_new] - lagrangian_before
                hess, age = _bfgs(hess, d, change), age + 1
            else:
                f, g, hess, c, jac = problem.derivatives(x, lam, exact)
                age = 0
            # Nielsen's rule, but a model that predicts well (ratio near 1) is trusted ten times more at once
            damping *= 0.1 if abs(ratio - 1.0) < 0.1 else max(1.0 / 3.0, 1.0 - (2.0 * min(ratio, 1.0) - 1.0) ** 3)
            growth = 2.0
            history.append((f, float(np.max(c, initial=0.0))))
            if on_iteration is not None:
                on_iteration(x, f, c)
        else:
            damping *= growth
            growth *= 2.0
            if age > 0:  # a poor prediction from an updated model: take the exact one at this point
                f, g, hess, c, jac = problem.derivatives(x, lam, True)
                age = 0
            if damping > 1e12:
                break
    return SQPResult(x, f, c, lam, converged, iterations, history)
