"""Global planning: minimise the integral cost J = ∫₀ᵀ RᵀQR dt within the joint limits (the report's §9 proposal).

The redundant joints follow a rest-to-rest quintic B-spline (:mod:`.basis`);
q_n comes from exact IK on the path r(t), q̇_n and q̈_n from eqs. (19)–(20). As
v(0) = v(T) = 0 the whole arm starts and ends at rest; with
``global_zero_end_acceleration`` the base reaction itself starts and ends at
zero.

J is integrated by Gauss–Legendre quadrature on a partition at least twice as
fine as the spline's (never on the output grid, which a fine spline could
exploit between samples). The joint position, velocity, acceleration and
effort limits are constraints at every quadrature node. The nonlinear program
(:mod:`.objective`) is solved by a damped SQP method (:mod:`...solvers.sqp`):
Gauss–Newton steps far from the optimum, the exact Hessian of the Lagrangian
near it. The spline is refined, each level warm-started from the last, until
J changes by less than ``global_tolerance`` relative: from
``global_intervals`` every interval is bisected up to UNIFORM_INTERVALS, then
only those where one limit's activity switches (:class:`Level`); knots lie on
a dyadic grid in the timing law's own parameter, so dense where the path
changes fast. J is judged converged relative to max(J, CONVERGENCE_FLOOR ×
J(fixed)): a nearly reactionless optimum (J ≈ 1e-6 J(fixed)) floats at the
rounding of the cost and never converges relative to itself. Limits that
hold at the nodes but not on the output grid are moved inwards by twice the
overshoot and the last level is solved again. If no plan within the limits
is found the result is the ``fixed`` motion (q_r held), when that is within
them, with a note saying so.

Redundant joints with a speed limit and no acceleration limit get the
optimiser's default acceleration bounds (:mod:`.default_bounds`), so that
the optimum exists and the output grid resolves it; where it still does not
(:func:`...checks.grid.worst_interval`), the problem is solved once more
with their jerk bounded too. The base-wrench limits (``max_base_force``,
``max_base_moment``) and the momentum limit (``max_base_angular_momentum``)
are constraints at every node, moved in like the joint limits where the
output grid overshoots them. The ``momentum`` cost (∫|L|² dt) is J with
w₃ = 1 (:mod:`.objective`). The steps of the joint
accelerations from rest at t = 0 and back to rest after T (free end
accelerations) are declared in the plan (:func:`...plan.rest_steps`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from base_reaction_planner.core import cancellation, progress
from base_reaction_planner.core.cost import CostWeights, Objective
from base_reaction_planner.core.errors import JointLimitViolation, PlanningError
from base_reaction_planner.core.methods.integral.basis import SplineBasis
from base_reaction_planner.core.methods.integral.default_bounds import (
    OptimiserBounds,
    describe,
    optimiser_bounds,
)
from base_reaction_planner.core.methods.integral.objective import JERK, IntegralProblem
from base_reaction_planner.core.methods.integral.sensitivity import PathSensitivity
from base_reaction_planner.core.model.newton_euler import inverse_dynamics, momentum
from base_reaction_planner.core.plan import JointMotion, Plan, assemble
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.solvers.sqp import (
    EvaluationFailure,
    SQPOptions,
    SQPResult,
    solve_sqp,
)
from base_reaction_planner.core.timing.law import knot_times

QUADRATURE_POINTS = 3  # Gauss–Legendre nodes per quadrature interval (J within 5e-8 of 4 nodes on the report arm)
QUADRATURE_INTERVALS = 32  # the quadrature partition has at least this many intervals, and twice the spline's
GRID_DEPTH = 2 ** 10  # the level grid has this many points per first-level interval (ten bisections)
UNIFORM_INTERVALS = 16  # refinement bisects every interval up to this many, then only where limits switch
LIMIT_TIGHTENINGS = 4  # re-solves with limits moved in by the overshoot found on the output grid
REGULARISATION = 1e-9  # ε = this × J(fixed) × T [per (rad/s)² s]: ∫|q̇_r|² of ~1 rad/s costs ~1e-9 of J
SQP = SQPOptions(objective_tolerance=1e-7, constraint_tolerance=1e-6, max_iterations=80)  # c relative to limits
CONVERGENCE_FLOOR = 1e-3  # ΔJ between levels is judged relative to max(J, this × J(fixed))
WARM_SQP = SQPOptions(objective_tolerance=1e-7, constraint_tolerance=1e-6, max_iterations=80, damping=1e-6)


def gauss_nodes(breaks: np.ndarray, points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights, ``points`` per interval of ``breaks``."""
    x, w = np.polynomial.legendre.leggauss(points)
    lo, hi = breaks[:-1, None], breaks[1:, None]
    nodes = (lo + hi) / 2 + (hi - lo) / 2 * x[None, :]
    weights = (hi - lo) / 2 * w[None, :]
    return nodes.ravel(), weights.ravel()


