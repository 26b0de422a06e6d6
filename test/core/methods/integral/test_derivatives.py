"""The global method's derivatives against plain differences: outputs, cost, constraints, exact Hessian.

Per node the outputs y = [F₀, N₀, q, q̇, q̈, τ] depend on z = (q_r, q̇_r, q̈_r); the optimiser's
first derivatives (complex step along the IK tangent, unit differences in q̇_r, q̈_r) and its
exact Hessian of the Lagrangian (curvature per node, assembled through the spline) are checked
against central differences with IK re-solved at every perturbed point, on the report's arm
(one redundant joint) and on the 7-joint test chain (four, one of the joints prismatic).
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core.cost import CostWeights
from base_reaction_planner.core.methods.integral import objective
from base_reaction_planner.core.methods.integral.basis import SplineBasis
from base_reaction_planner.core.methods.integral.objective import IntegralProblem
from base_reaction_planner.core.methods.integral.refinement import gauss_nodes
from base_reaction_planner.core.methods.integral.sensitivity import PathSensitivity
from base_reaction_planner.core.timing.law import knot_times
from helpers.planning_fixtures import report_problem, seven_problem

PROBLEMS = {"report": report_problem, "seven": seven_problem}


def _nlp(name: str, limited: bool = False) -> IntegralProblem:
    problem = PROBLEMS[name](ik_tolerance=1e-13)  # IK round-off would drown the differences
    timing = problem.path().timing
    nodes, quadrature = gauss_nodes(knot_times(timing, 8), 2)
    basis = SplineBasis.build(nodes, knot_times(timing, 4), zero_end_acceleration=False)
    nlp = IntegralProblem(PathSensitivity(problem, nodes), basis, CostWeights(1.0 / 77.0, 1.0 / 109.0), quadrature,
                          regularisation=0.5)  # large enough to show in every derivative
    if limited:  # finite limits on every quantity, so that every constraint row exists
        k = nlp.sens.outputs_size
        nlp.upper = np.full(k, np.inf)
        nlp.upper[6:] = 1.0
        nlp.lower = -nlp.upper
        nlp.upper_rows = nlp.lower_rows = np.arange(6, k)
        nlp.upper_scale = nlp.lower_scale = np.ones(k - 6)  # the limits are ±1: c is relative already
    return nlp


def _point(nlp: IntegralProblem, seed: int) -> np.ndarray:
    return 0.05 * np.random.default_rng(seed).standard_normal(nlp.size)


def _central_differences(nlp: IntegralProblem, z: tuple, of, h: float = 1e-6):
    """(column of z = (q_r, q̇_r, q̈_r), central difference of ``of``(outputs) along it) at every node, IK re-solved
    at each perturbed point."""
    for block, state in enumerate(z):
        for i in range(nlp.r):
            step = np.zeros_like(state)
            step[:, i] = h
            args = list(z)
            args[block] = state + step
            plus = of(nlp.sens.outputs(*args)[0])
            args[block] = state - step
            minus = of(nlp.sens.outputs(*args)[0])
            yield block * nlp.r + i, (plus - minus) / (2 * h)


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_output_derivatives_equal_central_differences(name):
    nlp = _nlp(name)
    qr, qdr, qddr = nlp.motion(_point(nlp, 1))
    y, dy, _ = nlp.sens.first_order(qr, qdr, qddr)
    for column, fd in _central_differences(nlp, (qr, qdr, qddr), lambda y: y):
        exact = dy[:, :, column]
        scale = np.max(np.abs(exact), axis=0) + 1e-9
        assert np.max(np.abs(exact - fd) / scale) <= 1e-5, column


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_cost_gradient_and_exact_hessian_equal_differences(name):
    nlp = _nlp(name)
    x = _point(nlp, 2)
    f, g, hess, _, _ = nlp.derivatives(x, None, exact=True)
    h = 1e-5
    g_fd, h_fd = np.zeros_like(g), np.zeros_like(hess)
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        fp, gp, *_ = nlp.derivatives(x + e, None, exact=False)
        fm, gm, *_ = nlp.derivatives(x - e, None, exact=False)
        g_fd[k] = (fp - fm) / (2 * h)
        h_fd[:, k] = (gp - gm) / (2 * h)
    assert np.max(np.abs(g - g_fd)) <= 1e-6 * np.max(np.abs(g))
    assert np.max(np.abs(hess - h_fd)) <= 1e-5 * np.max(np.abs(hess))
    np.testing.assert_allclose(hess, hess.T, atol=1e-9 * np.max(np.abs(hess)))


def test_gauss_newton_model_misses_the_curvature_the_exact_hessian_has():
    """On the 7-joint chain the residual curvature matters: GN alone is not the Hessian (why it is exact)."""
    nlp = _nlp("seven")
    x = _point(nlp, 3)
    *_, exact = nlp.derivatives(x, None, exact=True)[:3]
    *_, gauss_newton = nlp.derivatives(x, None, exact=False)[:3]
    assert np.max(np.abs(exact - gauss_newton)) > 1e-2 * np.max(np.abs(exact))


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_constraint_jacobian_and_their_curvature_equal_differences(name, monkeypatch):
    monkeypatch.setattr(objective, "SCREEN", 1e9)  # every node row enters: all of them are checked
    nlp = _nlp(name, limited=True)
    x = _point(nlp, 4)
    _, _, _, c, (index, jac) = nlp.derivatives(x, None, exact=False)
    np.testing.assert_array_equal(index, np.arange(c.size))
    mu = np.zeros(c.size)
    mu[index] = np.random.default_rng(5).uniform(0.0, 1.0, size=index.size)
    _, _, h_mu, _, _ = nlp.derivatives(x, mu, exact=True)
    _, _, h_0, _, _ = nlp.derivatives(x, None, exact=True)
    h = 1e-6
    jac_fd = np.zeros_like(jac)
    hess_c_fd = np.zeros_like(h_mu)
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        jac_fd[:, k] = (nlp.values(x + e)[1] - nlp.values(x - e)[1])[index] / (2 * h)
        (index_p, plus), (index_m, minus) = (nlp.derivatives(x + s, None, exact=False)[4] for s in (e, -e))
        assert np.array_equal(index_p, index) and np.array_equal(index_m, index)
        hess_c_fd[:, k] = mu[index] @ (plus - minus) / (2 * h)
    assert np.max(np.abs(jac - jac_fd)) <= 1e-6 * np.max(np.abs(jac))
    curvature = h_mu - h_0  # Σ μ ∇²c
    assert np.max(np.abs(curvature - hess_c_fd)) <= 1e-4 * np.max(np.abs(hess_c_fd))


def test_only_constraints_near_their_limit_enter_the_subproblems():
    nlp = _nlp("report", limited=True)
    x = _point(nlp, 4)
    _, _, _, c, (index, rows) = nlp.derivatives(x, None, exact=False)
    nodes = c.size - nlp.hull.shape[0]
    near = index[index < nodes]
    assert 0 < near.size < nodes
    assert np.all(c[near] >= -objective.SCREEN)  # c is relative to each limit
    far = np.setdiff1d(np.arange(nodes), near)
    assert np.all(c[far] < -objective.SCREEN)
    assert rows.shape == (index.size, x.size)


def _momentum_nlp(name: str, limit: float = 0.0) -> IntegralProblem:
    """The NLP with the momentum term in J (w₃) and, with ``limit`` [N m s], the |L|² ≤ L²max rows."""
    import dataclasses

    problem = PROBLEMS[name](ik_tolerance=1e-13)
    problem = dataclasses.replace(problem, settings=dataclasses.replace(problem.settings,
                                                                         max_base_angular_momentum=limit))
    timing = problem.path().timing
    nodes, quadrature = gauss_nodes(knot_times(timing, 8), 2)
    basis = SplineBasis.build(nodes, knot_times(timing, 4), zero_end_acceleration=False)
    return IntegralProblem(PathSensitivity(problem, nodes), basis, CostWeights(1.0 / 77.0, 1.0 / 109.0, 1.0 / 3.0),
                           quadrature, regularisation=0.5)


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_momentum_and_its_derivative_are_the_arms_and_equal_differences(name):
    """L at the nodes is newton_euler.momentum of the nodes' (q, q̇); dL/dz (complex step along dq/dz, dq̇/dz)
    equals central differences with IK re-solved."""
    from base_reaction_planner.core.model.newton_euler import momentum

    nlp = _momentum_nlp(name)
    qr, qdr, qddr = nlp.motion(_point(nlp, 6))
    y, dy, q = nlp.sens.first_order(qr, qdr, qddr)
    m = nlp.m
    reactions = nlp.reactions(y)
    np.testing.assert_array_equal(reactions[:, :6], y[:, :6])
    np.testing.assert_allclose(reactions[:, 6:], momentum(nlp.sens.chain, q, y[:, 6 + m:6 + 2 * m])[1], rtol=1e-12)
    assert np.max(np.abs(reactions[:, 6:])) > 0.0
    d = nlp.reaction_derivatives(y, dy)[:, 6:]
    scale = np.max(np.abs(d), axis=(0, 2)) + 1e-12
    for column, fd in _central_differences(nlp, (qr, qdr, qddr), lambda y: nlp.reactions(y)[:, 6:]):
        assert np.max(np.abs(d[:, :, column] - fd) / scale) <= 1e-6, column
    assert np.all(d[:, :, 2 * nlp.r:] == 0.0)  # L depends on q, q̇ only: not on q̈_r


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_momentum_cost_gradient_and_limit_rows_equal_differences(name, monkeypatch):
    """∇J with w₃|L|² in J, and ∇c of the |L|² ≤ L²max rows, against central differences; the Hessian's L part
    is Gauss–Newton (2 w₃ dLᵀdL): the exact Hessian of a J with w₃ only differs from differences by L·d²L."""
    monkeypatch.setattr(objective, "SCREEN", 1e9)
    probe = _momentum_nlp(name)
    x = _point(probe, 7)
    peak = float(np.max(np.linalg.norm(probe.reactions(probe.outputs(x)[0])[:, 6:], axis=1)))
    nlp = _momentum_nlp(name, limit=0.9 * peak)  # some rows violated, every row present (SCREEN)
    f, g, _, c, (index, jac) = nlp.derivatives(x, None, exact=False)
    rows = nlp.sens.t.size
    assert nlp.wrench_limited.tolist() == [2] and c.size >= rows
    momentum_rows = np.arange(c.size - rows, c.size)
    assert np.isin(momentum_rows, index).all()
    assert np.any(c[momentum_rows] > 0.0) and np.any(c[momentum_rows] < 0.0)
    h = 1e-6
    g_fd = np.zeros_like(g)
    jac_fd = np.zeros((c.size, x.size))
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        (fp, cp), (fm, cm) = nlp.values(x + e), nlp.values(x - e)
        g_fd[k] = (fp - fm) / (2 * h)
        jac_fd[:, k] = (cp - cm) / (2 * h)
    assert np.max(np.abs(g - g_fd)) <= 1e-6 * np.max(np.abs(g))
    position = {row: i for i, row in enumerate(index)}
    mine = jac[[position[row] for row in momentum_rows]]
    assert np.max(np.abs(mine - jac_fd[momentum_rows])) <= 1e-6 * np.max(np.abs(mine))
    without = _momentum_nlp(name)
    without.square_weights[:, 6:] = 0.0  # J without w₃: the L term is what moved the gradient
    assert np.max(np.abs(without.derivatives(x, None, exact=False)[1] - g)) > 1e-3 * np.max(np.abs(g))


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_exact_hessian_with_the_momentum_term_and_rows_equals_differences(name, monkeypatch):
    """The exact Hessian of J with w₃|L|² (L's curvature in q, q̇ and theirs in z), and Σ ν ∇²c of the |L|² rows,
    against central differences of the exact gradient and of the rows' Jacobian."""
    monkeypatch.setattr(objective, "SCREEN", 1e9)
    probe = _momentum_nlp(name)
    x = _point(probe, 8)
    peak = float(np.max(np.linalg.norm(probe.reactions(probe.outputs(x)[0])[:, 6:], axis=1)))
    nlp = _momentum_nlp(name, limit=0.9 * peak)
    _, g, hess, c, (index, _) = nlp.derivatives(x, None, exact=True)
    mu = np.zeros(c.size)
    rows = nlp.sens.t.size
    mu[c.size - rows:] = np.random.default_rng(9).uniform(0.0, 1.0, size=rows)  # on the |L|² rows only
    _, _, h_mu, _, _ = nlp.derivatives(x, mu, exact=True)
    h = 1e-5
    h_fd, hess_c_fd = np.zeros_like(hess), np.zeros_like(hess)
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        (_, gp, _, _, (ip, jp)), (_, gm, _, _, (im, jm)) = (nlp.derivatives(x + s, None, exact=False) for s in (e, -e))
        assert np.array_equal(ip, index) and np.array_equal(im, index)
        h_fd[:, k] = (gp - gm) / (2 * h)
        hess_c_fd[:, k] = mu[index] @ (jp - jm) / (2 * h)
    assert np.max(np.abs(hess - h_fd)) <= 1e-5 * np.max(np.abs(hess))
    np.testing.assert_allclose(hess, hess.T, atol=1e-9 * np.max(np.abs(hess)))
    h_gn = nlp.derivatives(x, None, exact=False)[2]
    assert np.max(np.abs(h_gn - h_fd)) > 1e-3 * np.max(np.abs(hess))  # the curvature is there to be missed
    # Σ ν ∇²c: the multiplier's exact part less the Gauss–Newton part both models share (2ν/L² dLᵀdL)
    curvature = h_mu - hess
    assert np.max(np.abs(curvature - hess_c_fd)) <= 1e-4 * np.max(np.abs(hess_c_fd))
