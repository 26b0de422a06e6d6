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
