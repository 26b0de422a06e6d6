"""The command line's progress line: which run (method and cost case) is planning, for how long, how long is left.

A :class:`ProgressLine` listens to the planner (:mod:`base_reaction_planner.core.progress`) and keeps one
line on a terminal up to date: ``[k/n] method cost``, the steps done of a per-step method, the time spent
and an estimate of the time left (steps: the mean time per step so far; other methods: the mean of their
earlier cost cases). A finished run leaves its line, with the time it took. The command line uses it only
when stderr is a terminal, and not with ``-q``.
"""

from __future__ import annotations

import time
from typing import Callable, TextIO


def _seconds(value: float) -> str:
    if value < 60.0:
        return f"{value:.1f} s"
    minutes, seconds = divmod(int(round(value)), 60)
    return f"{minutes} min {seconds:02d} s"


class ProgressLine:
    """One live status line on ``stream`` for ``runs`` method runs (the count is only a label)."""

    def __init__(self, stream: TextIO, runs: int, prefix: str = "", clock: Callable[[], float] = time.monotonic,
                 interval: float = 0.2):
        self.stream, self.runs, self.prefix, self.clock, self.interval = stream, runs, prefix, clock, interval
        self.index = 0
        self.label = ""
        self.started_at = 0.0
        self.drawn_at = -float("inf")
        self.durations: dict[str, list[float]] = {}  # method -> seconds of its finished runs
        self.method = ""
        self.width = 0

    def _draw(self, text: str, final: bool = False) -> None:
        line = f"{self.prefix}{text}"
        pad = max(0, self.width - len(line))
        self.stream.write("\r" + line + " " * pad + ("\n" if final else ""))
        self.stream.flush()
        self.width = 0 if final else len(line)
        self.drawn_at = self.clock()

    def note(self, text: str) -> None:
        """A line of its own (e.g. "drawing figures ...")."""
        self._draw(text, final=True)

    def started(self, method: str, cost: str) -> None:
        self.index += 1
        self.method = method
        self.label = f"[{self.index}/{max(self.runs, self.index)}] {method} {cost}"
        self.started_at = self.clock()
        earlier = self.durations.get(method)
        guess = f": about {_seconds(sum(earlier) / len(earlier))} (as its other cases)" if earlier else " ..."
        self._draw(f"{self.label}{guess}")

    def advanced(self, done: int, total: int) -> None:
        now = self.clock()
        if now - self.drawn_at < self.interval and done < total:
            return
        spent = now - self.started_at
        text = f"{self.label}: step {done}/{total}, {_seconds(spent)}"
        if done > 0:
            text += f", about {_seconds(spent / done * (total - done))} left"
        self._draw(text)

    def finished(self, ok: bool) -> None:
        spent = self.clock() - self.started_at
        if ok:
            self.durations.setdefault(self.method, []).append(spent)
        self._draw(f"{self.label}: {_seconds(spent)}{'' if ok else ', failed'}", final=True)
