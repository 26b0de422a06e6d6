"""A log-barrier interior-point method for :class:`~.program.TimingProgram`, exploiting its band structure.

Minimise f(z) + μ φ(z) by Newton's method for a falling sequence of μ
(φ: −Σ log of every slack), optionally on the surface duration(β) = T. Every
term couples neighbouring nodes only, so the Hessian in β is tridiagonal; the
peak p and the duration's gradient border it. Each Newton step is one banded
Cholesky solve with a few right-hand sides and a Schur complement of size ≤ 2:
O(N) work per step.

On the duration surface the iterates stay exactly feasible: a trial point is
scaled in time, β → κβ with κ = (duration(β)/T)², which meets the constraint
exactly (the duration of κβ is duration(β)/√κ). The Newton step is taken in
the tangent space, with the Lagrangian's Hessian (the multiplier's estimate
from the last step, kept ≥ 0, times the duration's Hessian).

For a convex problem (fixed joint path, zero gravity: the duration constraint
is then equivalent to duration ≤ T) the objective at the last centring point
is within μν of the discrete optimum (ν: the barrier's degree).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.linalg import LinAlgError, solveh_banded

from base_reaction_planner.core import cancellation
from base_reaction_planner.core.timing.program import Local, TimingProgram

SHRINK = 30.0
"""μ is divided by this after each centring."""
CENTRING = 1.0
"""Intermediate centrings stop once the Newton decrement of f + μφ is below this × μ."""
ARMIJO = 1e-4
BOUNDARY_FRACTION = 0.99


class SolverFailure(RuntimeError):
    """The barrier method could not make progress (numerical trouble); callers fall back or say so."""


@dataclass(frozen=True)
class BarrierResult:
    z: np.ndarray
    value: float  # objective at z
    gap: float  # μν at the last centring: the optimality gap bound for a convex problem
    newton_steps: int
    stopped_early: bool  # ``stop`` returned True


def _solve_bordered(diag: np.ndarray, off: np.ndarray, border: np.ndarray, corner: np.ndarray,
                    r1: np.ndarray, r2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Solve [[T, B], [Bᵀ, C]] [x; y] = [r1; r2] with T tridiagonal positive definite (diag, off)."""
    n = diag.size
    band = np.zeros((2, n))
    band[0, 1:] = off
    band[1] = diag
    rhs = np.column_stack([r1, border]) if border.size else r1[:, None]
    shift = 0.0
    for _ in range(8):
        try:
            if shift:
                band[1] = diag + shift
            sol = solveh_banded(band, rhs, check_finite=False)
            break
        except (LinAlgError, ValueError):
            shift = max(shift * 100.0, 1e-12 * max(1.0, float(np.max(np.abs(diag)))))
    else:
        raise SolverFailure("the Newton system is not positive definite")
    x0 = sol[:, 0]
    if not border.size:
        return x0, np.zeros(0)
    tb = sol[:, 1:]
    schur = corner - border.T @ tb
    try:
        y = np.linalg.solve(schur, r2 - border.T @ x0)
    except LinAlgError:
        y = np.linalg.lstsq(schur, r2 - border.T @ x0, rcond=None)[0]
    return x0 - tb @ y, y


