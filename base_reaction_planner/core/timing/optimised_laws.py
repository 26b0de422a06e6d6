"""Speed laws along a fixed joint path: ``optimal``, ``min_peak`` and ``time_optimal``.

Each builds the path coefficients on a grid dense at both ends
(s_k = D(1 − cos(πk/N))/2), the discretised convex program
(:mod:`.program`), a strictly feasible start (a trapezoidal speed
profile; if that breaks a limit, a phase-I problem that minimises the largest
limit ratio), and solves it (:mod:`.barrier`).

* :func:`solve_optimal`: min ∫ wᵀ|W|² dt for the problem's duration, |s̈| ≤
  ``max_acceleration``, joint limits;
* :func:`solve_min_peak`: min max ‖W‖_w for the problem's duration, same
  limits plus the base-wrench limits;
* :func:`solve_time_optimal`: the shortest rest-to-rest motion within
  |s̈| ≤ ``max_acceleration``, the base-wrench and the joint limits.

The grid sizes trade speed for accuracy: J converges with O(1/N²), the peak
and the duration, whose limits hold at both ends of every segment, with
O(1/N) from above (docs/timing.md has the convergence study).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.cost import CostWeights
from base_reaction_planner.core.errors import (
    InfeasibleTiming,
    JointLimitViolation,
    PlanningCancelled,
    PlanningError,
)
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.barrier import BarrierResult, SolverFailure, solve_barrier
from base_reaction_planner.core.timing.coefficients import (
    PathCoefficients,
    RedundantPath,
    end_dense,
    path_coefficients,
)
from base_reaction_planner.core.timing.phase_plane_law import PhasePlaneLaw
from base_reaction_planner.core.timing.program import (
    IntegralCost,
    Limits,
    SegmentMaps,
    TimingProgram,
    build_bounds,
    wrench_bound,
)

OPTIMAL_SEGMENTS = 400
"""Grid of ``optimal``: J within about 1e-5 relative of the continuous optimum on the report's example."""
PEAK_SEGMENTS = 800
"""Grid of ``min_peak`` and ``time_optimal``: peak and T within about 5e-4 relative (first order)."""
PHASE_ONE_MARGIN = 0.02
"""Phase I stops once every limit ratio is below 1 − this."""
RTOL = 1e-9
JOINT_MARGIN = 1e-4
"""Joint limits are held this much (relative) inside, so that they also hold between the grid nodes, where
q̇ = q′(s)√β(s) and the like deviate from the nodes' values by O(Δs²) (planner.check_limits is exact)."""


class TimingSolverError(PlanningError):
    """The timing solver failed numerically (not a bad request): INTERNAL_ERROR with what happened."""


@dataclass(frozen=True)
class TimingSolution:
    """A solved timing problem: the law, what the discrete program reached, how it was solved."""

    law: PhasePlaneLaw
    kind: str  # "optimal", "min_peak" or "time_optimal"
    value: float  # J [cost units], peak ‖W‖_w, or T [s], of the discrete program
    gap: float  # optimality gap bound of the barrier method (convex case)
    newton_steps: int
    segments: int
    coefficients: PathCoefficients

    def note(self) -> str:
        what = {"optimal": "J", "min_peak": "peak", "time_optimal": "T"}[self.kind]
        return (f"timing {self.kind}: phase plane, {self.segments} segments, {what} = {self.value:.8g} "
                f"(barrier gap <= {self.gap:.2g}, {self.newton_steps} Newton steps)")


def wrench_weights(weights: CostWeights) -> np.ndarray:
    """(6,) weights of F₀ and N₀ components."""
    return np.array([weights.force] * 3 + [weights.moment] * 3, dtype=float)


def timing_limits(problem: PlanningProblem) -> Limits:
    """|s̈| ≤ max_acceleration, the settings' base-wrench limits (0: none), the chain's joint limits
    (held JOINT_MARGIN inside)."""
    s = problem.settings
    chain = problem.chain
    inside = 1.0 - JOINT_MARGIN
    return Limits(
        max_acceleration=problem.path_parameter().max_acceleration,
        max_base_force=s.max_base_force if s.max_base_force > 0.0 else np.inf,
        max_base_moment=s.max_base_moment if s.max_base_moment > 0.0 else np.inf,
        max_base_angular_momentum=s.max_base_angular_momentum if s.max_base_angular_momentum > 0.0 else np.inf,
        joint_velocity=chain.velocity_limits * inside,
        joint_acceleration=chain.acceleration_limits * inside,
        joint_effort=chain.effort_limits * inside,
        joint_names=tuple(chain.joint_names),
    )


def grid(distance: float, segments: int) -> np.ndarray:
    """Nodes s_k = D(1 − cos(πk/N))/2, k = 0 … N: dense at both ends, where s ∝ t² near rest."""
    s = distance * end_dense(np.arange(segments + 1) / segments)
    s[0], s[-1] = 0.0, distance
    return s


