"""The planner entry points: the force and moment plans behind the combined case's weights are reused for a
repeated request (core/planner.py), and only then.

``plan_cases`` keeps the force and moment plans of the last few requests, keyed by the request's values. The
tests count the method runs (``planner._run``): a repeat of an equal request (a new but equal problem object)
runs only the combined plan, with the same weights and the same plan as the first time; a request that differs
in any value (the goal by 1 µm, a setting) plans both again; the oldest request is dropped beyond the limit.
"""

from __future__ import annotations

import dataclasses
from collections import OrderedDict

import numpy as np
import pytest

from base_reaction_planner.core import planner
from helpers.planning_fixtures import REPORT_GOAL, report_problem


@pytest.fixture
def runs(monkeypatch):
    """The cost case of every method run, in order, with an empty store of weight plans."""
    monkeypatch.setattr(planner, "_weight_plans_kept", OrderedDict())
    seen = []
    original = planner._run

    def counting(problem, method, objective):
        seen.append(objective.cost)
        return original(problem, method, objective)

    monkeypatch.setattr(planner, "_run", counting)
    return seen


def test_a_repeated_request_reuses_the_force_and_moment_plans(runs):
    first = planner.plan(report_problem(time_step=0.2), "local", "combined")
    assert runs == ["force", "moment", "combined"]
    again = planner.plan(report_problem(time_step=0.2), "local", "combined")  # an equal, new problem
    assert runs == ["force", "moment", "combined", "combined"]
    assert again.weights == first.weights
    np.testing.assert_array_equal(again.positions, first.positions)
    assert any("planned before" in note for note in again.notes)
    assert not any("planned before" in note for note in first.notes)


@pytest.mark.parametrize("change", ["goal", "setting", "method"])
def test_a_different_request_plans_them_again(change, runs):
    planner.plan(report_problem(time_step=0.2), "local", "combined")
    if change == "goal":
        planner.plan(report_problem(goal=REPORT_GOAL + [1e-6, 0.0, 0.0], time_step=0.2), "local", "combined")
    elif change == "setting":
        planner.plan(report_problem(time_step=0.25), "local", "combined")
    else:
        planner.plan(report_problem(time_step=0.2), "fixed", "combined")
    # fixed ignores the cost: its moment plan is its force plan judged by the moment weights
    assert runs[3:] == (["force"] if change == "method" else ["force", "moment", "combined"])


def test_only_the_last_few_requests_are_kept(runs, monkeypatch):
    monkeypatch.setattr(planner, "WEIGHT_PLANS_KEPT", 2)
    for step in (0.2, 0.25, 0.5):
        planner.plan(report_problem(time_step=step), "fixed", "combined")
    planner.plan(report_problem(time_step=0.5), "fixed", "combined")  # kept
    planner.plan(report_problem(time_step=0.2), "fixed", "combined")  # dropped: planned again
    assert runs == ["force"] * 4


def test_request_keys_are_made_of_values():
    a, b = report_problem(), report_problem()
    assert a is not b and planner.request_key(a) == planner.request_key(b)
    moved = dataclasses.replace(a, goal=a.goal + np.array([0.0, 0.0, 1e-12]))
    assert planner.request_key(moved) != planner.request_key(a)
    assert planner.request_key(np.zeros(3)) != planner.request_key(np.zeros((3, 1)))
    with pytest.raises(TypeError):
        planner.request_key(object())
