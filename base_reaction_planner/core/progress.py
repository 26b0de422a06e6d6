"""Progress of planning, for whoever listens (the command line's progress line, the node's action feedback);
nobody by default.

The planner tells two kinds of news:

* **runs**: :func:`run` around each method run (one method, one cost case; a run inside another is part of
  the outer one) and :func:`advance` in the per-step methods after each step: a listener's ``started(method,
  cost)``, ``advanced(done, total)`` and ``finished(ok)``;
* **details**, keyword fields from the long loops, :func:`report`: a listener's ``reported(fields)``. Who
  reports what:

  * the global method, once per refinement level, before it is optimised: ``stage="refinement level"``,
    ``level`` (1, 2, ...), ``intervals`` (spline intervals), ``cost`` (J of the previous level, NaN at the first);
  * the SQP solver, once per iteration: ``stage="sqp iteration"``, ``iteration``, ``cost``;
  * the stepwise methods (``local``, ``report``), before each step: ``stage="step"``, ``step`` (1-based),
    ``steps``;
  * :func:`~base_reaction_planner.core.planner.plan_with_baseline`, before the baseline: ``stage="baseline"``.

Every detail carries ``method``, the method of the run it comes from (the outermost one), unless its reporter
names one. A listener has any of the four methods (those it lacks are not called); a plain callable
``f(fields)`` is a listener of the details only (a fresh dict per report). It is called synchronously in the planning thread, so it must be cheap (throttle,
or hand the fields to another thread) and must not raise. Listeners are context-local (:mod:`contextvars`), like
the cancellation token (:mod:`base_reaction_planner.core.cancellation`): the node's other requests, other
threads, hear nothing. Without a listener each announcement is one lookup.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

__all__ = ["Listener", "listening", "run", "advance", "report"]

Listener = Any
"""An object with any of ``started``, ``advanced``, ``finished``, ``reported``, or a callable ``f(fields)``."""


class _Details:
    """A plain callable, as a listener of the details only."""

    def __init__(self, function: Callable[[dict], None]):
        self.reported = function


_LISTENER: ContextVar[tuple[Any, int, str | None] | None] = ContextVar("base_reaction_planner_progress",
                                                                       default=None)
"""The current listener, how many runs deep the planner is, and the outermost run's method."""


def _tell(listener, name: str, *args) -> None:
    method = getattr(listener, name, None)
    if method is not None:
        method(*args)


@contextmanager
def listening(listener: Listener) -> Iterator[Listener]:
    """Tell ``listener`` about the planning done inside the ``with`` block (this thread, this context)."""
    has_methods = any(hasattr(listener, name) for name in ("started", "advanced", "finished", "reported"))
    token = _LISTENER.set((listener if has_methods else _Details(listener), 0, None))
    try:
        yield listener
    finally:
        _LISTENER.reset(token)


@contextmanager
def run(method: str, cost: str) -> Iterator[None]:
    """One method run; a run inside another (a method that hands over to another) is part of the outer one."""
    entry = _LISTENER.get()
    if entry is None:
        yield
        return
    listener, depth, outer = entry
    token = _LISTENER.set((listener, depth + 1, outer if depth else method))
    if depth == 0:
        _tell(listener, "started", method, cost)
    ok = False
    try:
        yield
        ok = True
    finally:
        _LISTENER.reset(token)
        if depth == 0:
            _tell(listener, "finished", ok)


def advance(done: int, total: int) -> None:
    """``done`` of ``total`` steps of the current run are finished (the next one, if any, starts now)."""
    entry = _LISTENER.get()
    if entry is not None:
        _tell(entry[0], "advanced", done, total)
        if done < total:
            _tell(entry[0], "reported", _with_method(entry, {"stage": "step", "step": done + 1, "steps": total}))


def report(**fields) -> None:
    """Tell the current listener, if any, what the plan is doing now (the fields above)."""
    entry = _LISTENER.get()
    if entry is not None:
        _tell(entry[0], "reported", _with_method(entry, fields))


def _with_method(entry: tuple[Any, int, str | None], fields: dict) -> dict:
    if "method" not in fields and entry[2] is not None:
        return {"method": entry[2], **fields}
    return fields
