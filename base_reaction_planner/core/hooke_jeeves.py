"""Hooke & Jeeves direct search (pattern search), as the report's §6.5 uses."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np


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
    along each success, the step halved when no move improves, stop when step < tolerance
    or after ``max_evaluations`` calls.
    """
    count = 0

    def f(x: np.ndarray) -> float:
        nonlocal count
        count += 1
        return float(func(x))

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

    base = np.array(x0, dtype=float).ravel()
    f_base = f(base)
    step = float(initial_step)
    while step >= tolerance and count < max_evaluations:
        x_new, f_new = explore(base, f_base, step)
        if f_new < f_base:
            while count < max_evaluations:
                pattern = x_new + (x_new - base)
                base, f_base = x_new, f_new
                x_try, f_try = explore(pattern, f(pattern), step)
                if f_try < f_base:
                    x_new, f_new = x_try, f_try
                else:
                    break
        else:
            step *= shrink
    return SearchResult(base, f_base, count)
