"""Hooke & Jeeves pattern search (§6.5), written in the core: minima it must find, the cap it must keep."""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core.methods.stepwise.hooke_jeeves import hooke_jeeves


class Counted:
    """Wraps a function and counts the calls made to it."""

    def __init__(self, func):
        self.func, self.calls = func, 0

    def __call__(self, x):
        self.calls += 1
        return self.func(np.asarray(x, dtype=float))


CENTRE = np.array([1.0, -2.0, 3.0, 0.5])
SCALES = np.array([1.0, 4.0, 0.5, 2.0])


def shifted_quadratic(x):
    return float(np.sum(SCALES * (x - CENTRE) ** 2)) + 7.0


def rosenbrock(x):
    return float((1.0 - x[0]) ** 2 + 100.0 * (x[1] - x[0] ** 2) ** 2)


def test_shifted_quadratic():
    f = Counted(shifted_quadratic)
    res = hooke_jeeves(f, np.zeros(4), initial_step=0.1, tolerance=1e-9, max_evaluations=100_000)
    np.testing.assert_allclose(res.x, CENTRE, atol=1e-8)
    assert res.value == pytest.approx(7.0, abs=1e-14)
    assert res.value == shifted_quadratic(res.x)
    assert res.evaluations == f.calls


@pytest.mark.parametrize("start", [[-1.2, 1.0], [2.0, -1.0], [0.0, 0.0]])
def test_rosenbrock(start):
    f = Counted(rosenbrock)
    res = hooke_jeeves(f, np.array(start), initial_step=0.5, tolerance=1e-10, max_evaluations=200_000)
    np.testing.assert_allclose(res.x, [1.0, 1.0], atol=1e-6)
    assert res.value <= 1e-11
    assert res.evaluations == f.calls


def test_result_is_never_worse_than_the_start():
    rng = np.random.default_rng(5)
    for _ in range(5):
        x0 = rng.normal(size=4) * 3
        res = hooke_jeeves(shifted_quadratic, x0, max_evaluations=50)
        assert res.value <= shifted_quadratic(x0)
        assert res.value == shifted_quadratic(res.x)


def test_the_start_is_not_modified():
    x0 = np.array([0.3, -0.4])
    hooke_jeeves(rosenbrock, x0, max_evaluations=100)
    np.testing.assert_array_equal(x0, [0.3, -0.4])


def test_coarse_tolerance_stops_early():
    res_coarse = hooke_jeeves(shifted_quadratic, np.zeros(4), initial_step=0.1, tolerance=1e-2)
    res_fine = hooke_jeeves(shifted_quadratic, np.zeros(4), initial_step=0.1, tolerance=1e-9)
    assert res_coarse.evaluations < res_fine.evaluations
    assert np.max(np.abs(res_coarse.x - CENTRE)) <= 0.1  # within a few final steps of the minimum


def test_initial_step_is_used():
    """On a quadratic centred on a grid point of the initial step, the first steps land exactly."""
    f = Counted(lambda x: float(np.sum((x - 0.75) ** 2)))
    res = hooke_jeeves(f, np.zeros(2), initial_step=0.25, tolerance=0.2, max_evaluations=10_000)
    np.testing.assert_array_equal(res.x, [0.75, 0.75])


@pytest.mark.parametrize("cap", [1, 10, 25, 50, 101, 333])
def test_evaluation_cap_is_never_exceeded(cap):
    """Rosenbrock to 1e-12 needs far more than ``cap`` calls: the search spends exactly the cap, no more,
    and returns the best point it saw."""
    f = Counted(rosenbrock)
    seen = []
    res = hooke_jeeves(lambda x: seen.append(f(x)) or seen[-1], np.array([-1.2, 1.0]), initial_step=0.5,
                       tolerance=1e-12, max_evaluations=cap)
    assert f.calls == cap
    assert res.evaluations == f.calls
    assert res.value == min(seen)
    assert res.value == rosenbrock(res.x)


def test_hooke_jeeves_halves_its_step_when_nothing_improves():
    """From the minimum itself no move improves: the explored offsets are 0.1, 0.05, 0.025, … down to the tolerance."""
    seen = []

    def f(x):
        seen.append(float(x[0]))
        return float(x[0] ** 2)

    result = hooke_jeeves(f, [0.0], initial_step=0.1, tolerance=1e-3)
    offsets = sorted({abs(x) for x in seen if x != 0.0}, reverse=True)
    assert offsets == pytest.approx([0.1 * 0.5**k for k in range(7)], rel=1e-12)  # 0.1 … 0.0015625 ≥ 1e-3
    assert result.x[0] == 0.0 and result.evaluations == 1 + 2 * 7


def test_hooke_jeeves_explores_a_step_equal_to_the_tolerance():
    """The search goes on while step ≥ tolerance: 0.1/8 is exactly the fourth step (powers of two are exact)."""
    seen = []
    hooke_jeeves(lambda x: seen.append(float(x[0])) or float(x[0] ** 2), [0.0], initial_step=0.1,
                 tolerance=0.1 / 8)
    assert sorted({abs(x) for x in seen if x != 0.0}, reverse=True) == [0.1, 0.05, 0.025, 0.0125]


def test_hooke_jeeves_pattern_moves_double_the_last_move():
    """f = (x − 10)² from 0, step 1. By the method's definition: explore to 1; pattern point 1 + (1 − 0) = 2, explore
    to 3; pattern 3 + (3 − 1) = 5, explore to 6; 6 + 3 = 9, explore to 10; 10 + 4 = 14 explores to 13, no better
    than 10: the pattern stops, the step shrinks and nothing improves any more. The improving points:"""
    improved, best = [], [np.inf]

    def f(x):
        value = float((x[0] - 10.0) ** 2)
        if value < best[0]:
            best[0] = value
            improved.append(float(x[0]))
        return value

    result = hooke_jeeves(f, [0.0], initial_step=1.0, tolerance=0.5)
    assert improved == [0.0, 1.0, 2.0, 3.0, 5.0, 6.0, 9.0, 10.0]  # the start, then the improvements
    assert result.x[0] == 10.0 and result.value == 0.0
