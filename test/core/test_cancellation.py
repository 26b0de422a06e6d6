"""Cancelling a running plan (core/cancellation.py): the token, the scope, and every long loop checking it.

What is checked: outside a scope and under a live token ``check()`` does
nothing and plans are unchanged; a token cancelled from another thread
stops a running plan with ``PlanningCancelled`` (its reason the message,
code ``cancelled``); each instrumented loop (SQP iteration and its QP's
active-set iterations, refinement level, stepwise step, Hooke-Jeeves move, barrier Newton step) does check,
and no ``except PlanningError`` on the way up turns a cancellation into a
refusal (the refusal texts that run the time-optimal solver for their hint).
"""

from __future__ import annotations

import sys
import threading
import time

import numpy as np
import pytest

from base_reaction_planner.core import cancellation, planner
from base_reaction_planner.core.errors import InfeasibleTiming, PlanningCancelled, PlanningError
from helpers.planning_fixtures import report_problem
from helpers.space_arm import problem as space_arm_problem


def test_check_outside_a_scope_and_under_a_live_token_does_nothing():
    cancellation.check()
    token = cancellation.CancellationToken()
    assert cancellation.current() is None
    with cancellation.scope(token) as entered:
        assert entered is token and cancellation.current() is token
        cancellation.check()
        token.check()
    assert cancellation.current() is None and not token.cancelled and token.reason is None


def test_a_cancelled_token_raises_with_its_first_reason_and_only_inside_its_scope():
    token = cancellation.CancellationToken()
    token.cancel("node shutting down")
    token.cancel("second reason")
    assert token.cancelled and token.reason == "node shutting down"
    cancellation.check()  # not current: nothing
    with cancellation.scope(token):
        with pytest.raises(PlanningCancelled, match="^node shutting down$") as err:
            cancellation.check()
    assert isinstance(err.value, PlanningError) and err.value.code == "cancelled"
    with pytest.raises(PlanningCancelled):
        token.check()
    cancellation.check()


def test_scopes_nest_and_each_thread_has_its_own_current_token():
    outer, inner = cancellation.CancellationToken(), cancellation.CancellationToken()
    inner.cancel()
    seen = {}
    with cancellation.scope(outer):
        with cancellation.scope(inner):
            assert cancellation.current() is inner
            thread = threading.Thread(target=lambda: seen.update(other=cancellation.current()))
            thread.start()
            thread.join()
            with pytest.raises(PlanningCancelled, match=cancellation.DEFAULT_REASON):
                cancellation.check()
        assert cancellation.current() is outer
        cancellation.check()
    assert seen == {"other": None}


def test_a_plan_under_a_live_token_is_the_plan_without_one():
    problem = report_problem()
    free = planner.plan(problem, "local", "force")
    with cancellation.scope(cancellation.CancellationToken()):
        scoped = planner.plan(problem, "local", "force")
    np.testing.assert_array_equal(scoped.positions, free.positions)
    np.testing.assert_array_equal(scoped.base_force, free.base_force)


def test_a_token_cancelled_from_another_thread_stops_a_running_global_plan():
    token = cancellation.CancellationToken()
    outcome = {}
    started = threading.Event()

    def run():
        with cancellation.scope(token):
            started.set()
            try:
                planner.forget_weight_plans()  # a repeated request would reuse them: the plan must run
                planner.plan_with_baseline(space_arm_problem(), "global", "combined")
                outcome["result"] = "finished"
            except PlanningCancelled as exc:
                outcome["stopped"], outcome["result"] = time.perf_counter(), str(exc)

    worker = threading.Thread(target=run)
    worker.start()
    assert started.wait(10.0)
    time.sleep(0.3)  # the space arm's combined plan takes seconds: this is inside it
    cancelled = time.perf_counter()
    token.cancel("test: stop")
    worker.join(timeout=60.0)
    assert not worker.is_alive()
    assert outcome["result"] == "test: stop", outcome
    print(f"global plan stopped {1e3 * (outcome['stopped'] - cancelled):.1f} ms after cancel()")


def _cancel_when_called_from(monkeypatch, function: str, anywhere: bool = False) -> list:
    """Make ``cancellation.check`` raise when called by ``function`` (directly, or ``anywhere`` up the stack).

    Returns the list of the functions that called check() before it raised.
    """
    callers = []

    def check():
        frame = sys._getframe(1)
        callers.append(frame.f_code.co_name)
        while frame is not None:
            if frame.f_code.co_name == function:
                raise PlanningCancelled(f"cancelled in {function}")
            frame = frame.f_back if anywhere else None

    monkeypatch.setattr(cancellation, "check", check)
    return callers


LOOPS = [
    # (method, settings, the function whose loop checks)
    ("global", {}, "optimise"),  # the refinement levels
    ("global", {}, "solve_sqp"),  # the SQP iterations of a level
    ("global", {}, "solve_qp"),  # the active-set iterations of an SQP step's subproblem
    ("local", {}, "_optimise_steps"),  # the steps
    ("report", {"report_step_solver": "hooke_jeeves"}, "_optimise_steps"),  # the steps (each search compiled)
    ("fixed", {"timing": "optimal"}, "solve_barrier"),  # the timing law's interior-point solver
]


@pytest.mark.parametrize("method, settings, function", LOOPS, ids=[f"{m}-{f}" for m, _, f in LOOPS])
def test_every_long_loop_checks_and_the_cancellation_reaches_the_caller(monkeypatch, method, settings, function):
    callers = _cancel_when_called_from(monkeypatch, function)
    with pytest.raises(PlanningCancelled, match=f"cancelled in {function}"):
        planner.plan(report_problem(**settings), method, "force")
    assert callers[-1] == function


def test_the_direct_search_checks_on_the_numpy_path(monkeypatch):
    """Without the compiled kernels a step's Hooke–Jeeves search runs in Python and checks per iteration (the
    compiled search of a step takes milliseconds and is covered by the step loop's check)."""
    from base_reaction_planner.core.model import compiled

    monkeypatch.setenv(compiled.ENV, "0")
    callers = _cancel_when_called_from(monkeypatch, "hooke_jeeves")
    with pytest.raises(PlanningCancelled, match="cancelled in hooke_jeeves"):
        planner.plan(report_problem(report_step_solver="hooke_jeeves"), "report", "force")
    assert callers[-1] == "hooke_jeeves"


@pytest.mark.parametrize("case", ["cycloid above max_base_force", "min_peak below the lowest peak"])
def test_no_refusal_swallows_a_cancellation(monkeypatch, case):
    """A refusal runs the time-optimal solver for its "shortest duration" hint, and reports that solver's own
    failure as part of its text: a cancellation inside the hint is still a cancellation."""
    if "cycloid" in case:
        problem, hint = report_problem(max_base_force=10.0), "shortest_within_limits"
    else:
        problem, hint = report_problem(timing="min_peak", max_base_force=8.0), "_shortest_duration_text"
    with pytest.raises(InfeasibleTiming, match="time_optimal"):  # without a cancellation: the refusal
        planner.plan(problem, "fixed", "force")
    _cancel_when_called_from(monkeypatch, hint, anywhere=True)
    with pytest.raises(PlanningCancelled, match=hint):
        planner.plan(problem, "fixed", "force")