def trapezoid(s: np.ndarray, duration: float, acceleration: float) -> np.ndarray:
    """β(s) of the rest-to-rest trapezoidal speed profile with |s̈| = ``acceleration`` lasting ``duration``."""
    distance = s[-1]
    rise = 0.5 * (duration - np.sqrt(max(duration**2 - 4.0 * distance / acceleration, 0.0)))
    cruise = (acceleration * rise) ** 2
    return np.clip(np.minimum(np.minimum(2.0 * acceleration * s, cruise), 2.0 * acceleration * (distance - s)), 0.0,
                   None)


class _Setup:
    """Grid, coefficients, limit rows of one problem."""

    def __init__(self, problem: PlanningProblem, segments: int, redundant: RedundantPath | None):
        self.problem = problem
        self.parameter = problem.path_parameter()
        self.distance = self.parameter.length
        self.segments = segments
        self.s = grid(self.distance, segments)
        self.coef = path_coefficients(problem, self.s, redundant)
        self.zero_end = problem.settings.timing_zero_end_acceleration
        self.maps = SegmentMaps.build(np.diff(self.s), self.zero_end)
        self.limits = timing_limits(problem)
        self.bounds = build_bounds(self.coef, self.maps, self.limits)

    def law(self, beta: np.ndarray, duration: float | None = None) -> PhasePlaneLaw:
        if duration is None:
            return PhasePlaneLaw(self.s, beta, self.zero_end)
        return PhasePlaneLaw.with_duration(self.s, beta, duration, self.zero_end)


def _ratio(bounds, beta: np.ndarray) -> float:
    return max((float(b.ratios(beta).max()) for b in bounds if b.ratios(beta).size), default=0.0)


def _phase_one(setup: _Setup, beta0: np.ndarray, duration: float | None) -> tuple[np.ndarray | None, BarrierResult]:
    """A β strictly inside every limit, from β0 (on duration = T if given), or None and the best found.

    Minimises p with every limit row scaled ‖·‖² ≤ p L² (p: the largest squared ratio).
    """
    scaled = [b.with_scale("square") for b in setup.bounds]
    program = TimingProgram(setup.s, setup.maps, scaled, "peak")
    p0 = 1.05 * max((float(b.scaled_ratios(beta0).max()) for b in scaled if b.scaled_ratios(beta0).size),
                    default=0.0) + 1e-9
    result = solve_barrier(program, program.join(beta0, p0), duration, rtol=1e-10,
                      stop=lambda z: z[-1] < 1.0 - PHASE_ONE_MARGIN)
    beta, _ = program.split(result.z)
    return (beta if _ratio(setup.bounds, beta) < 1.0 else None), result


def _binding(setup: _Setup, beta: np.ndarray) -> tuple[str, bool]:
    """What limits a timing at β most: text, and whether it is a joint limit."""
    program = TimingProgram(setup.s, setup.maps, setup.bounds, "duration")
    ratio, label, owner, where = program.worst(beta)
    unit = setup.parameter.unit
    named = {"path acceleration": setup.parameter.bound,
             "base force": f"max_base_force {setup.limits.max_base_force:g} N",
             "base moment": f"max_base_moment {setup.limits.max_base_moment:g} N m",
             "base angular momentum": f"max_base_angular_momentum {setup.limits.max_base_angular_momentum:g} N m s"}
    what = named.get(label, f"{label} limit of {owner}")
    text = f"{ratio:.4g} x the {what} (at s = {where:.4g} {unit} of {setup.distance:.4g} {unit})"
    return text, label.startswith("joint")


def _refusal(setup: _Setup, beta: np.ndarray, message: str) -> PlanningError:
    """JointLimitViolation when a joint limit binds, else InfeasibleTiming; ``message`` has {binding}."""
    text, joint = _binding(setup, beta)
    error = JointLimitViolation if joint else InfeasibleTiming
    return error(message.format(binding=text))


def check_coverable(problem: PlanningProblem) -> None:
    """:class:`InfeasibleTiming` unless some rest-to-rest law covers D in T with |s̈| ≤ A (A > 4D/T²).

    Kinematic only, so it comes before the path's IK (error precedence: timing before singular path).
    """
    param = problem.path_parameter()
    d, a, duration, unit = param.length, param.max_acceleration, problem.duration, param.unit
    need = 4.0 * d / duration**2
    if need >= a:
        raise InfeasibleTiming(
            f"{param.bound} is too low to cover {d:g} {unit} in {duration:g} s with any speed law: "
            f"rest to rest needs at least 4{'D' if unit == 'm' else 'θ'}/T^2 = {need:.6g} {unit}/s^2")


def _fixed_duration_start(setup: _Setup, duration: float) -> np.ndarray:
    """A strictly feasible β of duration T, or the refusal (with the shortest duration that would do)."""
    d, a = setup.distance, setup.limits.max_acceleration
    need = 4.0 * d / duration**2
    beta0 = trapezoid(setup.s, duration, need + 0.5 * (a - need))
    if _ratio(setup.bounds, beta0) < 1.0:
        return beta0
    beta, result = _phase_one(setup, beta0, duration)
    if beta is not None:
        return beta
    best, _ = TimingProgram(setup.s, setup.maps, [], "peak").split(result.z)
    shortest = _shortest_duration_text(setup).replace("{", "{{").replace("}", "}}")
    raise _refusal(setup, best, f"no speed law of duration {duration:g} s along this path keeps within the limits: "
                                f"the best reaches {{binding}}; {shortest}")


