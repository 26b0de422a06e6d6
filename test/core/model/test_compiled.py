"""The compiled kernels of the global method's inner loop equal their NumPy reference.

``model.compiled.path_outputs`` (Numba) replaces Resolver.rates + Newton–Euler for the
optimiser's many rate variants, ``model.compiled.frames`` replaces kinematics.chain_frames; the NumPy path stays the reference and the fallback (no
Numba, or BASE_REACTION_PLANNER_NUMBA=0). Both are run here on random states of three
arms (one with a prismatic joint), real and complex (complex-step derivatives), and a whole
global plan is made both ways.
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.methods.integral.sensitivity import PathSensitivity
from base_reaction_planner.core.model import compiled
from base_reaction_planner.core.model.kinematics import chain_frames
from base_reaction_planner.core.model.reference_arm import nasa_4dof
from helpers.planning_fixtures import report_problem, seven_problem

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


@pytest.mark.parametrize("name", sorted(PROBLEMS))
@pytest.mark.parametrize("kind", ["real", "complex"])
def test_compiled_frames_equal_chain_frames(name, kind):
    """Every field, real and imaginary parts (complex-step tangents), on random configurations."""
    chain = PROBLEMS[name]().chain
    rng = np.random.default_rng(5)
    q = rng.uniform(-3.0, 3.0, (50, chain.dof))
    if kind == "complex":
        q = q + 1j * 1e-20 * rng.standard_normal(q.shape)
    reference, fast = chain_frames(chain, q), compiled.frames(chain, q)
    for field in ("rotations", "origins", "axes", "joint_points", "tool_offset"):
        want, got = getattr(reference, field), getattr(fast, field)
        assert got.dtype == want.dtype
        np.testing.assert_allclose(got.real, want.real, rtol=0, atol=1e-13)
        np.testing.assert_allclose(got.imag, want.imag, rtol=0, atol=1e-33)


def test_a_global_plan_is_the_same_both_ways(monkeypatch):
    monkeypatch.setenv(compiled.ENV, "0")
    reference = planner.plan(seven_problem(global_max_intervals=8), "global", "moment")
    monkeypatch.setenv(compiled.ENV, "1")
    fast = planner.plan(seven_problem(global_max_intervals=8), "global", "moment")
    assert fast.summary.cost_integral == pytest.approx(reference.summary.cost_integral, rel=1e-9)
    np.testing.assert_allclose(fast.positions, reference.positions, atol=1e-8)
