"""The end-effector timing law of §5: the cycloid, its two roots, and the errors it raises.

Spec facts used (the report, docs/equations.md): T = 2πa (7), D = πab(2 + c) (8),
|v̇|max = b / (a√(1 − c²)) (6a), t = a(p − c sin p) (4), v = b(1 − cos p) (3),
v̇ = b sin p / (a(1 − c cos p)) (6), the acceleration peak at p = arccos c; for the
§8.1 example a = 0.3183, b = 0.3891, c = 0.7914 (report's root, to 4 decimals), the
other root c ≈ −0.24, the report's root peaks at t ≈ 0.055 s.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from base_reaction_planner.core import planner
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.cycloid import CycloidProfile
from helpers.planning_fixtures import (
    REPORT_DURATION,
    REPORT_GOAL,
    REPORT_MAX_ACCELERATION,
    REPORT_START,
    report_problem,
    tracking_error,
)

T = REPORT_DURATION
A_MAX = REPORT_MAX_ACCELERATION
START_POINT = kin.forward_kinematics(ref.nasa_4dof(), REPORT_START)
D = float(np.linalg.norm(REPORT_GOAL - START_POINT))  # |r_f − r_i| ≈ 1.0863 m (docs/reference-arm.md)


def _h_star() -> float:
    """max over c ∈ (−1, 1) of √(1 − c²)(2 + c), found numerically here (not the module's constant)."""
    res = minimize_scalar(lambda c: -np.sqrt(1.0 - c * c) * (2.0 + c), bounds=(-0.999, 0.999), method="bounded",
                          options={"xatol": 1e-12})
    return float(-res.fun)


def _minimum_acceleration(distance: float, duration: float) -> float:
    return 4.0 * np.pi * distance / (_h_star() * duration**2)


def _fine_grid(duration: float, count: int = 200_001) -> np.ndarray:
    return np.linspace(0.0, duration, count)


@pytest.fixture(scope="module", params=["upper", "lower"])
def profile(request) -> CycloidProfile:
    return CycloidProfile.solve(T, D, A_MAX, request.param)


def test_distance_of_the_example_is_the_report_s():
    assert D == pytest.approx(1.0863, abs=5e-5)


def test_default_root_gives_the_report_constants():
    p = CycloidProfile.solve(T, D, A_MAX)
    assert round(p.a, 4) == 0.3183
    assert round(p.b, 4) == 0.3891
    assert round(p.c, 4) == 0.7914


def test_lower_root_is_the_other_solution():
    upper = CycloidProfile.solve(T, D, A_MAX, "upper")
    lower = CycloidProfile.solve(T, D, A_MAX, "lower")
    assert lower.c == pytest.approx(-0.24, abs=0.005)
    assert lower.a == pytest.approx(upper.a, rel=1e-15)
    assert lower.b > upper.b  # same peak acceleration with a flatter profile needs a higher top speed


def test_both_roots_satisfy_6a_7_8(profile):
    a, b, c = profile.a, profile.b, profile.c
    assert abs(c) < 1.0
    assert b / (a * np.sqrt(1.0 - c * c)) == pytest.approx(A_MAX, rel=1e-12, abs=0)  # (6a)
    assert 2.0 * np.pi * a == pytest.approx(T, rel=1e-12, abs=0)  # (7)
    assert np.pi * a * b * (2.0 + c) == pytest.approx(D, rel=1e-12, abs=0)  # (8)


def test_parameter_solves_the_time_equation(profile):
    t = np.concatenate([_fine_grid(T, 100_001), np.random.default_rng(7).uniform(0.0, T, 2000)])
    p = profile.parameter(t)
    residual = profile.a * (p - profile.c * np.sin(p)) - t
    assert np.max(np.abs(residual)) <= 1e-15
    order = np.argsort(t)
    assert np.all(np.diff(p[order]) >= 0.0)
    assert profile.parameter(0.0) == pytest.approx(0.0, abs=1e-15)
    assert profile.parameter(T) == pytest.approx(2.0 * np.pi, abs=1e-14)


def test_profile_matches_the_report_formulas(profile):
    """s, v, v̇ at given t equal eqs. (5), (3), (6) evaluated here at the solved p."""
    t = np.linspace(0.0, T, 257)
    p = profile.parameter(t)
    a, b, c = profile.a, profile.b, profile.c
    s, v, acc = profile.evaluate(t)
    np.testing.assert_allclose(v, b * (1.0 - np.cos(p)), rtol=0, atol=1e-15)
    np.testing.assert_allclose(acc, b * np.sin(p) / (a * (1.0 - c * np.cos(p))), rtol=0, atol=1e-14)
    np.testing.assert_allclose(s, a * b * ((1 + 0.5 * c) * p - (c + 1) * np.sin(p) + 0.25 * c * np.sin(2 * p)),
                               rtol=0, atol=1e-15)


def test_rest_to_rest_over_the_distance(profile):
    s, v, acc = profile.evaluate(np.array([0.0, T]))
    assert s[0] == pytest.approx(0.0, abs=1e-15)
    assert s[1] == pytest.approx(D, rel=1e-13)
    assert abs(v[0]) <= 1e-15 and abs(v[1]) <= 1e-14
    assert abs(acc[0]) <= 1e-12 and abs(acc[1]) <= 1e-12
    s_all, v_all, _ = profile.evaluate(_fine_grid(T, 20_001))
    assert np.all(v_all >= 0.0)
    assert np.all(np.diff(s_all) >= 0.0)


def test_speed_and_acceleration_are_derivatives(profile):
    h = 1e-6
    t = np.linspace(0.01, T - 0.01, 400)
    s_plus, v_plus, _ = profile.evaluate(t + h)
    s_minus, v_minus, _ = profile.evaluate(t - h)
    _, v, acc = profile.evaluate(t)
    np.testing.assert_allclose(v, (s_plus - s_minus) / (2 * h), rtol=0, atol=1e-7)
    np.testing.assert_allclose(acc, (v_plus - v_minus) / (2 * h), rtol=0, atol=1e-6)


def test_peak_acceleration_and_its_time():
    t = _fine_grid(T)
    peaks = {}
    for root in ("upper", "lower"):
        p = CycloidProfile.solve(T, D, A_MAX, root)
        acc = np.abs(p.evaluate(t)[2])
        assert acc.max() == pytest.approx(A_MAX, rel=1e-6)
        assert acc.max() <= A_MAX * (1 + 1e-12)
        # |v̇| is symmetric about T/2 (braking mirrors speeding up): the speeding-up peak is in the first half
        first_half = t < T / 2
        peaks[root] = t[first_half][np.argmax(acc[first_half])]
    assert peaks["upper"] == pytest.approx(0.055, abs=0.001)  # the report's root: an early, sharp peak
    assert peaks["lower"] > 0.5  # the other root peaks much later (≈ 0.65 s)


def test_no_root_names_the_smallest_feasible_acceleration():
    need = _minimum_acceleration(D, T)
    with pytest.raises(ValueError) as info:
        CycloidProfile.solve(T, D, 0.5 * need)
    numbers = [float(x) for x in re.findall(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", str(info.value))]
    assert any(abs(x - need) <= 1e-5 * need for x in numbers), (need, str(info.value))
    with pytest.raises(ValueError):
        CycloidProfile.solve(T, D, need * (1 - 1e-6))


def test_planning_problem_with_too_low_acceleration_is_a_value_error():
    need = _minimum_acceleration(D, T)
    problem = PlanningProblem(ref.nasa_4dof(), REPORT_START, REPORT_GOAL, T, 0.9 * need)
    with pytest.raises(ValueError):
        planner.plan(problem, "fixed", "force")


@pytest.mark.parametrize("root", ["upper", "lower"])
def test_exactly_the_minimum_acceleration_works(root):
    need = _minimum_acceleration(D, T)
    p = CycloidProfile.solve(T, D, need, root)
    c_star = (np.sqrt(3.0) - 1.0) / 2.0  # where √(1 − c²)(2 + c) peaks: the two roots merge
    assert p.c == pytest.approx(c_star, abs=1e-6)
    s, _, acc = p.evaluate(_fine_grid(T))
    assert s[-1] == pytest.approx(D, rel=1e-12)
    assert np.max(np.abs(acc)) == pytest.approx(need, rel=1e-6)
    # and a whole plan at that acceleration
    problem = PlanningProblem(ref.nasa_4dof(), REPORT_START, REPORT_GOAL, T, need)
    plan = planner.plan(problem, "fixed", "force")
    assert tracking_error(plan) <= 1e-9
    assert np.linalg.norm(kin.forward_kinematics(problem.chain, plan.positions[-1]) - REPORT_GOAL) <= 1e-9


def test_zero_distance_profile_stays_put():
    p = CycloidProfile.solve(T, 0.0, A_MAX)
    s, v, acc = p.evaluate(np.linspace(0.0, T, 101))
    assert np.all(s == 0.0) and np.all(v == 0.0) and np.all(acc == 0.0)


@pytest.mark.parametrize("method", ["fixed", "pinv", "local", "global", "report"])
def test_zero_distance_plan_keeps_the_arm_still(method):
    problem = report_problem(goal=START_POINT.copy())
    plan = planner.plan(problem, method, "force")
    assert plan.time[0] == 0.0 and plan.time[-1] == pytest.approx(T)
    assert np.max(np.abs(plan.velocities)) <= 1e-12
    assert np.max(np.abs(plan.accelerations)) <= 1e-12
    assert np.max(np.abs(plan.positions - REPORT_START)) <= 1e-9
    assert np.max(np.abs(plan.base_force)) <= 1e-12
    assert np.max(np.abs(plan.base_moment)) <= 1e-12
    assert plan.summary.impulse_count == 0


@pytest.mark.parametrize("method", ["fixed", "global"])
def test_zero_distance_plan_with_the_default_cost_keeps_the_arm_still(method):
    """The default cost is ``combined``, whose weights come from the (zero) reactions of the force and moment plans."""
    plan = planner.plan(report_problem(goal=START_POINT.copy()), method)
    assert plan.cost == "combined"
    assert np.max(np.abs(plan.velocities)) <= 1e-12
    assert np.max(np.abs(plan.base_force)) <= 1e-12


@pytest.mark.parametrize("duration", [0.0, -1.0, np.nan, np.inf, -np.inf])
def test_bad_duration_is_a_value_error(duration):
    with pytest.raises(ValueError):
        CycloidProfile.solve(duration, D, A_MAX)
    with pytest.raises(ValueError):
        PlanningProblem(ref.nasa_4dof(), REPORT_START, REPORT_GOAL, duration, A_MAX)


@pytest.mark.parametrize("acceleration", [0.0, -2.0, np.nan, np.inf])
def test_bad_acceleration_is_a_value_error(acceleration):
    with pytest.raises(ValueError):
        CycloidProfile.solve(T, D, acceleration)


@pytest.mark.parametrize("distance", [-1.0, np.nan, np.inf])
def test_bad_distance_is_a_value_error(distance):
    with pytest.raises(ValueError):
        CycloidProfile.solve(T, distance, A_MAX)


def test_unknown_root_is_a_value_error():
    with pytest.raises(ValueError):
        CycloidProfile.solve(T, D, A_MAX, "middle")


# --- found by make mutate: every test above had T = 2 s, where T² = 2T -------------------


@pytest.mark.parametrize("duration", [0.7, 3.0])
def test_minimum_acceleration_and_the_roots_for_another_duration(duration):
    need = _minimum_acceleration(D, duration)
    with pytest.raises(ValueError):
        CycloidProfile.solve(duration, D, need * (1 - 1e-6))
    for root in ("upper", "lower"):
        p = CycloidProfile.solve(duration, D, 1.5 * need, root)
        assert 2.0 * np.pi * p.a == pytest.approx(duration, rel=1e-12)  # (7)
        assert np.pi * p.a * p.b * (2.0 + p.c) == pytest.approx(D, rel=1e-12)  # (8)
        assert p.b / (p.a * np.sqrt(1.0 - p.c**2)) == pytest.approx(1.5 * need, rel=1e-12)  # (6a)


def test_knot_times_are_even_in_p(profile):
    p = np.arange(5) * np.pi / 2
    np.testing.assert_allclose(profile.knot_times(4), profile.a * (p - profile.c * np.sin(p)), rtol=0, atol=1e-15)
    assert profile.knot_times(4)[2] == pytest.approx(T / 2, abs=1e-15)  # t(π) = aπ = T/2, whatever c
    assert profile.knot_times(4)[1] != pytest.approx(T / 4, abs=1e-3)  # not even in t (c ≠ 0)


def test_zero_distance_profile_covers_zero_metres():
    p = CycloidProfile.solve(T, 0.0, A_MAX)
    assert p.distance == 0.0 and p.b == 0.0 and not p.capped
