"""Progress of a running plan: the core's long loops report, a listener the caller installs hears.

The caller plans inside :func:`listening`; the loops call :func:`report`::

    from base_reaction_planner.core import progress

    def show(fields: dict) -> None:
        print(fields)  # e.g. {'method': 'global', 'stage': 'refinement level', 'level': 2, 'intervals': 16, ...}

    with progress.listening(show):
        result = plan_with_baseline(problem, "global", "force")

What reports (keyword fields; a listener reads the ones it knows and ignores the rest):

* the global method, once per refinement level, before it is optimised:
  ``stage="refinement level"``, ``level`` (1, 2, ...), ``intervals`` (spline
  intervals), ``cost`` (J of the previous level's result, NaN at the first);
* the SQP solver, once per iteration: ``stage="sqp iteration"``, ``iteration``
  (1, 2, ...), ``cost`` (the objective at the current iterate);
* the stepwise methods (``local``, ``report``), once per step:
  ``stage="step"``, ``step`` (1-based), ``steps`` (how many);
* :func:`~base_reaction_planner.core.planner.plan_with_baseline`, before the
  baseline: ``stage="baseline"``, ``method="fixed"``.

The listener is called synchronously in the planning thread: it must be cheap
(throttle or hand the fields to another thread) and must not raise. Outside
:func:`listening` :func:`report` does nothing (a ``ContextVar`` lookup). The
listener is context-local (:mod:`contextvars`), like the cancellation token
(:mod:`base_reaction_planner.core.cancellation`): each thread, and each
asyncio task, has its own; listeners nest, the inner one is current inside.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar

__all__ = ["Listener", "listening", "report"]

Listener = Callable[[dict], None]
"""Called with the reported fields (a fresh dict per report)."""

_LISTENER: ContextVar[Listener | None] = ContextVar("base_reaction_planner_progress", default=None)


@contextmanager
def listening(listener: Listener) -> Iterator[Listener]:
    """Make ``listener`` hear the reports of this context's plans for the block."""
    reset = _LISTENER.set(listener)
    try:
        yield listener
    finally:
        _LISTENER.reset(reset)


def report(**fields) -> None:
    """Tell the current listener, if any, what the plan is doing now (the fields above)."""
    listener = _LISTENER.get()
    if listener is not None:
        listener(fields)