def solve_barrier(program: TimingProgram, z0: np.ndarray, duration: float | None = None, rtol: float = 1e-8,
             max_newton: int = 400, stop: Callable[[np.ndarray], bool] | None = None) -> BarrierResult:
    """Minimise the program's objective from the strictly feasible z0 (on duration = T if ``duration``).

    Stops when μν ≤ ``rtol`` × |objective| after a centring, when ``stop(z)``
    holds, or after ``max_newton`` steps (then the result says so in ``gap``).
    Raises :class:`SolverFailure` if z0 is not strictly feasible.
    """
    z = _project(program, np.asarray(z0, dtype=float).copy(), duration)
    if not program.feasible(z):
        raise SolverFailure("the start point is not strictly inside the limits")
    nu = program.barrier_degree
    f = program.objective_value(z)
    mu = max(abs(f), 1e-12) / nu
    multiplier = 0.0
    steps = 0
    while True:
        final = mu * nu <= rtol * max(abs(f), 1e-300)
        # centring at this μ: loosely (Newton decrement in units of μ) until the last μ
        loose = 0.0 if final else CENTRING * mu
        for _ in range(60):
            cancellation.check()
            if steps >= max_newton:
                return BarrierResult(z, program.objective_value(z), mu * nu, steps, False)
            local = program.objective_local(z).add(program.barrier_local(z), mu)
            value = local.value
            direction, multiplier_new, decrement = _newton(program, z, local, duration, multiplier)
            steps += 1
            if duration is not None:
                multiplier = max(multiplier_new, 0.0)
            if decrement <= max(1e-10 * max(1.0, abs(value)), loose) or decrement <= 1e-14:
                break
            z_new, ok = _line_search(program, z, direction, value, decrement, mu, duration)
            if not ok:
                break
            z = z_new
            if stop is not None and stop(z):
                return BarrierResult(z, program.objective_value(z), mu * nu, steps, True)
        f = program.objective_value(z)
        if final:
            return BarrierResult(z, f, mu * nu, steps, False)
        mu = max(mu / SHRINK, 0.5 * rtol * max(abs(f), 1e-300) / nu)


def _newton(program: TimingProgram, z: np.ndarray, local: Local, duration: float | None,
            multiplier: float) -> tuple[np.ndarray, float, float]:
    """(Newton direction, duration multiplier, Newton decrement²) at z for F = f + μφ (local)."""
    n = program.n
    diag, off = local.diag, local.off
    borders, corner, r2 = [], [], []
    if program.has_peak:
        borders.append(local.cross)
        r2.append(-local.grad_p)
    gradient_d = None
    if duration is not None:
        dur = program.duration_local(z)
        diag = diag + multiplier * dur.diag
        off = off + multiplier * dur.off
        gradient_d = dur.grad
        borders.append(gradient_d)
        r2.append(0.0)
    m = len(borders)
    border = np.column_stack(borders) if m else np.zeros((n, 0))
    corner = np.zeros((m, m))
    if program.has_peak:
        corner[0, 0] = local.pp
    x, y = _solve_bordered(diag, off, border, corner, -local.grad, np.array(r2))
    direction = x
    if program.has_peak:
        direction = np.append(x, y[0])
    lam = float(y[-1]) if duration is not None else 0.0
    grad = np.append(local.grad, local.grad_p) if program.has_peak else local.grad
    decrement = float(-grad @ direction)
    return direction, lam, max(decrement, 0.0)


def _project(program: TimingProgram, z: np.ndarray, duration: float | None) -> np.ndarray:
    if duration is None:
        return z
    beta, _ = program.split(z)
    if np.any(beta[1:-1] <= 0.0):
        return z
    kappa = (program.duration(beta) / duration) ** 2
    return program.scaled(z, kappa)


def _line_search(program: TimingProgram, z: np.ndarray, direction: np.ndarray, value: float, decrement: float,
                 mu: float, duration: float | None) -> tuple[np.ndarray, bool]:
    """Backtracking from the largest step keeping β (and p) > 0; Armijo on f + μφ (after projection)."""
    step = 1.0
    negative = direction < 0.0
    if np.any(negative):
        step = min(1.0, BOUNDARY_FRACTION * float(np.min(-z[negative] / direction[negative])))
    for _ in range(60):
        trial = _project(program, z + step * direction, duration)
        phi = program.barrier_value(trial)
        if np.isfinite(phi):
            f_trial = program.objective_value(trial) + mu * phi
            if f_trial <= value - ARMIJO * step * decrement:
                return trial, True
        step *= 0.5
    return z, False
