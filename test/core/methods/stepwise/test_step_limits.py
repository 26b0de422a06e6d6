"""The redundant joints' limits as bounds on a step of ``local`` (core/methods/stepwise/step_limits.py).

Inside the interval every limit holds at the step end, with room left to stop
(slowing at the acceleration limit, then the braking cubic) before a position
limit and to brake within the acceleration limit; just outside it one of them
breaks: the bounds are exact, not merely safe.
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core.methods.stepwise import compiled_search
from base_reaction_planner.core.methods.stepwise.step_limits import acceleration_bounds
from base_reaction_planner.core.model import compiled

DT, BRAKE = 0.1, 0.5


def _state(rng, r=4):
    lower, upper = -rng.uniform(0.5, 3.0, r), rng.uniform(0.5, 3.0, r)
    velocity, acceleration = rng.uniform(0.3, 2.0, r), rng.uniform(0.5, 4.0, r)
    q0 = rng.uniform(0.6, 0.95) * np.where(rng.random(r) < 0.5, lower, upper)
    qd0 = rng.uniform(-0.8, 0.8, r) * velocity
    return q0, qd0, lower, upper, velocity, acceleration


def _checks(c1, q0, qd0, to_brake, lower, upper, velocity, acceleration):
    """Per joint: does each limit hold for c₁? (acceleration, speed, braking speed, upper reach, lower reach)."""
    qd1 = qd0 + c1 * DT
    reach = q0 + qd0 * DT + 0.5 * c1 * DT**2 + qd1 * np.abs(qd1) / (2 * acceleration) + qd1 * BRAKE / 2
    return np.array([np.abs(c1) <= acceleration * (1 + 1e-12),
                     np.abs(qd1) <= velocity * (1 + 1e-12),
                     1.5 * np.abs(qd1) / BRAKE <= acceleration * (1 + 1e-12) + 1.5 * acceleration * to_brake / BRAKE,
                     reach <= upper + 1e-9, reach >= lower - 1e-9])


@pytest.mark.parametrize("seed", range(30))
def test_every_limit_holds_inside_the_interval_and_one_breaks_just_outside(seed):
    rng = np.random.default_rng(seed)
    q0, qd0, lower, upper, velocity, acceleration = state = _state(rng)
    to_brake = rng.choice([0.0, 0.3, 1.2])
    lo, hi = acceleration_bounds(q0, qd0, DT, to_brake, BRAKE, lower, upper, velocity, acceleration)
    feasible = lo < hi
    for c1 in (lo, hi, 0.5 * (lo + hi)):
        ok = _checks(c1, q0, qd0, to_brake, *state[2:])
        assert np.all(ok[:, feasible]), (seed, ok)
    step = 1e-6 * np.maximum(1.0, acceleration)
    for c1 in (lo - step, hi + step):
        ok = _checks(c1, q0, qd0, to_brake, *state[2:])
        assert not np.any(np.all(ok[:, feasible], axis=0)), (seed, ok)


def test_no_limits_leave_the_coefficient_free_and_a_lost_cause_gets_one_value():
    lo, hi = acceleration_bounds(np.zeros(2), np.zeros(2), DT, 1.0, BRAKE, np.full(2, -np.inf), np.full(2, np.inf),
                                 np.full(2, np.inf), np.full(2, np.inf))
    assert np.all(np.isneginf(lo)) and np.all(np.isposinf(hi))
    # at the upper position limit, moving out at full speed: no c₁ undoes it within one step
    lo, hi = acceleration_bounds(np.array([1.0]), np.array([1.0]), DT, 1.0, BRAKE, np.array([-1.0]),
                                 np.array([1.0]), np.array([1.0]), np.array([1.0]))
    assert lo == hi and np.isfinite(lo)


def test_no_acceleration_limit_and_no_room_to_brake_leaves_the_end_speed_free():
    """``local_brake_time: 0`` on an arm without acceleration limits: inf × 0 once made every bound NaN."""
    lo, hi = acceleration_bounds(np.zeros(1), np.array([0.3]), DT, 0.0, 0.0, np.array([-np.inf]),
                                 np.array([np.inf]), np.array([np.inf]), np.array([np.inf]))
    assert np.isneginf(lo[0]) and np.isposinf(hi[0])


@pytest.mark.parametrize("seed", range(20))
def test_a_lost_cause_keeps_the_acceleration_limit(seed):
    """Where the derived bounds conflict (no c₁ undoes what the joint is doing), the one value returned is
    within ±a: the joint's own limit holds even then (the middle of the conflicting bounds can lie past it)."""
    rng = np.random.default_rng(seed)
    acceleration = rng.uniform(0.01, 1.0, 3)
    velocity = rng.uniform(0.1, 1.0, 3)
    qd0 = rng.choice([-1.0, 1.0], 3) * velocity * 3.0  # so fast that one step at a cannot bring it under the limit
    q0 = np.sign(qd0) * rng.uniform(0.9, 1.0, 3)
    lo, hi = acceleration_bounds(q0, qd0, DT, rng.uniform(0.0, 0.2), BRAKE, np.full(3, -1.0), np.full(3, 1.0),
                                 velocity, acceleration)
    assert np.all(lo == hi)
    assert np.all(np.abs(lo) <= acceleration)


@pytest.mark.skipif(not compiled.enabled(), reason="Numba is not installed: only the NumPy bounds exist")
@pytest.mark.parametrize("seed", range(40))
def test_the_compiled_bounds_are_these(seed):
    """``local``'s step loop takes them from a compiled twin (stepwise.compiled_search): the same intervals, on
    random states, lost causes and joints without limits among them."""
    rng = np.random.default_rng(seed)
    q0, qd0, lower, upper, velocity, acceleration = _state(rng, r=5)
    qd0 = qd0 * rng.choice([1.0, 4.0], 5)  # some too fast to save
    lower, upper = np.where(rng.random(5) < 0.2, -np.inf, lower), np.where(rng.random(5) < 0.2, np.inf, upper)
    velocity = np.where(rng.random(5) < 0.2, np.inf, velocity)
    acceleration = np.where(rng.random(5) < 0.2, np.inf, acceleration)
    args = (q0, qd0, DT, rng.choice([0.0, 0.3, 1.2]), BRAKE, lower, upper, velocity, acceleration)
    want, got = acceleration_bounds(*args), compiled_search.acceleration_bounds(*args)
    for w, g in zip(want, got):
        np.testing.assert_allclose(g, w, rtol=1e-13, atol=1e-13)
