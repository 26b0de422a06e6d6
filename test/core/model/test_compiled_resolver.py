"""The compiled IK and joint rates (``model.compiled_resolver``, behind :class:`Resolver`) equal the NumPy path.

The Resolver runs the kernels for the position task when Numba is on and its own NumPy iteration with
BASE_REACTION_PLANNER_NUMBA=0; both are run here on the same inputs, on three arms (one with a prismatic
joint, one in gravity): Newton's solution of a batch whose samples need different numbers of steps, the
frames and J returned with it, q̇, q̈ and the base wrench of ``complete_motion`` and ``motion``. Where the
kernel cannot finish (a singular J_n, a goal out of reach) the NumPy path decides: the same error, the same
message.
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core.errors import GoalUnreachable, SingularPath
from base_reaction_planner.core.model import compiled, compiled_resolver
from base_reaction_planner.core.model.kinematics import forward_kinematics
from base_reaction_planner.core.model.reference_arm import nasa_4dof
from helpers.planning_fixtures import report_problem, seven_problem

PROBLEMS = {"report": report_problem, "seven": seven_problem,
            "report_in_gravity": lambda: report_problem(chain=nasa_4dof(gravity=(1.3, -2.1, -9.81)))}

pytestmark = pytest.mark.skipif(not compiled.enabled(), reason="Numba is not installed: only the NumPy path exists")


def _both(monkeypatch, call):
    """(NumPy result, compiled result) of ``call()``."""
    monkeypatch.setenv(compiled.ENV, "0")
    reference = call()
    monkeypatch.setenv(compiled.ENV, "1")
    return reference, call()


def _inputs(name, count=60, seed=3):
    """A problem, sample times, targets, the path's v and v̇, random redundant rates, and IK guesses that
    are off by different amounts (so the samples need different numbers of Newton steps)."""
    problem = PROBLEMS[name]()
    resolver = problem.resolver()
    red, non = list(resolver.split.redundant), list(resolver.split.nonredundant)
    t = np.linspace(0.0, problem.duration, count)
    r, v, a = problem.path().evaluate(t)
    rng = np.random.default_rng(seed)
    qr = np.tile(problem.start_positions[red], (count, 1)) + 0.05 * rng.standard_normal((count, len(red)))
    exact = resolver.solve_positions(t, r, qr, np.tile(problem.start_positions[non], (count, 1)))
    guess = exact[:, non] + np.logspace(-9, -1.5, count)[:, None] * rng.standard_normal((count, len(non)))
    qdr, qddr = rng.standard_normal((count, len(red))), rng.standard_normal((count, len(red)))
    return problem, resolver, t, r, v, a, qr, qdr, qddr, guess


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_solve_equals_the_numpy_batch(name, monkeypatch):
    _, resolver, t, r, _, _, qr, _, _, guess = _inputs(name)
    reference, fast = _both(monkeypatch, lambda: resolver.solve(t, r, qr, guess))
    np.testing.assert_allclose(fast[0], reference[0], rtol=0, atol=1e-13)
    for field in ("rotations", "origins", "axes", "joint_points", "tool_offset"):
        np.testing.assert_allclose(getattr(fast[1], field), getattr(reference[1], field), rtol=0, atol=1e-13)
    np.testing.assert_allclose(fast[2], reference[2], rtol=0, atol=1e-13)


def test_a_sample_that_converges_early_takes_the_batch_steps(monkeypatch):
    """The NumPy batch steps every sample until the last one converges: a sample solved alone stops earlier,
    in the batch it takes the extra steps (and lands closer than the tolerance). The kernel does the same."""
    _, resolver, t, r, _, _, qr, _, _, guess = _inputs("seven")
    alone = _both(monkeypatch, lambda: resolver.solve(t[:1], r[:1], qr[:1], guess[:1])[0])
    batch = _both(monkeypatch, lambda: resolver.solve(t, r, qr, guess)[0][:1])
    for numpy_q, compiled_q in (alone, batch):
        np.testing.assert_allclose(compiled_q, numpy_q, rtol=0, atol=1e-15)
    assert np.max(np.abs(alone[0] - batch[0])) > 0.0  # the extra steps moved it (below the tolerance)


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_complete_motion_and_motion_equal_numpy(name, monkeypatch):
    _, resolver, t, r, v, a, qr, qdr, qddr, guess = _inputs(name)
    reference, fast = _both(monkeypatch, lambda: resolver.complete_motion(t, r, v, a, qr, qdr, qddr, guess))
    for want, got in zip(reference[:3], fast[:3]):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * max(1.0, np.max(np.abs(want))))
    for field in ("base_force", "base_moment", "joint_efforts"):
        want, got = getattr(reference[4], field), getattr(fast[4], field)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * max(1.0, np.max(np.abs(want))))
    q = reference[0]
    reference, fast = _both(monkeypatch, lambda: resolver.motion(q, v, a, qdr, qddr))
    for want, got in zip(reference[:2], fast[:2]):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * max(1.0, np.max(np.abs(want))))
    np.testing.assert_allclose(fast[3].base_moment, reference[3].base_moment, rtol=0,
                               atol=1e-11 * np.max(np.abs(reference[3].base_moment)))


def test_the_kernel_says_where_it_cannot_finish():
    """A goal out of reach: the kernel returns None instead of an answer (the Resolver's NumPy path raises)."""
    problem = report_problem()
    resolver = problem.resolver()
    q = np.tile(problem.start_positions, (3, 1))
    far = np.array([[1.2, -0.5, 0.2], [50.0, 0.0, 0.0], [1.2, -0.5, 0.2]])
    assert compiled_resolver.solve(problem.chain, q, far, resolver._non, 1e-10, 30) is None
    assert compiled_resolver.solve(problem.chain, q[:1], far[[0]], resolver._non, 1e-10, 30) is not None
    with pytest.raises(ValueError, match="3 configurations but 1 targets"):
        compiled_resolver.solve(problem.chain, q, far[[0]], resolver._non, 1e-10, 30)


def test_out_of_reach_raises_the_same_error_both_ways(monkeypatch):
    problem = report_problem()
    resolver = problem.resolver()
    red, non = list(resolver.split.redundant), list(resolver.split.nonredundant)
    q0 = problem.start_positions
    messages = []
    for env in ("0", "1"):
        monkeypatch.setenv(compiled.ENV, env)
        with pytest.raises(GoalUnreachable) as info:
            resolver.solve([0.5], [[50.0, 0.0, 0.0]], q0[red], q0[non])
        messages.append(str(info.value))
    assert messages[0] == messages[1]


def test_a_singular_start_raises_the_same_error_both_ways(monkeypatch):
    """At q = 0 the report's arm is stretched out: J_n is singular (rank 2), cond(J_n) = inf."""
    problem = report_problem()
    resolver = problem.resolver()
    red, non = list(resolver.split.redundant), list(resolver.split.nonredundant)
    q = np.zeros(4)
    target = forward_kinematics(problem.chain, q)
    messages = []
    for env in ("0", "1"):
        monkeypatch.setenv(compiled.ENV, env)
        with pytest.raises(SingularPath) as info:
            resolver.solve([0.0], target[None], q[red], q[non])
        messages.append(str(info.value))
    assert messages[0] == messages[1]
