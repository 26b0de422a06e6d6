"""The optimiser's building blocks: the dual active-set QP and the damped SQP method."""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core.solvers.qp import solve_qp
from base_reaction_planner.core.solvers.sqp import EvaluationFailure, SQPOptions, solve_sqp


def _random_qp(rng, n, k):
    a = rng.normal(size=(n, n))
    hessian = a @ a.T + 0.1 * np.eye(n)
    rows = rng.normal(size=(k, n))
    inside = rng.normal(size=n)
    return hessian, 5.0 * rng.normal(size=n), rows, rows @ inside + rng.uniform(0.0, 1.0, size=k)


@pytest.mark.parametrize("seed", range(40))
def test_qp_solution_satisfies_the_kkt_conditions(seed):
    rng = np.random.default_rng(seed)
    n, k = int(rng.integers(2, 15)), int(rng.integers(0, 40))
    hessian, gradient, rows, h = _random_qp(rng, n, k)
    result = solve_qp(hessian, gradient, rows, h)
    assert result.feasible
    lam = result.multipliers
    assert np.all(lam >= 0.0)
    np.testing.assert_allclose(hessian @ result.x + gradient + rows.T @ lam, 0.0, atol=1e-9)
    slack = rows @ result.x - h
    assert np.all(slack <= 1e-9)
    np.testing.assert_allclose(lam * slack, 0.0, atol=1e-9)


def test_qp_matches_a_known_solution():
    """min (x−2)² + (y−1)² s.t. x + y ≤ 1, x ≥ 0: the projection of (2, 1), x = 1, y = 0, λ = 2."""
    result = solve_qp(2.0 * np.eye(2), np.array([-4.0, -2.0]), np.array([[1.0, 1.0], [-1.0, 0.0]]),
                      np.array([1.0, 0.0]))
    np.testing.assert_allclose(result.x, [1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(result.multipliers, [2.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("scale", [1e3, 1e6])
def test_qp_holds_a_row_of_large_norm_in_its_own_units(scale):
    """A constraint of large norm (a spline's second derivative on a short interval, divided by its limit),
    violated at the unconstrained minimum by 1e-5 in its own units (1e-8 or 1e-11 relative to its norm), is
    enforced: the tolerance is in the constraint's units, not times its norm (that let 2e-5 past a limit)."""
    rng = np.random.default_rng(7)
    hessian, gradient, rows, h = _random_qp(rng, 12, 10)
    free = -np.linalg.solve(hessian, gradient)
    row = scale * rng.normal(size=12)
    row -= (row @ free) / (free @ free) * free  # row · free = 0: h of order 1, as in the SQP's subproblems
    rows = np.vstack([rows, row])
    h = np.append(np.maximum(h, rows[:-1] @ free + 1.0), -1e-5)  # only the last row is violated
    result = solve_qp(hessian, gradient, rows, h)
    assert result.feasible and result.multipliers[-1] > 0.0
    rounding = 1e-14 * np.linalg.norm(row) * (1.0 + np.linalg.norm(result.x))
    assert rows[-1] @ result.x - h[-1] <= 1e-10 * (1.0 + abs(h[-1])) + rounding < 1e-5


@pytest.mark.parametrize("seed", range(20))
def test_qp_with_a_guessed_active_set_gives_the_same_optimum(seed):
    """The right guess is taken in one solve (0 iterations); a wrong or partial one falls back to the full
    method: the answer is the optimum either way."""
    rng = np.random.default_rng(100 + seed)
    hessian, gradient, rows, h = _random_qp(rng, 10, 30)
    exact = solve_qp(hessian, gradient, rows, h)
    active = np.flatnonzero(exact.multipliers > 0.0)
    right = solve_qp(hessian, gradient, rows, h, active_guess=active)
    assert right.iterations == 0 or active.size == 0
    wrong = solve_qp(hessian, gradient, rows, h, active_guess=np.setdiff1d(np.arange(5), active)[:3])
    partial = solve_qp(hessian, gradient, rows, h, active_guess=active[:-1])
    for result in (right, wrong, partial):
        np.testing.assert_allclose(result.x, exact.x, atol=1e-9)
        np.testing.assert_allclose(result.multipliers, exact.multipliers, atol=1e-8)


def test_qp_reports_inconsistent_constraints():
    result = solve_qp(np.eye(2), np.zeros(2), np.array([[1.0, 0.0], [-1.0, 0.0]]), np.array([-1.0, -1.0]))
    assert not result.feasible


class _Rosenbrock:
    """min 100(y − x²)² + (1 − x)² s.t. x² + y² ≤ 1.5, y ≤ 0.9; optimum on the circle."""

    def values(self, x):
        if not np.all(np.abs(x) < 10.0):
            raise EvaluationFailure("outside the domain")
        return 100.0 * (x[1] - x[0] ** 2) ** 2 + (1.0 - x[0]) ** 2, np.array([x @ x - 1.5, x[1] - 0.9])

    def derivatives(self, x, multipliers, exact):
        f, c = self.values(x)
        g = np.array([-400.0 * x[0] * (x[1] - x[0] ** 2) - 2.0 * (1.0 - x[0]), 200.0 * (x[1] - x[0] ** 2)])
        hess = np.array([[1200.0 * x[0] ** 2 - 400.0 * x[1] + 2.0, -400.0 * x[0]], [-400.0 * x[0], 200.0]])
        if multipliers is not None:
            hess = hess + 2.0 * multipliers[0] * np.eye(2)
        return f, g, hess, c, (np.arange(2), np.array([[2.0 * x[0], 2.0 * x[1]], [0.0, 1.0]]))


def test_sqp_finds_the_constrained_optimum_and_its_multiplier():
    result = solve_sqp(_Rosenbrock(), np.array([-1.2, 1.0]), SQPOptions(max_iterations=200))
    assert result.converged
    x = result.x
    assert x @ x == pytest.approx(1.5, abs=1e-8)  # on the circle
    # KKT: ∇f + μ ∇c = 0 with μ ≥ 0 for the circle, 0 for y ≤ 0.9
    problem = _Rosenbrock()
    _, g, _, _, (_, jac) = problem.derivatives(x, None, True)
    mu = result.multipliers
    assert mu[0] > 0.0 and mu[1] == 0.0
    np.testing.assert_allclose(g + jac.T @ mu, 0.0, atol=1e-6)


def test_sqp_stops_at_an_infeasible_stationary_point():
    class Infeasible(_Rosenbrock):
        def values(self, x):
            f, _ = super().values(x)
            return f, np.array([1.0 - x[0], x[0] - 0.5])  # x ≥ 1 and x ≤ 0.5

        def derivatives(self, x, multipliers, exact):
            f, g, hess, _, _ = super().derivatives(x, None, exact)
            return f, g, hess, self.values(x)[1], (np.arange(2), np.array([[-1.0, 0.0], [1.0, 0.0]]))

    result = solve_sqp(Infeasible(), np.array([0.0, 0.0]))
    assert not result.converged
    assert result.violation > 0.1
