"""Cooperative cancellation of a running plan: a token the caller holds, checked by the long loops.

The caller plans inside :func:`scope`; any thread may cancel the token::

    from base_reaction_planner.core import cancellation

    token = cancellation.CancellationToken()
    with cancellation.scope(token):  # the plans of this thread (context) run under ``token``
        result = plan_with_baseline(problem, "global", "force")  # PlanningCancelled once cancelled
    ...
    token.cancel("node shutting down")  # from another thread; the plan stops at its next check()

The optimisers call :func:`check` once per iteration of their long loops
(an SQP iteration and an active-set iteration of its QP subproblem, a
refinement level of the global method, a step of the stepwise methods, a
Hooke–Jeeves move, a Newton step of the barrier solver of the timing laws); once the current token is
cancelled it raises :class:`~base_reaction_planner.core.errors.PlanningCancelled`
(a ``PlanningError``, ``code`` ``"cancelled"``) with the token's reason.
A cancelled plan leaves nothing behind: the core keeps no state between
plans. How soon a plan stops is the time between two checks: mostly tens of
milliseconds, at most a few hundred (building a refinement level of the
7-joint arm's global plan).

Cheap by design, so that a token per request costs nothing: creating a token
is one small object, :func:`check` a ``ContextVar`` lookup and an attribute
test (well under a microsecond, ``benchmarks/cancellation.py`` prints both);
outside any scope :func:`check` does nothing, so callers that never cancel
plan exactly as before. :meth:`CancellationToken.cancel` writes one
attribute (atomic under the GIL): no lock, safe from any thread or a signal
handler.

The current token is context-local (:mod:`contextvars`): each thread, and
each asyncio task, has its own; a thread started inside a scope does not
inherit it (the core starts none). Scopes nest: the inner token is current
inside, the outer one again after it.
"""

from __future__ import annotations

from contextvars import ContextVar

from base_reaction_planner.core.errors import PlanningCancelled

__all__ = ["CancellationToken", "PlanningCancelled", "check", "current", "scope"]

DEFAULT_REASON = "planning cancelled"


class CancellationToken:
    """Says whether, and why, the plans running under it should stop."""

    __slots__ = ("_reason",)

    def __init__(self) -> None:
        self._reason: str | None = None

    def cancel(self, reason: str = DEFAULT_REASON) -> None:
        """Ask the plans under this token to stop; the first reason given is kept. Idempotent."""
        if self._reason is None:
            self._reason = str(reason) or DEFAULT_REASON

    @property
    def cancelled(self) -> bool:
        return self._reason is not None

    @property
    def reason(self) -> str | None:
        """Why it was cancelled, or None if it was not."""
        return self._reason

    def check(self) -> None:
        """Raise :class:`PlanningCancelled` (the reason as its message) if this token is cancelled."""
        if self._reason is not None:
            raise PlanningCancelled(self._reason)

    def __repr__(self) -> str:
        return f"CancellationToken(cancelled={self._reason!r})" if self.cancelled else "CancellationToken()"


_CURRENT: ContextVar[CancellationToken | None] = ContextVar("base_reaction_planner_cancellation", default=None)


class scope:  # noqa: N801 - used as a context manager, like contextlib's
    """``with scope(token):`` makes ``token`` the current one of this context for the block."""

    __slots__ = ("_token", "_reset")

    def __init__(self, token: CancellationToken) -> None:
        self._token = token

    def __enter__(self) -> CancellationToken:
        self._reset = _CURRENT.set(self._token)
        return self._token

    def __exit__(self, *exc) -> None:
        _CURRENT.reset(self._reset)


def current() -> CancellationToken | None:
    """The token of the innermost :func:`scope` of this context, or None."""
    return _CURRENT.get()


def check() -> None:
    """Raise :class:`PlanningCancelled` if the current token is cancelled; a no-op outside any scope."""
    token = _CURRENT.get()
    if token is not None and token._reason is not None:
        raise PlanningCancelled(token._reason)