def _shortest_duration_text(setup: _Setup) -> str:
    try:
        solution = _time_optimal(setup)
    except PlanningCancelled:
        raise
    except PlanningError as exc:
        return f"no duration meets them ({exc})"
    return f"the shortest motion within them takes {solution.law.duration:.6g} s (timing: time_optimal)"


def _free_start(setup: _Setup) -> np.ndarray:
    """A strictly feasible β of any duration: a slow trapezoid, slowed further or phase I."""
    d, a = setup.distance, setup.limits.max_acceleration
    slow = 8.0 * np.sqrt(d / a)  # 4 x the bang-bang time
    beta = trapezoid(setup.s, slow, 0.25 * a)
    for _ in range(6):
        ratio = _ratio(setup.bounds, beta)
        if ratio < 0.5:
            return beta
        beta = beta * min(0.25, 0.4 / ratio)
    if _ratio(setup.bounds, beta) < 1.0:
        return beta
    found, result = _phase_one(setup, beta, None)
    if found is not None:
        return found
    best, _ = TimingProgram(setup.s, setup.maps, [], "peak").split(result.z)
    static = np.max(np.linalg.norm(setup.coef.wrench_c[:, :3], axis=1))
    load = f"; at rest the base carries up to {static:.4g} N (gravity)" if setup.coef.has_static_load else ""
    raise _refusal(setup, best, "no motion along this path keeps within the limits at any speed: the lowest "
                                f"reachable is {{binding}}{load}")


def _run(program: TimingProgram, z0: np.ndarray, duration: float | None) -> BarrierResult:
    try:
        return solve_barrier(program, z0, duration, rtol=RTOL)
    except SolverFailure as exc:
        raise TimingSolverError(f"timing solver failed: {exc}") from None


def solve_optimal(problem: PlanningProblem, weights: CostWeights, redundant: RedundantPath | None = None,
                  segments: int = OPTIMAL_SEGMENTS) -> TimingSolution:
    """The speed law of duration T minimising ∫ wᵀ|W|² dt along the path (q_r held unless ``redundant``)."""
    check_coverable(problem)
    setup = _Setup(problem, segments, redundant)
    beta0 = _fixed_duration_start(setup, problem.duration)
    cost = IntegralCost.build(setup.coef, setup.maps, wrench_weights(weights))
    program = TimingProgram(setup.s, setup.maps, setup.bounds, "integral", cost)
    result = _run(program, program.join(beta0), problem.duration)
    beta, _ = program.split(result.z)
    return TimingSolution(setup.law(beta, problem.duration), "optimal", result.value, result.gap,
                          result.newton_steps, segments, setup.coef)


def solve_min_peak(problem: PlanningProblem, weights: CostWeights, redundant: RedundantPath | None = None,
                   segments: int = PEAK_SEGMENTS) -> TimingSolution:
    """The speed law of duration T minimising max ‖W‖_w (√(w₁|F₀|² + w₂|N₀|²)) within the limits."""
    check_coverable(problem)
    setup = _Setup(problem, segments, redundant)
    beta0 = _fixed_duration_start(setup, problem.duration)
    peak = wrench_bound(setup.coef, setup.maps, wrench_weights(weights))
    program = TimingProgram(setup.s, setup.maps, setup.bounds + [peak], "peak")
    p0 = 1.5 * float(peak.ratios(beta0).max()) + 1e-9
    result = _run(program, program.join(beta0, p0), problem.duration)
    beta, _ = program.split(result.z)
    return TimingSolution(setup.law(beta, problem.duration), "min_peak", result.value, result.gap,
                          result.newton_steps, segments, setup.coef)


def _time_optimal(setup: _Setup) -> TimingSolution:
    beta0 = _free_start(setup)
    program = TimingProgram(setup.s, setup.maps, setup.bounds, "duration")
    result = _run(program, program.join(beta0), None)
    beta, _ = program.split(result.z)
    return TimingSolution(setup.law(beta), "time_optimal", result.value, result.gap, result.newton_steps,
                          setup.segments, setup.coef)


def solve_time_optimal(problem: PlanningProblem, redundant: RedundantPath | None = None,
                       segments: int = PEAK_SEGMENTS) -> TimingSolution:
    """The shortest rest-to-rest motion along the path within |s̈|, base-wrench and joint limits."""
    return _time_optimal(_Setup(problem, segments, redundant))


def shortest_law(problem: PlanningProblem, redundant: RedundantPath | None = None) -> TimingSolution:
    """:func:`solve_time_optimal`, retried on a grid twice as fine if the solver fails on the first."""
    try:
        return solve_time_optimal(problem, redundant)
    except TimingSolverError:
        return solve_time_optimal(problem, redundant, segments=2 * PEAK_SEGMENTS)