@dataclass
class Level:
    """One refinement level: its NLP, the SQP result on it, and its breakpoints as indices into the
    level grid (a dyadic grid even in the timing law's own parameter, so bisection halves intervals there)."""

    nlp: IntegralProblem
    result: SQPResult
    grid_index: np.ndarray

    @property
    def value(self) -> float:
        return self.result.f

    @property
    def breaks(self) -> np.ndarray:
        return self.nlp.basis.breaks

    @property
    def intervals(self) -> int:
        return self.breaks.size - 1

    def switch_times(self) -> np.ndarray:
        """Times [s] where a limit's activity changes: between consecutive nodes (or control points) at
        which that one limit (joint, quantity, side) is active at one and not at the other."""
        nlp, mu = self.nlp, self.result.multipliers
        n = nlp.sens.t.size
        threshold = 1e-12 * max(1.0, abs(self.value))
        families = []  # (times, active) along each limit's own check points
        offset = 0
        for rows in (nlp.upper_rows, nlp.lower_rows):
            block = mu[offset:offset + n * rows.size].reshape(n, rows.size) if rows.size else np.zeros((n, 0))
            families += [(nlp.sens.t, block[:, j] > threshold) for j in range(rows.size)]
            offset += n * rows.size
        hull = nlp.hull_multipliers(mu) > threshold
        for label in np.unique(nlp.hull_labels, axis=0) if nlp.hull_labels.size else ():
            rows = np.all(nlp.hull_labels == label, axis=1)
            families.append((nlp.hull_times[rows], hull[rows]))
        wrench = nlp.wrench_multipliers(mu) > threshold
        families += [(nlp.sens.t, wrench[:, j]) for j in range(wrench.shape[1])]
        out = []
        for times, active in families:
            change = np.flatnonzero(active[1:] != active[:-1])
            out += [times[change], times[change + 1]]
        return np.concatenate(out) if out else np.zeros(0)

    def refined(self, uniform: bool) -> np.ndarray:
        """The next level's grid indices: every interval bisected (``uniform``), or only those where
        the active set of the limits changes (the switches a spline resolves slowly); all if none does."""
        breaks, index = self.breaks, self.grid_index
        marked = np.ones(breaks.size - 1, dtype=bool)
        if not uniform:
            t = self.switch_times()
            switches = np.zeros(breaks.size - 1, dtype=bool)
            switches[np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, breaks.size - 2)] = True
            if switches.any():
                marked = switches
        middles = (index[:-1] + index[1:]) // 2
        marked &= middles > index[:-1]  # the grid's resolution is the end of refinement
        return np.sort(np.concatenate([index, middles[marked]]))


def _interpolate(t_new: np.ndarray, t_old: np.ndarray, values: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(t_new, t_old, values[:, j]) for j in range(values.shape[1])])


