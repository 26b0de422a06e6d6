"""Progress reports of a running plan (core/progress.py): the listener, and what the long loops tell it.

What is checked: outside ``listening`` nothing is called and plans are
unchanged; the global method reports its refinement levels in order (1, 2,
...), each with its spline intervals, the cost of the level before (NaN at the
first) equal to that level's J as the plan's notes state it, and SQP iterations
in between; the stepwise methods report every step once, in order; the baseline
is announced; listeners nest and are per thread.
"""

from __future__ import annotations

import math
import re
import threading

import numpy as np

from base_reaction_planner.core import planner, progress
from helpers.planning_fixtures import report_problem


def _record(call):
    heard = []
    with progress.listening(heard.append) as listener:
        assert listener == heard.append
        result = call()
    return heard, result


def test_outside_listening_report_does_nothing_and_plans_are_unchanged():
    progress.report(stage="anything", level=1)  # no listener: no error
    problem = report_problem()
    quiet = planner.plan(problem, "global", "force")
    heard, loud = _record(lambda: planner.plan(problem, "global", "force"))
    assert heard
    np.testing.assert_array_equal(quiet.positions, loud.positions)


def test_global_reports_its_levels_in_order_with_the_previous_level_s_cost():
    heard, plan = _record(lambda: planner.plan(report_problem(), "global", "force"))
    levels = [h for h in heard if h.get("stage") == "refinement level"]
    assert [h["level"] for h in levels] == list(range(1, len(levels) + 1))
    assert len(levels) >= 2 and all(h["method"] == "global" for h in levels)
    assert all(b["intervals"] > a["intervals"] for a, b in zip(levels, levels[1:]))
    assert math.isnan(levels[0]["cost"])
    # the plan's note lists each level's J: the cost reported at level k+1 is level k's
    noted = re.search(r"spline refinement (.*)", " ".join(plan.notes))
    assert noted, plan.notes
    values = [float(v) for v in re.findall(r"J = ([-+0-9.]+)", noted.group(1))]
    assert len(values) == len(levels)
    np.testing.assert_allclose([h["cost"] for h in levels[1:]], values[:-1], rtol=1e-9)
    intervals = [int(v) for v in re.findall(r"(\d+) intervals", noted.group(1))]
    assert [h["intervals"] for h in levels] == intervals
    sqp = [h for h in heard if h.get("stage") == "sqp iteration"]
    assert sqp and all(math.isfinite(h["cost"]) and h["iteration"] >= 1 for h in sqp)
    first_level_at = heard.index(levels[1])
    assert any(h.get("stage") == "sqp iteration" for h in heard[:first_level_at]), "SQP ran inside level 1"


def test_stepwise_methods_report_every_step_once_in_order():
    for method in ("local", "report"):
        heard, plan = _record(lambda: planner.plan(report_problem(time_step=0.25), method, "force"))
        steps = [h for h in heard if h.get("stage") == "step"]
        assert steps, method
        total = steps[0]["steps"]
        assert [h["step"] for h in steps] == list(range(1, total + 1)), method
        assert {h["method"] for h in steps} == {method}
        if method == "report":  # steps of time_step over T (local ends with one braking step instead)
            assert total == round(plan.time[-1] / 0.25), (method, total)


def test_the_baseline_is_announced():
    heard, _ = _record(lambda: planner.plan_with_baseline(report_problem(), "local", "force"))
    baseline = [i for i, h in enumerate(heard) if h.get("stage") == "baseline"]
    assert len(baseline) == 1 and heard[baseline[0]]["method"] == "fixed"
    assert any(h.get("stage") == "step" for h in heard[:baseline[0]])


def test_listeners_nest_and_each_thread_has_its_own():
    outer, inner, other = [], [], []
    with progress.listening(outer.append):
        with progress.listening(inner.append):
            progress.report(stage="inner")
            thread = threading.Thread(target=lambda: other.append(progress._LISTENER.get()))
            thread.start()
            thread.join()
        progress.report(stage="outer")
    progress.report(stage="none")
    assert inner == [{"stage": "inner"}] and outer == [{"stage": "outer"}]
    assert other == [None]
