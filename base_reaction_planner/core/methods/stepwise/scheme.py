"""The report's step-by-step optimisation (§6.4) and its velocity-continuous variant.

Each step [t₀, t₁] (Δt = ``time_step``) moves the redundant joints with
q̇_r = C f(τ), τ = t − t₀ (eq. 24); q_n follows from exact IK on r(t)
(eq. 18 iterated, with eq. 26 as the predictor); C minimises B = RᵀQR at the
step end t₁, the only instant the report's cost sees.

* ``report``: every coefficient of C free, as printed. The optimiser then
  chooses q̇_r afresh at each step start, so q̇_r jumps at every boundary;
  each jump is an impulse on the base that B never sees. Not executable.
* ``local``: c₀ = q̇_r(t₀⁻) (velocity continuity), the higher coefficients
  free — with the default shape degree 1, within the redundant joints'
  position, velocity and acceleration limits (:mod:`.step_limits`); in a terminal braking phase of length ``local_brake_time`` (started
  at the last step boundary at or before T − local_brake_time) the redundant
  rate decays as q̇_r(t_b)(1 − 3s² + 2s³), s = (t − t_b)/(T − t_b), so the arm
  is at rest at T with q̈_r(T) = 0.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import cached_property
from math import comb

import numpy as np

from base_reaction_planner.core import cancellation, progress
from base_reaction_planner.core.cost import CostWeights, Objective, refuse_momentum
from base_reaction_planner.core.errors import PlanningError
from base_reaction_planner.core.methods.stepwise import compiled_search, step_limits
from base_reaction_planner.core.methods.stepwise.hooke_jeeves import hooke_jeeves
from base_reaction_planner.core.methods.stepwise.piecewise import (
    Segment,
    sample_segments,
    shape_at,
)
from base_reaction_planner.core.model import compiled_resolver
from base_reaction_planner.core.model.kinematics import chain_motion
from base_reaction_planner.core.model.newton_euler import momentum
from base_reaction_planner.core.path.line import StraightLinePath
from base_reaction_planner.core.path.pose import PosePath
from base_reaction_planner.core.plan import (
    AccelerationStep,
    JointMotion,
    Jump,
    Plan,
    StepRecord,
    assemble,
    jump_at,
)
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.redundancy import Resolver

LONG_STEP = 0.05
"""A step longer than this fraction of the motion is checked against :data:`PREDICTOR_REACH` (shorter ones
move the joints far less, and the check would cost a Jacobian per step)."""

PREDICTOR_REACH = 0.2
"""[rad | m]: eq. (26)'s first-order step from q₀ is trusted up to this on every joint; a longer step (a
``time_step`` of the order of the motion, or longer) predicts from the path followed with q_r held instead."""


def _held_end(problem: PlanningProblem, path, resolver: Resolver, t0: float, t1: float, q0: np.ndarray) -> np.ndarray:
    """q at t₁ with q_r held at q₀'s, continued along the path from q₀ (on q₀'s IK branch)."""
    count = max(2, int(np.ceil((t1 - t0) / problem.sample_spacing)) + 1)
    t = np.linspace(t0, t1, count)
    red = list(resolver.split.redundant)
    return resolver.track(t, path.evaluate(t)[0], np.tile(q0[red], (count, 1)), q0)[-1]


class StepProblem:
    """B(C) at the end of one step, for a batch of candidate coefficient matrices.

    ``end``: the path's (r, v, v̇) at t₁ if already known (the step loop evaluates them for every step at once);
    ``compiled``: whether the compiled optimisers serve it (:mod:`.compiled_search`; None: ask). The ``momentum``
    cost (w₃ > 0) adds √w₃ L(t₁) to the residuals, L the arm's angular momentum about the base origin at the step
    end; the compiled optimisers, which evaluate the wrench only, do not serve it.
    """

    def __init__(self, problem: PlanningProblem, path: StraightLinePath | PosePath, resolver: Resolver, weights: CostWeights,
                 t0: float, t1: float, q0: np.ndarray, degree: int, end: tuple | None = None,
                 compiled: bool | None = None):
        self.chain = problem.chain
        self.resolver = resolver
        self.t1 = t1
        self.red = list(resolver.split.redundant)
        self.non = list(resolver.split.nonredundant)
        self.q0 = q0
        self.problem, self.path, self.t0 = problem, path, t0
        r1, v1, a1 = path.evaluate(t1) if end is None else end
        self.r1, self.v1, self.a1 = np.ravel(r1), np.ravel(v1), np.ravel(a1)
        self.big_f, self.f, self.fdot = shape_at(float(t1 - t0), int(degree))
        self.evaluations = 0
        self._last = None
        self.sqrt_w = np.sqrt([weights.force] * 3 + [weights.moment] * 3)
        self.sqrt_momentum = float(np.sqrt(weights.momentum))  # √w₃ on L at the step end
        compiled = compiled_search.enabled(resolver.dim) if compiled is None else compiled
        self.compiled = compiled and weights.wrench_only

    @cached_property
    def _predictor(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(J_n⁻¹ Δr, −J_n⁻¹ J_r, base) of eq. (26) at base = q₀; a step whose J_n⁻¹ Δr exceeds
        :data:`PREDICTOR_REACH` predicts from the end of the motion with q_r held instead (Δr = 0 there)."""
        if compiled_resolver.enabled(self.resolver.dim, self.q0):
            frames, jacs = compiled_resolver.frames_and_jacobian(self.chain, self.q0[None])
            jac = jacs[0]
        else:
            frames = chain_motion(self.chain, self.q0)
            jac = self.resolver.jacobian(frames)[0]
        jn_inv = np.linalg.inv(jac[:, self.non])
        dr = jn_inv @ self.resolver.task.error(self.r1, frames)[0]
        if np.max(np.abs(dr)) <= PREDICTOR_REACH:
            return dr, -jn_inv @ jac[:, self.red], self.q0
        held = _held_end(self.problem, self.path, self.resolver, self.t0, self.t1, self.q0)
        jac = self.resolver.jacobian(chain_motion(self.chain, held))[0]
        return np.zeros(len(self.non)), -np.linalg.inv(jac[:, self.non]) @ jac[:, self.red], held

    @property
    def dr(self) -> np.ndarray:
        """J_n⁻¹ Δr of eq. (26) at the predictor's base."""
        return self._predictor[0]

    @property
    def null(self) -> np.ndarray:
        """−J_n⁻¹ J_r of eq. (26) at the predictor's base."""
        return self._predictor[1]

    @property
    def base(self) -> np.ndarray:
        """Where eq. (26)'s predictor starts: q₀, or the held motion's end for a long step."""
        return self._predictor[2]

    @property
    def long(self) -> bool:
        """Whether the predictor starts from the held motion's end (the compiled optimisers, which predict
        from q₀, do not serve such a step); only a step longer than :data:`LONG_STEP` of the motion is checked."""
        return self.t1 - self.t0 > LONG_STEP * self.problem.duration and self.base is not self.q0

    def _motion(self, coefficients: np.ndarray):
        """(q, q̇, q̈, dynamics) at t₁ for C of shape (B, r, k+1): IK from the predictor of eq. (26), eqs. (19)–(20),
        Newton–Euler."""
        c = np.asarray(coefficients, dtype=float)
        dqr = c @ self.big_f
        qdr = c @ self.f
        qddr = c @ self.fdot
        guess = self.base[self.non] + self.dr + dqr @ self.null.T
        n = c.shape[0]
        q, qd, qdd, _, dynamics = self.resolver.complete_motion(
            np.full(n, self.t1), np.tile(self.r1, (n, 1)), np.tile(self.v1, (n, 1)), np.tile(self.a1, (n, 1)),
            self.q0[self.red] + dqr, qdr, qddr, guess)
        return q, qd, qdd, dynamics

    def end_states(self, coefficients: np.ndarray):
        """(q, q̇, q̈) at t₁ for C of shape (B, r, k+1)."""
        return self._motion(coefficients)[:3]

    def residuals(self, coefficients: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(√Q R, F₀, N₀, q at t₁) for a batch of C; ‖√Q R‖² = B.

        The last batch is remembered, so asking again for a C just evaluated
        (the optimiser's best point) costs no new evaluation.
        """
        c = np.asarray(coefficients, dtype=float)
        if self._last is not None and c.shape[0] == 1:
            last = self._last[0]
            if last.shape[0] == 1:  # the common case, one remembered C: no search
                if np.array_equal(last[0], c[0]):
                    return self._last[1:]
            else:
                hits = np.flatnonzero(np.all(last == c[0], axis=(1, 2)))
                if hits.size:
                    k = hits[:1]
                    return tuple(x[k] for x in self._last[1:])
        q, qd, _, dynamics = self._motion(c)
        self.evaluations += q.shape[0]
        force, moment = dynamics.base_force, dynamics.base_moment
        residual = np.hstack([force, moment]) * self.sqrt_w
        if self.sqrt_momentum > 0.0:
            residual = np.hstack([residual, self.sqrt_momentum * momentum(self.chain, q, qd)[1]])
        out = (residual, force, moment, q)
        self._last = (c.copy(),) + out
        return out

    def remember(self, coefficients: np.ndarray, outputs: np.ndarray, evaluations: int) -> None:
        """Take over what a compiled optimiser evaluated (:mod:`.compiled_search`): its ``evaluations`` and its
        last batch, C (B, r, k+1) with the kernels' rows [F₀, N₀, q, …] (B, 6 + 4m)."""
        m = self.chain.dof
        force, moment = outputs[:, :3], outputs[:, 3:6]
        self.evaluations += int(evaluations)
        self._last = (np.array(coefficients, dtype=float), outputs[:, :6] * self.sqrt_w, force, moment,
                      outputs[:, 6:6 + m])


class StepCoefficients:
    """Maps the optimiser's free vector x to C (B, r, k+1): all of C (``report``), or all but
    c₀ = ``fixed_rate``, the redundant rate at the step start (``local``: velocity continuity)."""

    def __init__(self, redundant: int, degree: int, fixed_rate: np.ndarray | None = None):
        self.r, self.k = redundant, degree
        self.fixed_rate = None if fixed_rate is None else np.asarray(fixed_rate, dtype=float).reshape(redundant)

    def __call__(self, x) -> np.ndarray:
        if self.fixed_rate is None:
            return np.asarray(x, dtype=float).reshape(-1, self.r, self.k + 1)
        x = np.asarray(x, dtype=float).reshape(-1, self.r, self.k)
        c0 = np.broadcast_to(self.fixed_rate[None, :, None], (x.shape[0], self.r, 1))
        return np.concatenate([c0, x], axis=2)

    def free(self, coefficients: np.ndarray) -> np.ndarray:
        """The free part of a C (r, k+1), as a start for the optimiser."""
        return (coefficients if self.fixed_rate is None else coefficients[:, 1:]).ravel()


def _reexpand(coefficients: np.ndarray, shift: float) -> np.ndarray:
    """The coefficients of the same polynomial q̇_r in τ' = τ − shift (warm start of the next step)."""
    degree = coefficients.shape[1] - 1
    out = np.zeros_like(coefficients)
    for j in range(degree + 1):
        for i in range(j, degree + 1):
            out[:, j] += coefficients[:, i] * comb(i, j) * shift ** (i - j)
    return out


def newton(step: StepProblem, build, x0: np.ndarray, max_iterations: int = 30,
           bounds: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Minimise B = ‖ρ(x)‖², ρ = √Q R at the step end, by Newton's method, within ``bounds`` on x if given.

    Each iteration evaluates the point and its central differences in one
    batch (1 + 2p states for p free coefficients), giving J = ∂ρ/∂x and the
    diagonal second derivatives ρ''; the Hessian is JᵀJ + diag(Σ ρ ρ''),
    exact for p = 1 (the ``local`` default), the least-norm Gauss–Newton step
    when that is not positive definite (e.g. fewer residuals than coefficients). A step that does not lower B,
    or where the path cannot be followed (IK fails: a planning error), is halved back towards the best point.
    With bounds the step is projected onto them, coefficients held at a bound the gradient pushes against
    (projected Newton). Once the model predicts a relative decrease below 1e-7, the next Newton point is
    within rounding of the minimum and is only checked, not differentiated again.
    """
    lo, hi = bounds if bounds is not None else (np.full(x0.size, -np.inf), np.full(x0.size, np.inf))
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    best_x, best_cost, predicted = x.copy(), np.inf, np.inf
    p = x.size
    for _ in range(max_iterations):
        h = 1e-4 * np.maximum(1.0, np.abs(x))
        batch = np.vstack([x, x + np.diag(h), x - np.diag(h)])
        try:
            res = step.residuals(build(batch))[0]
            cost = float(res[0] @ res[0])
        except PlanningError:
            if not np.isfinite(best_cost):  # the start itself cannot be followed
                raise
            cost = np.inf
        if cost >= best_cost:
            if predicted <= 1e-10 * best_cost:  # no real decrease was left: rounding
                break
            x = best_x + 0.5 * (x - best_x)
            predicted /= 4.0
            continue
        best_x, best_cost = x.copy(), cost
        plus, minus = res[1 : 1 + p], res[1 + p :]
        jac = ((plus - minus) / (2.0 * h[:, None])).T
        curvature = ((plus - 2.0 * res[0] + minus) / (h[:, None] ** 2)) @ res[0]
        hessian = jac.T @ jac + np.diag(curvature)
        grad = jac.T @ res[0]
        held = ((x <= lo) & (grad > 0.0)) | ((x >= hi) & (grad < 0.0))
        free = np.flatnonzero(~held)
        dx = np.zeros(p)
        if free.size:
            sub = hessian[np.ix_(free, free)]
            try:
                np.linalg.cholesky(sub)
                dx[free] = -np.linalg.solve(sub, grad[free])
            except np.linalg.LinAlgError:  # not positive definite: the least-norm Gauss–Newton step
                dx[free] = np.linalg.lstsq(jac[:, free], -res[0], rcond=None)[0]
        dx = np.clip(x + dx, lo, hi) - x
        predicted = -float(grad @ dx)  # B(x) − B(x + dx) for the quadratic model
        if predicted <= 1e-13 * cost:
            break
        x = x + dx
        if predicted <= 1e-7 * cost:  # quadratic convergence: this step lands within rounding of the minimum
            try:
                res = step.residuals(build(x[None]))[0][0]
            except PlanningError:
                return best_x
            return x if float(res @ res) <= best_cost else best_x
    return best_x


def minimise_step(step: StepProblem, build, x0: np.ndarray, solver: str, options,
                  bounds: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """The free coefficients that minimise B at the step end, by ``solver`` ("newton" or "hooke_jeeves"),
    within ``bounds`` if given (Hooke–Jeeves: B at the point projected onto them)."""
    if x0.size == 0:
        return x0
    if step.compiled and not step.long:
        if solver == "newton":
            x = compiled_search.newton(step, build, x0, bounds=bounds)
        else:
            x = compiled_search.hooke_jeeves(step, build, x0, options, bounds)
        if x is not None:
            return x
    if solver == "newton":
        return newton(step, build, x0, bounds=bounds)

    def project(x):
        return x if bounds is None else np.clip(x, *bounds)

    def objective(x):
        res = step.residuals(build(project(x)[None]))[0][0]
        return float(res @ res)

    return project(hooke_jeeves(objective, project(x0), options.initial_step, options.tolerance,
                                options.max_evaluations).x)


def _sample(problem: PlanningProblem, path: StraightLinePath | PosePath, resolver: Resolver, segments: list[Segment],
            knot_t: np.ndarray, knot_q: np.ndarray):
    """(t, q, q̇, q̈, the frames of q, the dynamics, the targets r(t)) on the output grid from the redundant
    segments and the step-end knots."""
    t = problem.sample_times()
    qr, qdr, qddr = sample_segments(segments, t)
    r, v, a = path.evaluate(t)
    non = list(resolver.split.nonredundant)
    guess = np.column_stack([np.interp(t, knot_t, knot_q[:, j]) for j in non])
    try:
        q, qd, qdd, frames, dynamics = resolver.complete_motion(t, r, v, a, qr, qdr, qddr, guess)
        left = np.max(np.abs(q[:, non] - guess)) > 0.1  # Newton left the branch of the knots
    except PlanningError:  # or found nothing from them (knots far apart: a time_step as long as the motion)
        left = True
    if left:  # continue from q₀
        q = resolver.track(t, r, qr, problem.start_positions)
        qd, qdd, frames, dynamics = resolver.motion(q, v, a, qdr, qddr)
    return t, q, qd, qdd, frames, dynamics, r


def acceleration_steps(problem: PlanningProblem, path: StraightLinePath, resolver: Resolver,
                       segments: list[Segment], knot_q: list[np.ndarray]) -> tuple[AccelerationStep, ...]:
    """The q̈ steps at the boundaries between velocity-continuous segments (``local``).

    q̇_r is continuous there but q̈_r = C ḟ is not; q̈_n follows by eq. (20) on
    either side, and so does the base wrench. Every boundary at once: both sides of each in one batch.
    """
    count = len(segments) - 1
    if count < 1:
        return ()
    t_b = np.array([seg.start for seg in segments[1:]])
    q = np.asarray(knot_q[1:len(segments)], dtype=float).reshape(count, -1)
    _, v, a = path.evaluate(t_b)
    ends = [seg.end_state() for seg in segments[:-1]]
    qdr = np.array([end[1] for end in ends])
    before_r = np.array([end[2] for end in ends])
    after_r = np.array([seg.start_rates()[1] for seg in segments[1:]])
    twice = np.concatenate
    _, qdd, _, dynamics = resolver.motion(twice([q, q]), twice([v, v]), twice([a, a]), twice([qdr, qdr]),
                                          twice([before_r, after_r]))
    before, after = qdd[:count], qdd[count:]
    scale = np.maximum(1.0, np.maximum(np.max(np.abs(before), axis=1), np.max(np.abs(after), axis=1)))
    steps = np.max(np.abs(after - before), axis=1) > 1e-12 * scale
    force, moment = dynamics.base_force, dynamics.base_moment
    return tuple(AccelerationStep(float(t_b[j]), before[j], after[j], force[j], force[count + j], moment[j],
                                  moment[count + j]) for j in np.flatnonzero(steps))


def step_boundaries(problem: PlanningProblem, continuous: bool) -> tuple[np.ndarray, float]:
    """(the step boundaries 0 = t₀ < … = T, the braking phase's start t_b (T without one)).

    Steps of ``time_step``; ``local`` (``continuous``) brakes from the last
    boundary at or before T − ``local_brake_time``. A step longer than the
    motion is one step; a zero-length last step is dropped.
    """
    settings = problem.settings
    duration, dt = problem.duration, settings.time_step
    if continuous:
        brake_start = np.floor(max(duration - settings.local_brake_time, 0.0) / dt + 1e-9) * dt
    else:
        brake_start = duration
    boundaries = list(np.arange(0.0, brake_start - 1e-9 * duration, dt)) + [brake_start]
    if brake_start < duration - 1e-12:
        boundaries.append(duration)
    boundaries = np.array(boundaries)
    if boundaries[-2] >= boundaries[-1] - 1e-12:  # a zero-length last step
        boundaries = np.delete(boundaries, -2)
    return boundaries, float(brake_start)


def _braking_coefficients(rate: np.ndarray, length: float) -> np.ndarray:
    """q̇_r(t_b)(1 − 3s² + 2s³), s = τ/L, as coefficients of [1, τ, τ², τ³]: at rest at T with q̈_r(T) = 0."""
    c = np.zeros((rate.size, 4))
    c[:, 0] = rate
    c[:, 2] = -3.0 * rate / length**2
    c[:, 3] = 2.0 * rate / length**3
    return c


@dataclass
class _Steps:
    """What the step loop found: the redundant segments, the configurations at the step ends, the record."""

    segments: list[Segment]
    knot_t: list[float]
    knot_q: list[np.ndarray]
    record_t: list[float] = field(default_factory=list)
    record_force: list[np.ndarray] = field(default_factory=list)
    record_moment: list[np.ndarray] = field(default_factory=list)
    record_evaluations: list[int] = field(default_factory=list)

    @property
    def evaluations(self) -> int:
        return int(sum(self.record_evaluations))

    def record(self) -> StepRecord:
        return StepRecord(np.array(self.record_t), np.array(self.record_force).reshape(-1, 3),
                          np.array(self.record_moment).reshape(-1, 3), np.array(self.record_evaluations, dtype=int))


def _optimise_steps(problem: PlanningProblem, path, resolver: Resolver, weights: CostWeights, method: str,
                    boundaries: np.ndarray, brake_start: float) -> _Steps:
    """Every step in turn: C minimising B at the step end (``local``: c₀ held, within the limits), then the
    braking phase (``local``)."""
    settings = problem.settings
    red = list(resolver.split.redundant)
    r_count, degree = len(red), settings.shape_degree
    continuous = method == "local"
    solver = settings.report_step_solver if method == "report" else settings.step_solver
    chain = problem.chain
    limits = step_limits.moved_inside(chain.lower_limits[red], chain.upper_limits[red], chain.velocity_limits[red],
                                      chain.acceleration_limits[red])  # once for every step's bounds
    q = problem.start_positions.copy()
    qdr_prev = np.zeros(r_count)
    coeffs = np.zeros((r_count, degree + 1))
    out = _Steps([], [0.0], [q.copy()])
    ends = list(zip(*path.evaluate(boundaries[1:])))  # the path at every step end, in one batch
    count = boundaries.size - 1
    red_index = np.array(red, dtype=np.int64)
    compiled = compiled_search.enabled(resolver.dim)
    bounds_of = compiled_search.bounds_within if compiled else step_limits.bounds_within
    for j, (t0, t1) in enumerate(zip(boundaries[:-1], boundaries[1:])):
        cancellation.check()
        progress.advance(j, count)
        end = ends[j]
        if continuous and t0 >= brake_start - 1e-12:
            c = _braking_coefficients(qdr_prev, t1 - t0)
            step = StepProblem(problem, path, resolver, weights, t0, t1, q, 3, end, compiled)
            q1 = step.end_states(c[None])[0][0]
            out.segments.append(Segment(t0, t1, q[red_index], c))
            out.knot_t.append(t1)
            out.knot_q.append(q1)
            q = q1
            continue
        step = StepProblem(problem, path, resolver, weights, t0, t1, q, degree, end, compiled)
        if continuous:
            build = StepCoefficients(r_count, degree, qdr_prev)
            free0 = build.free(coeffs)
        else:
            build = StepCoefficients(r_count, degree)
            free0 = build.free(_reexpand(coeffs, t0 - out.segments[-1].start) if out.segments else coeffs)
        bounds = None
        if continuous and degree == 1:  # the redundant joints' limits hold on every step and in the braking
            bounds = bounds_of(q[red_index], qdr_prev, t1 - t0, brake_start - t1, problem.duration - brake_start, *limits)
        x = minimise_step(step, build, free0, solver, settings.hooke_jeeves, bounds)
        if bounds is not None:  # Newton's x + (clip(x + dx) − x) can round one ulp past a bound it stopped on
            x = np.clip(x, *bounds)
        c = build(np.asarray(x)[None])[0]
        _, force, moment, q_end = step.residuals(c[None])
        q1 = q_end[0]
        out.segments.append(Segment(t0, t1, q[red_index], c))
        out.record_t.append(t1)
        out.record_force.append(force[0])
        out.record_moment.append(moment[0])
        out.record_evaluations.append(step.evaluations)
        coeffs = c
        qdr_prev = c @ step.f  # q̇_r at the step end (the segment's end state)
        out.knot_t.append(t1)
        out.knot_q.append(q1)
        q = q1
    progress.advance(count, count)
    return out


def _report_jumps(problem: PlanningProblem, path, resolver: Resolver, steps: _Steps, boundaries: np.ndarray,
                  end_velocity: np.ndarray) -> list[Jump]:
    """``report``'s velocity jumps: at each step start (the start included) and the stop at T, every boundary
    in one batch."""
    segments, knot_q = steps.segments, steps.knot_q
    r_count = len(resolver.split.redundant)
    jumps = []
    if segments:
        count = len(segments)
        t_j = np.array([seg.start for seg in segments])
        q_j = np.asarray(knot_q[:count], dtype=float).reshape(count, -1)
        v_at = path.evaluate(boundaries[:-1])[1][:count]
        before_r = np.array([np.zeros(r_count)] + [seg.end_state()[1] for seg in segments[:-1]])
        after_r = np.array([seg.start_rates()[0] for seg in segments])
        before = resolver.velocities(q_j, v_at, before_r)
        after = resolver.velocities(q_j, v_at, after_r)
        jumped = np.flatnonzero(np.max(np.abs(after - before), axis=1) > 1e-12)
        if jumped.size:
            p0, l0 = momentum(problem.chain, q_j[jumped], before[jumped])
            p1, l1 = momentum(problem.chain, q_j[jumped], after[jumped])
            jumps = [Jump(float(t_j[j]), before[j].copy(), after[j].copy(), -(p1[i] - p0[i]), -(l1[i] - l0[i]))
                     for i, j in enumerate(jumped)]
    if segments and np.max(np.abs(segments[-1].end_state()[1])) > 0.0:
        jumps.append(jump_at(problem, problem.duration, np.array(knot_q[-1]), end_velocity,
                             np.zeros_like(end_velocity)))
    return jumps


def _acceleration_step_note(steps_q: tuple[AccelerationStep, ...]) -> str:
    largest = max(steps_q, key=lambda s: s.size)
    force_step = max(float(np.linalg.norm(s.force_after - s.force_before)) for s in steps_q)
    return (f"joint accelerations step at {len(steps_q)} step boundaries (velocities are continuous): largest "
            f"step {largest.size:.4g} rad/s^2 (m/s^2 for a prismatic joint) at t = {largest.time:.4g} s, largest "
            f"base-force step {force_step:.4g} N; a trajectory point at a boundary carries the value just after it, "
            "for the accelerations and the base wrench alike")


def plan_stepwise(problem: PlanningProblem, objective: Objective, method: str) -> Plan:
    """Plan with the per-step scheme; ``method`` is ``"report"`` or ``"local"``."""
    if method == "report":
        refuse_momentum(objective.weights, "method 'report'",
                        "with every coefficient of C free, |L|² at a step's end depends on that end's position and "
                        "velocity alone, and the search drifts the redundant joints until the line leaves the "
                        "workspace")
    elif problem.settings.shape_degree > 2:
        refuse_momentum(objective.weights, f"method 'local' with shape_degree {problem.settings.shape_degree}",
                        "L at a step's end fixes two of each joint's free coefficients, not more")
    started = time.perf_counter()
    path = problem.path()
    resolver = problem.resolver()
    continuous = method == "local"
    boundaries, brake_start = step_boundaries(problem, continuous)
    steps = _optimise_steps(problem, path, resolver, objective.weights, method, boundaries, brake_start)
    t, qs, qd, qdd, frames, dynamics, targets = _sample(problem, path, resolver, steps.segments,
                                                         np.array(steps.knot_t), np.array(steps.knot_q))
    jumps, notes = [], []
    steps_q = acceleration_steps(problem, path, resolver, steps.segments, steps.knot_q)
    if not continuous:
        jumps = _report_jumps(problem, path, resolver, steps, boundaries, qd[-1])
        notes.append(
            f"not executable: the redundant joint velocity jumps at {len(jumps)} instants (step boundaries, "
            "the start, and the stop at T); each jump is an impulse on the base listed in `jumps`"
        )
        jump_times = [j.time for j in jumps]
        steps_q = tuple(s for s in steps_q if min(abs(s.time - t_j) for t_j in jump_times) > 1e-9)  # q̇ continuous
    else:
        notes.append(f"velocity-continuous; braking phase from t = {brake_start:.4g} s brings the arm to rest at T")
        if brake_start <= 0.0:
            notes.append(f"time_step {problem.settings.time_step:g} s leaves no optimisation step before the braking "
                         f"phase (T = {problem.duration:g} s, local_brake_time {problem.settings.local_brake_time:g} "
                         "s): the redundant joints stay still, the fixed method's motion")
        if steps_q:
            notes.append(_acceleration_step_note(steps_q))
    return assemble(problem, method, objective, JointMotion(t, qs, qd, qdd), started, evaluations=steps.evaluations,
                    jumps=tuple(jumps), steps=steps.record(), executable=continuous, notes=tuple(notes),
                    acceleration_steps=steps_q, frames=frames, dynamics=dynamics, targets=targets)


def plan_report(problem: PlanningProblem, objective: Objective) -> Plan:
    """``report``: the report's scheme as printed (every coefficient free per step; not executable)."""
    return plan_stepwise(problem, objective, "report")


def plan_local(problem: PlanningProblem, objective: Objective) -> Plan:
    """``local``: velocity-continuous steps within the redundant joints' limits, then a braking phase."""
    return plan_stepwise(problem, objective, "local")