@dataclass(frozen=True)
class LevelGrid:
    """A dyadic grid even in the timing law's own parameter; a level's breakpoints are indices into it."""

    times: np.ndarray  # [s]
    first: np.ndarray  # the first level's indices

    @classmethod
    def build(cls, problem: PlanningProblem, intervals: int) -> "LevelGrid":
        return cls(knot_times(problem.path().timing, intervals * GRID_DEPTH), np.arange(intervals + 1) * GRID_DEPTH)

    def quadrature(self, index: np.ndarray) -> np.ndarray:
        """The quadrature partition of a level: every spline interval halved (in the law's parameter),
        refined further where need be to at least QUADRATURE_INTERVALS even intervals."""
        halves = (index[:-1] + index[1:]) // 2
        uniform = np.arange(QUADRATURE_INTERVALS + 1) * ((self.times.size - 1) // QUADRATURE_INTERVALS)
        return self.times[np.unique(np.concatenate([index, halves, uniform]))]


def _level_problem(problem: PlanningProblem, weights: CostWeights, grid: LevelGrid, index: np.ndarray, q_guess,
                   margins, regularisation: float, bounds: OptimiserBounds, wrench_margins=None):
    breaks = grid.times[index]
    nodes, quadrature = gauss_nodes(grid.quadrature(index), QUADRATURE_POINTS)
    guess = None if q_guess is None else _interpolate(nodes, *q_guess)
    sensitivity = PathSensitivity(problem, nodes, guess)
    basis = SplineBasis.build(nodes, breaks, problem.settings.global_zero_end_acceleration)
    return IntegralProblem(sensitivity, basis, weights, quadrature, margins, regularisation, bounds, wrench_margins)


def _solve(nlp: IntegralProblem, starts: list[np.ndarray], exact: bool) -> SQPResult:
    """The best SQP result over the start points that can be evaluated (ranked: feasible first, then J).

    If none can, the first start's error is raised: with the first start q_r
    held still (``fixed``), that is the path's own error (say, IK failing
    where the line leaves the workspace), not the optimiser's.
    """
    best, first_error = None, None
    for x0 in starts:
        try:
            result = solve_sqp(nlp, x0, WARM_SQP if exact else SQP, exact=exact)
        except EvaluationFailure as exc:
            first_error = first_error or exc
            continue
        key = (result.violation > SQP.constraint_tolerance, result.f)
        if best is None or key < best[0]:
            best = (key, result)
    if best is None:
        raise first_error.__cause__ if isinstance(first_error.__cause__, PlanningError) else first_error
    return best[1]


def output_times(problem: PlanningProblem, breaks: np.ndarray) -> np.ndarray:
    """The output grid, plus the breakpoints and midpoints of spline intervals shorter than its spacing.

    Where refinement made the spline finer than the grid (near limit switches,
    where an acceleration turns from one bound to the other within a few
    milliseconds), the trajectory carries those extra points, so that its
    samples resolve the motion (:mod:`...checks.grid`). They are rounded to
    whole nanoseconds, the resolution of ROS time: a trajectory point's
    ``time_from_start`` is then the time its sample was taken at.
    """
    t = problem.sample_times()
    spacing = float(np.min(np.diff(t))) if t.size > 1 else problem.duration
    short = np.flatnonzero(np.diff(breaks) < spacing)
    extra = np.concatenate([breaks[short], breaks[short + 1], 0.5 * (breaks[short] + breaks[short + 1])])
    if extra.size == 0:
        return t
    extra = np.round(extra[(extra > 0.0) & (extra < t[-1])] * 1e9) / 1e9  # on whole ns: ROS time sends them exactly
    near = np.min(np.abs(extra[:, None] - t[None, :]), axis=1) < 1e-6  # within a microsecond of a sample
    return np.unique(np.concatenate([t, extra[~near]]))


def _on_grid(problem: PlanningProblem, nlp: IntegralProblem, x: np.ndarray):
    """(t, q, q̇, q̈) of the spline Θ = x on the output grid (:func:`output_times`)."""
    t = output_times(problem, nlp.basis.breaks)
    basis = SplineBasis.build(t, nlp.basis.breaks, problem.settings.global_zero_end_acceleration)
    q_nodes = nlp.node_values(x)
    sensitivity = PathSensitivity(problem, t, _interpolate(t, nlp.sens.t, q_nodes))
    theta = x.reshape(basis.size, nlp.r)
    qr, qdr, qddr = nlp.qr0 + basis.values @ theta, basis.rates @ theta, basis.accelerations @ theta
    q, frames, jac = sensitivity.positions(qr)
    qd, qdd, _ = sensitivity.resolver.rates(frames, jac, sensitivity.v, sensitivity.a, qdr, qddr)
    return t, q, qd, qdd


def _overshoot(problem: PlanningProblem, q: np.ndarray, qd: np.ndarray,
               qdd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """How far samples exceed each joint's position, velocity, acceleration and effort limits, (4, m), and the
    base-wrench and momentum limits |F₀|, |N₀|, |L|, (3,) (0 where not, and where a limit is 0: none)."""
    chain, settings = problem.chain, problem.settings
    dyn = inverse_dynamics(chain, q, qd, qdd)
    position = np.maximum(np.max(chain.lower_limits - q, axis=0), np.max(q - chain.upper_limits, axis=0))
    velocity = np.max(np.abs(qd), axis=0) - chain.velocity_limits
    acceleration = np.max(np.abs(qdd), axis=0) - chain.acceleration_limits
    effort = np.max(np.abs(dyn.joint_efforts), axis=0) - chain.effort_limits
    wrench = np.zeros(3)
    angular = momentum(chain, q, qd)[1] if settings.max_base_angular_momentum > 0.0 else None
    for i, (limit, values) in enumerate(((settings.max_base_force, dyn.base_force),
                                         (settings.max_base_moment, dyn.base_moment),
                                         (settings.max_base_angular_momentum, angular))):
        if limit > 0.0:
            wrench[i] = max(float(np.max(np.linalg.norm(values, axis=1))) - limit, 0.0)
    return np.maximum(np.vstack([position, velocity, acceleration, effort]), 0.0), wrench


def _active_limits(nlp: IntegralProblem, result: SQPResult) -> list[str]:
    """Human-readable list of the limits active at the solution (positive multipliers)."""
    names = nlp.sens.chain.joint_names
    m, n = nlp.m, nlp.sens.t.size
    quantities = {0: "position", 1: "velocity", 2: "acceleration", 3: "effort", JERK: "jerk"}
    out = {}
    mu = result.multipliers
    for offset, rows, side in ((0, nlp.upper_rows, "upper"), (n * nlp.upper_rows.size, nlp.lower_rows, "lower")):
        block = mu[offset:offset + n * rows.size].reshape(n, rows.size) if rows.size else np.zeros((n, 0))
        for column, row in enumerate(rows):
            hit = np.flatnonzero(block[:, column] > 1e-12 * max(1.0, abs(result.f)))
            if hit.size:
                quantity, joint = divmod(int(row) - 6, m)
                t = nlp.sens.t[hit]
                out[(names[joint], quantities[quantity], side)] = (t.min(), t.max())
    hull = nlp.hull_multipliers(mu)
    for k in np.flatnonzero(hull > 1e-12 * max(1.0, abs(result.f))):
        joint, quantity, sign = nlp.hull_labels[k]
        key = (names[joint], quantities[int(quantity)], "upper" if sign > 0 else "lower")
        lo, hi = out.get(key, (np.inf, -np.inf))
        out[key] = (min(lo, nlp.hull_times[k]), max(hi, nlp.hull_times[k]))
    wrench = nlp.wrench_multipliers(mu)
    for column, which in enumerate(nlp.wrench_limited):
        hit = np.flatnonzero(wrench[:, column] > 1e-12 * max(1.0, abs(result.f)))
        if hit.size:
            t = nlp.sens.t[hit]
            name = ("max_base_force |F0|", "max_base_moment |N0|", "max_base_angular_momentum |L|")[which]
            out[("base", name, "upper")] = (t.min(), t.max())
    return [f"{j} {qty} ({side}) at t = {lo:.3g}–{hi:.3g} s" for (j, qty, side), (lo, hi) in sorted(out.items())]


def optimise(problem: PlanningProblem, weights: CostWeights,
             starts: dict[str, tuple[np.ndarray, np.ndarray]] | None = None, held_start: bool = True,
             bounds: OptimiserBounds | None = None):
    """Converged optimum: (levels, converged, the level grid, why refinement stopped short).

    ``starts`` maps labels to (t, q) of other plans, extra first-level guesses
    beside the held motion (q_r = q_r0), or instead of it without ``held_start``
    (multi-start studies: benchmarks/space_arm.py). ``bounds``: the optimiser's
    own bounds (:func:`.default_bounds.optimiser_bounds` of the problem by default).

    Levels bisect every spline interval until there are UNIFORM_INTERVALS,
    then only the intervals where the set of active limits changes (see
    :meth:`Level.refined`); each level starts from the last one's spline,
    represented exactly (the breakpoints are nested).
    """
    s = problem.settings
    bounds = optimiser_bounds(problem) if bounds is None else bounds
    grid = LevelGrid.build(problem, s.global_intervals)
    grid_index = grid.first
    levels: list[Level] = []
    guess = None  # (t, q) of the last level's solution at its nodes
    regularisation = 0.0
    held = 0.0
    while True:
        cancellation.check()
        progress.report(method="global", stage="refinement level", level=len(levels) + 1,
                        intervals=int(grid_index.size - 1), cost=levels[-1].value if levels else float("nan"))
        nlp = _level_problem(problem, weights, grid, grid_index, guess, None, regularisation, bounds)
        red = nlp.sens.red
        if not levels:  # ε from J of the fixed motion (q_r held), the same on every level
            try:
                held = nlp.values(np.zeros(nlp.size))[0]
            except EvaluationFailure as exc:
                raise exc.__cause__ if isinstance(exc.__cause__, PlanningError) else exc
            regularisation = REGULARISATION * held * problem.duration
            nlp = _level_problem(problem, weights, grid, grid_index, guess, None, regularisation, bounds)
            candidates = [np.zeros(nlp.size)] if held_start or not starts else []
            for t_s, q_s in (starts or {}).values():
                offsets = _interpolate(nlp.sens.t, t_s, q_s[:, red]) - nlp.qr0
                candidates.append(nlp.basis.fit(offsets))
            result = _solve(nlp, candidates, exact=False)
        else:
            last = levels[-1]
            previous = SplineBasis.build(nlp.sens.t, last.breaks, s.global_zero_end_acceleration)
            offsets = previous.values @ last.result.x.reshape(previous.size, last.nlp.r)
            result = _solve(nlp, [nlp.basis.fit(offsets)], exact=True)
        level = Level(nlp, result, grid_index)
        if levels and result.violation > SQP.constraint_tolerance:  # the last feasible level stands
            return levels, False, grid, "the optimiser did not meet the limits at the next level"
        levels.append(level)
        guess = (nlp.sens.t, nlp.node_values(result.x))
        scale = max(abs(result.f), CONVERGENCE_FLOOR * abs(held))  # J near 0 (nearly reactionless): vs J(fixed)
        converged = len(levels) > 1 and abs(levels[-2].value - result.f) <= s.global_tolerance * scale
        grid_index = level.refined(uniform=level.intervals < UNIFORM_INTERVALS)
        if converged or result.violation > SQP.constraint_tolerance:
            return levels, converged, grid, ""
        if grid_index.size - 1 > s.global_max_intervals:
            return levels, False, grid, "global_max_intervals reached"
        if grid_index.size == level.grid_index.size:
            return levels, False, grid, "the refinement grid is exhausted"


def plan_global(problem: PlanningProblem, objective: Objective,
                starts: dict[str, tuple[np.ndarray, np.ndarray]] | None = None, held_start: bool = True) -> Plan:
    """The integral-cost optimum within the limits, rest to rest; see the module docstring (and :func:`optimise`
    for ``starts`` and ``held_start``).

    Where redundant joints run on default acceleration bounds (:mod:`.default_bounds`) and the plan is still not
    resolved by its output grid, it is solved once more with their jerk bounded as well."""
    # here, not at the top: checks/ imports the methods through the timed plans
    from base_reaction_planner.core.checks.grid import worst_interval

    started = time.perf_counter()
    bounds = optimiser_bounds(problem)
    plan = _plan_global(problem, objective, starts, held_start, bounds, started)
    if not bounds.defaults or worst_interval(plan)[1] <= 1.0:
        return plan
    first = plan.summary.cost_integral
    bounded = optimiser_bounds(problem, jerk=True)
    retry = _plan_global(problem, objective, starts, held_start, bounded, started)
    note = (f"the optimum within the default acceleration bounds (J = {first:.6g}) changes its accelerations faster "
            "than the output grid resolves: solved again with the jerk of those joints bounded too")
    return replace(retry, notes=retry.notes + (note,))


def _plan_global(problem: PlanningProblem, objective: Objective, starts, held_start: bool,
                 bounds: OptimiserBounds, started: float) -> Plan:
    chain, weights = problem.chain, objective.weights
    try:
        levels, converged, grid, stopped = optimise(problem, weights, starts, held_start, bounds)
    except EvaluationFailure as exc:
        raise JointLimitViolation(f"the global method found no motion it can evaluate: {exc}") from None
    final = levels[-1]
    nlp, result = final.nlp, final.result
    notes = []
    t, q, qd, qdd = _on_grid(problem, nlp, result.x)
    margins, wrench_margins = np.zeros((4, chain.dof)), np.zeros(3)
    for _ in range(LIMIT_TIGHTENINGS):  # limits hold at the nodes; make them hold on the output grid too
        excess, wrench_excess = _overshoot(problem, q, qd, qdd)
        if not (np.any(excess > 0.0) or np.any(wrench_excess > 0.0)) or result.violation > SQP.constraint_tolerance:
            break
        margins, wrench_margins = margins + 2.0 * excess, wrench_margins + 2.0 * wrench_excess
        nlp = _level_problem(problem, weights, grid, final.grid_index, (nlp.sens.t, nlp.node_values(result.x)),
                             margins, nlp.regularisation, bounds, wrench_margins)
        try:
            result = solve_sqp(nlp, result.x, WARM_SQP, exact=True)
        except EvaluationFailure:
            break
        t, q, qd, qdd = _on_grid(problem, nlp, result.x)
    feasible = not np.any(_overshoot(problem, q, qd, qdd)[0] > 0.0)
    evaluations = sum(level.nlp.sens.evaluations for level in levels) + nlp.sens.evaluations
    if feasible:
        bounds_note = describe(problem, bounds)
        if bounds_note:
            notes.append(bounds_note)
        refinement = ", ".join(f"{level.intervals} intervals: J = {level.value:.10g}" for level in levels)
        notes.append(f"integral cost (Gauss quadrature, {nlp.sens.t.size} nodes); spline refinement {refinement}")
        if nlp is not final.nlp:
            notes.append(f"limits that held at the nodes but not on the output grid were moved in by twice their "
                         f"overshoot there and the last level solved again: J = {result.f:.10g}")
        active = _active_limits(nlp, result)
        if active:
            notes.append("active limits: " + "; ".join(active))
        if not converged:
            notes.append(f"J not converged to {problem.settings.global_tolerance:g} relative at "
                         f"{levels[-1].intervals} spline intervals: {stopped}")
        if not result.converged:
            notes.append(f"the optimiser stopped after {result.iterations} iterations at the last level "
                         "before its convergence test; J may be slightly above the optimum")
        extra = t.size - problem.sample_times().size
        if extra:
            notes.append(f"{extra} points besides the output grid (every {problem.sample_spacing:g} s), at the "
                         f"breakpoints and midpoints of spline intervals shorter than it, the closest two "
                         f"{float(np.min(np.diff(t))):.3g} s apart: there the accelerations turn within less than "
                         "one sample period")
    else:
        zero = np.zeros(nlp.size)
        t, q, qd, qdd = _on_grid(problem, nlp, zero)
        if np.any(_overshoot(problem, q, qd, qdd)[0] > 0.0):
            raise JointLimitViolation(
                f"no rest-to-rest motion along this path found within the joint limits of {', '.join(chain.joint_names)}"
                " (neither the optimiser's nor the one with the redundant joints held)")
        notes.append("the global optimiser found no motion within the joint limits; this plan holds the redundant "
                     "joints still (the fixed method's motion)")
    return assemble(problem, "global", objective, JointMotion(t, q, qd, qdd), started, evaluations=evaluations,
                    notes=tuple(notes))
