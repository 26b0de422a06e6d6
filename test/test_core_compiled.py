"""The compiled kernel of the global method's inner loop equals its NumPy reference.

``model.compiled.path_outputs`` (Numba) replaces Resolver.rates + Newton–Euler for the
optimiser's many rate variants; the NumPy path stays the reference and the fallback (no
Numba, or BASE_REACTION_PLANNER_NUMBA=0). Both are run here on random states of three
arms (one with a prismatic joint), real and complex (complex-step derivatives), and a whole
global plan is made both ways.
"""

from __future__ import annotations

import numpy as np
import pytest
from planning_fixtures import report_problem, seven_problem

from base_reaction_planner.core import planner
from base_reaction_planner.core.model import compiled
from base_reaction_planner.core.model.reference_arm import nasa_4dof
from base_reaction_planner.core.methods.integral.sensitivity import PathSensitivity

PROBLEMS = {"report": report_problem, "seven": seven_problem,
            "report_in_gravity": lambda: report_problem(chain=nasa_4dof(gravity=(1.3, -2.1, -9.81)))}

pytestmark = pytest.mark.skipif(not compiled.enabled(), reason="Numba is not installed: only the NumPy path exists")


def _sensitivity(name):
    problem = PROBLEMS[name]()
    t = np.linspace(0.05, problem.duration - 0.05, 40)
    return problem, PathSensitivity(problem, t)


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_kernel_equals_numpy_on_outputs_and_their_derivatives(name, monkeypatch):
    problem, sens = _sensitivity(name)
    rng = np.random.default_rng(11)
    r = len(sens.red)
    qr = problem.start_positions[sens.red] + 0.1 * rng.standard_normal((40, r))
    qdr, qddr = rng.standard_normal((40, r)), rng.standard_normal((40, r))
    monkeypatch.setenv(compiled.ENV, "0")
    assert not compiled.enabled()
    y_np, dy_np, _ = sens.first_order(qr, qdr, qddr)
    monkeypatch.setenv(compiled.ENV, "1")
    assert compiled.enabled()
    y_nb, dy_nb, _ = sens.first_order(qr, qdr, qddr)
    np.testing.assert_allclose(y_nb, y_np, rtol=0, atol=1e-12 * np.max(np.abs(y_np)))
    np.testing.assert_allclose(dy_nb, dy_np, rtol=0, atol=1e-11 * np.max(np.abs(dy_np)))  # complex step included


def test_a_global_plan_is_the_same_both_ways(monkeypatch):
    monkeypatch.setenv(compiled.ENV, "0")
    reference = planner.plan(seven_problem(global_max_intervals=8), "global", "moment")
    monkeypatch.setenv(compiled.ENV, "1")
    fast = planner.plan(seven_problem(global_max_intervals=8), "global", "moment")
    assert fast.summary.cost_integral == pytest.approx(reference.summary.cost_integral, rel=1e-9)
    np.testing.assert_allclose(fast.positions, reference.positions, atol=1e-8)
