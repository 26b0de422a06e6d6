"""The global method's Jacobian (complex step in q_r, exact differences in q̇_r, q̈_r) against plain differences."""

import numpy as np
import pytest

from base_reaction_planner.core.methods import global_optimal as go
from base_reaction_planner.core.cost import CostWeights
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.model.reference_arm import (DURATION, GOAL_POINT, MAX_ACCELERATION, START_POSITIONS,
                                                       nasa_4dof)
from base_reaction_planner.core.path.timing import knot_times


@pytest.fixture(scope="module")
def integral_cost():
    problem = PlanningProblem(nasa_4dof(), START_POSITIONS, GOAL_POINT, DURATION, MAX_ACCELERATION)
    breaks = knot_times(problem.path().timing, 8)
    nodes, quad = go.gauss_nodes(knot_times(problem.path().timing, 16), go.QUADRATURE_POINTS)
    basis = go.SplineBasis.build(nodes, breaks, zero_end_acceleration=False)
    evaluator = go.PathEvaluator(problem, nodes)
    return go.IntegralCost(evaluator, basis, CostWeights(1.0 / 77.0, 1.0 / 109.0), quad)


def test_jacobian_equals_central_differences_of_the_residuals(integral_cost):
    rng = np.random.default_rng(7)
    x = 0.05 * rng.standard_normal(integral_cost.basis.size)
    jac = integral_cost.jacobian(x)
    h = 1e-6
    for k in range(x.size):
        step = np.zeros_like(x)
        step[k] = h
        fd = (integral_cost.residuals(x + step) - integral_cost.residuals(x - step)) / (2 * h)
        scale = np.max(np.abs(jac[:, k])) + 1e-12
        assert np.max(np.abs(jac[:, k] - fd)) <= 1e-6 * scale, k


def test_limit_outputs_have_exact_position_sensitivity(integral_cost):
    """∂q/∂Θ from the complex step: q_r moves with the spline, q_n along −J_n⁻¹ J_r (IK stays on the path)."""
    x = np.zeros(integral_cost.basis.size)
    m = integral_cost.ev.chain.dof
    dq = integral_cost.output_jacobian(x, slice(6, 6 + m))  # (N, m, n_free)
    np.testing.assert_allclose(dq[:, 0, :], integral_cost.basis.values, atol=1e-12)
    tangent = integral_cost.ev._null_direction(integral_cost.positions(x))[:, :, 0]
    np.testing.assert_allclose(dq[:, 1:, :], tangent[:, :, None] * integral_cost.basis.values[:, None, :],
                               atol=1e-10)
