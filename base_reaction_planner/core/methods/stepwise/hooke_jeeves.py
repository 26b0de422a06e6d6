"""Hooke & Jeeves direct search (pattern search), as the report's §6.5 uses."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from base_reaction_planner.core import cancellation


@dataclass(frozen=True)
class SearchResult:
    x: np.ndarray
    value: float
    evaluations: int


def hooke_jeeves(
    func: Callable[[np.ndarray], float],
    x0,
    initial_step: float = 0.1,
    tolerance: float = 1e-7,
    max_evaluations: int = 2000,
    shrink: float = 0.5,
) -> SearchResult:
    """Minimise ``func`` from ``x0``: exploratory moves ±step per coordinate, pattern moves
    along each success, the step halved when no move improves; stop when step < tolerance
    or when ``max_evaluations`` calls are spent (never more), returning the best point seen.
    """
    count = 0
    best = [np.array(x0, dtype=float).ravel(), np.inf]

    class Budget(Exception):
        pass

    def f(x: np.ndarray) -> float:
        nonlocal count
        if count >= max_evaluations:
            raise Budget
        count += 1
        value = float(func(x))
        if value < best[1]:
            best[0], best[1] = x.copy(), value
        return value

    def explore(x: np.ndarray, fx: float, step: float) -> tuple[np.ndarray, float]:
        x = x.copy()
        for i in range(x.size):
            for sign in (1.0, -1.0):
                trial = x.copy()
                trial[i] += sign * step
                ft = f(trial)
                if ft < fx:
                    x, fx = trial, ft
                    break
        return x, fx

    base = best[0].copy()
    try:
        f_base = f(base)
        step = float(initial_step)
        while step >= tolerance:
            cancellation.check()
            x_new, f_new = explore(base, f_base, step)
            if f_new < f_base:
                while True:
                    pattern = x_new + (x_new - base)
                    base, f_base = x_new, f_new
                    x_try, f_try = explore(pattern, f(pattern), step)
                    if f_try < f_base:
                        x_new, f_new = x_try, f_try
                    else:
                        break
            else:
                step *= shrink
    except Budget:
        pass
    return SearchResult(best[0], best[1], count)
