"""Progress of planning, for whoever listens (the command line's progress line); nobody by default.

The planner announces each method run (one method, one cost case) and the per-step methods each step they
finish; a listener installed with :func:`listening` hears them in the same thread (a context variable: the
node's requests, other threads, hear nothing). Without a listener each announcement is one lookup.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Protocol


class Listener(Protocol):
    """What is told: a run starts, it advances (``done`` of ``total`` steps), it ends (``ok``: with a plan)."""

    def started(self, method: str, cost: str) -> None: ...

    def advanced(self, done: int, total: int) -> None: ...

    def finished(self, ok: bool) -> None: ...


_listener: ContextVar[tuple[Listener, int] | None] = ContextVar("planning_progress", default=None)


@contextmanager
def listening(listener: Listener) -> Iterator[Listener]:
    """Tell ``listener`` about the planning done inside the ``with`` block (this thread, this context)."""
    token = _listener.set((listener, 0))
    try:
        yield listener
    finally:
        _listener.reset(token)


@contextmanager
def run(method: str, cost: str) -> Iterator[None]:
    """One method run; a run inside another (a method that hands over to another) is part of the outer one."""
    entry = _listener.get()
    if entry is None:
        yield
        return
    listener, depth = entry
    token = _listener.set((listener, depth + 1))
    if depth == 0:
        listener.started(method, cost)
    ok = False
    try:
        yield
        ok = True
    finally:
        _listener.reset(token)
        if depth == 0:
            listener.finished(ok)


def advance(done: int, total: int) -> None:
    """``done`` of ``total`` steps of the current run are finished."""
    entry = _listener.get()
    if entry is not None:
        entry[0].advanced(done, total)
