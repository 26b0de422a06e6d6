"""Global planning: minimise the integral cost J = ∫₀ᵀ RᵀQR dt (the report's §9 proposal).

The redundant joints follow q_r(t) = q_r(0) + Φ(t) Θ, a clamped quintic
B-spline whose control points are restricted (null space of the end
conditions) so that q̇_r(0) = q̇_r(T) = 0 and, with
``global_zero_end_acceleration``, q̈_r(0) = q̈_r(T) = 0 too. q_n comes from
exact IK on the same path r(t), q̇_n and q̈_n from eqs. (19)–(20); as
v(0) = v(T) = 0 (and v̇(0) = v̇(T) = 0 for the cycloid) the whole arm starts
and ends at rest, and with zero end accelerations the base reaction itself
starts and ends at zero.

J is integrated by Gauss–Legendre quadrature on a partition at least twice
as fine as the spline's, the same on every refinement level (the output
grid is not used: a fine spline could alias between its samples). J is a
sum of squares, minimised by trust-region Gauss–Newton
(``scipy.optimize.least_squares``) with an exact Jacobian: per node, R
depends on (q_r, q̇_r, q̈_r) only; it is affine in q̈_r and quadratic in
q̇_r, so unit differences in those are exact, and ∂R/∂q_r is a complex step
along the IK tangent. The spline is refined (``global_intervals``, doubled;
knots even in the cycloid parameter p, so dense where the path changes
fast) until J changes by less than ``global_tolerance`` relative. Joint
limits, when the unconstrained optimum violates them, are constraints at
every node (SLSQP), moved inwards by the overshoot until they also hold on
the output grid.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline
from scipy.linalg import null_space
from scipy.optimize import least_squares, minimize

from ..cost import CostWeights
from ..errors import JointLimitViolation, PlanningError
from ..model.kinematics import chain_motion, jacobian_of_motion
from ..model.newton_euler import base_wrench
from ..plan import Plan, assemble
from ..problem import PlanningProblem
from ..path.timing import knot_times

SPLINE_DEGREE = 5
COMPLEX_STEP = 1e-30  # complex-step size for ∂/∂q_r [rad or m]
QUADRATURE_POINTS = 4  # Gauss–Legendre nodes per spline interval
QUADRATURE_INTERVALS = 32  # quadrature partition (at least twice the spline's), the same for every level
LIMIT_TIGHTENINGS = 4
GAUSS_NEWTON_FTOL = 1e-8  # Gauss–Newton stops once a step gains less than this, relative  # at most this many re-solves with limits moved in by the overshoot between nodes


@dataclass(frozen=True)
class SplineBasis:
    """Φ, Φ̇, Φ̈ at the sample times: (N, n_free) maps from the free parameters to q_r − q_r(0)."""

    values: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    intervals: int

    @classmethod
    def build(cls, t: np.ndarray, breaks: np.ndarray, zero_end_acceleration: bool) -> "SplineBasis":
        """Basis on the breakpoints ``breaks`` (0 = t₀ < … < t_K = T)."""
        p = SPLINE_DEGREE
        duration = float(breaks[-1])
        intervals = breaks.size - 1
        inner = breaks[1:-1]
        knots = np.concatenate([np.zeros(p + 1), inner, np.full(p + 1, duration)])
        n = intervals + p
        spline = BSpline(knots, np.eye(n), p, extrapolate=False)
        d1, d2 = spline.derivative(1), spline.derivative(2)
        ends = np.array([0.0, duration])
        rows = [spline(ends[:1]), d1(ends)]
        if zero_end_acceleration:
            rows.append(d2(ends))
        basis = null_space(np.vstack(rows))
        t = np.clip(t, 0.0, duration)  # the last breakpoint may round below T: no NaN from extrapolate=False there
        return cls(spline(t) @ basis, d1(t) @ basis, d2(t) @ basis, intervals)

    @property
    def size(self) -> int:
        return self.values.shape[1]


class PathEvaluator:
    """Joint motion, base wrench and their sensitivities on the sample grid, for given q_r(t)."""

    def __init__(self, problem: PlanningProblem, t: np.ndarray, q_guess: np.ndarray | None = None):
        self.problem = problem
        self.chain = problem.chain
        self.t = t
        path = problem.path()
        self.timing = path.timing
        self.r, self.v, self.a = path.evaluate(t)
        self.resolver = problem.resolver()
        self.red = list(self.resolver.split.redundant)
        self.non = list(self.resolver.split.nonredundant)
        self.q_last: np.ndarray | None = q_guess
        self.evaluations = 0

    def positions(self, qr: np.ndarray) -> np.ndarray:
        """q (N, m) on the path with q_r given; warm-started from the last solution."""
        if self.q_last is not None:
            try:
                q = self.resolver.solve_positions(self.t, self.r, qr, self.q_last[:, self.non])
                if np.max(np.abs(q[:, self.non] - self.q_last[:, self.non])) < 0.5:
                    self.q_last = q
                    return q
            except PlanningError:
                pass
        q = self.resolver.track(self.t, self.r, qr, self.problem.start_positions)
        self.q_last = q
        return q

    def motion(self, qr: np.ndarray, qdr: np.ndarray, qddr: np.ndarray):
        """(q, q̇, q̈) on the sample grid for the redundant joints' motion."""
        q = self.positions(qr)
        qd = self.resolver.velocities(q, self.v, qdr)
        return q, qd, self.resolver.accelerations(q, qd, self.a, qddr)

    def outputs(self, q, qd, qdd) -> np.ndarray:
        """[F₀, N₀, q, q̇] per row, shape (rows, 6 + 2m)."""
        self.evaluations += q.shape[0]
        force, moment = base_wrench(self.chain, q, qd, qdd)
        return np.hstack([force, moment, q, qd])

    def linearise(self, qr, qdr, qddr):
        """Outputs y (N, k) and per-sample ∂y/∂q_r, ∂y/∂q̇_r, ∂y/∂q̈_r, each (N, k, r).

        ∂/∂q_r is a complex step along the IK tangent [−J_n⁻¹ J_r; I] (q_n
        follows q_r on the path), exact to rounding; ∂/∂q̇_r and ∂/∂q̈_r are
        differences of unit steps, exact because y is quadratic in q̇_r and
        affine in q̈_r.
        """
        n, r = qr.shape
        q = self.positions(qr)
        tangent = self._null_direction(q)  # (N, n_non, r): ∂q_n/∂q_r = −J_n⁻¹ J_r
        eye = np.eye(r)
        blocks_qdr = [qdr] + [qdr + sign * eye[i] for i in range(r) for sign in (1.0, -1.0)] + [qdr] * r
        blocks_qddr = [qddr] * (1 + 2 * r) + [qddr + eye[i] for i in range(r)]
        count = len(blocks_qdr)
        real_q = np.tile(q, (count, 1))
        qd = self.resolver.velocities(real_q, np.tile(self.v, (count, 1)), np.vstack(blocks_qdr))
        qdd = self.resolver.accelerations(real_q, qd, np.tile(self.a, (count, 1)), np.vstack(blocks_qddr))
        y = self.outputs(real_q, qd, qdd).reshape(count, n, -1)
        stepped = np.tile(q.astype(complex), (r, 1)).reshape(r, n, -1)
        for i in range(r):
            stepped[i][:, self.red[i]] += 1j * COMPLEX_STEP
            stepped[i][:, self.non] += 1j * COMPLEX_STEP * tangent[:, :, i]
        stepped = stepped.reshape(r * n, -1)
        qd_c = self.resolver.velocities(stepped, np.tile(self.v, (r, 1)), np.tile(qdr, (r, 1)))
        qdd_c = self.resolver.accelerations(stepped, qd_c, np.tile(self.a, (r, 1)), np.tile(qddr, (r, 1)))
        y_c = self.outputs(stepped, qd_c, qdd_c).reshape(r, n, -1)
        base = y[0]
        dq = np.moveaxis(y_c.imag / COMPLEX_STEP, 0, -1)
        dv = np.moveaxis((y[1:1 + 2 * r:2] - y[2:2 + 2 * r:2]) / 2.0, 0, -1)
        da = np.moveaxis(y[1 + 2 * r:] - base, 0, -1)
        return base, dq, dv, da, (q, qd[:n], qdd[:n])

    def _null_direction(self, q: np.ndarray) -> np.ndarray:
        jac = jacobian_of_motion(self.chain, chain_motion(self.chain, q))
        return -np.linalg.solve(jac[:, :, self.non], jac[:, :, self.red])


def gauss_nodes(breaks: np.ndarray, points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights, ``points`` per interval of ``breaks``."""
    x, w = np.polynomial.legendre.leggauss(points)
    lo, hi = breaks[:-1, None], breaks[1:, None]
    nodes = (lo + hi) / 2 + (hi - lo) / 2 * x[None, :]
    weights = (hi - lo) / 2 * w[None, :]
    return nodes.ravel(), weights.ravel()


class IntegralCost:
    """J(Θ) = Σ_j w_j R_jᵀ Q R_j as a least-squares residual, for one spline basis."""

    def __init__(self, evaluator: PathEvaluator, basis: SplineBasis, weights: CostWeights, quadrature: np.ndarray):
        self.ev = evaluator
        self.basis = basis
        self.r = len(evaluator.red)
        self.qr0 = evaluator.problem.start_positions[evaluator.red]
        sqrt_q = np.sqrt([weights.force] * 3 + [weights.moment] * 3)
        self.scale = np.sqrt(quadrature)[:, None] * sqrt_q[None, :]
        self._key = None
        self._lin = None
        self._state_key = None
        self._state = None

    def motion(self, x: np.ndarray):
        theta = x.reshape(self.basis.size, self.r)
        b = self.basis
        return self.qr0 + b.values @ theta, b.rates @ theta, b.accelerations @ theta

    def _linearised(self, x: np.ndarray):
        key = x.tobytes()
        if key != self._key:
            self._lin = self.ev.linearise(*self.motion(x))
            self._key = key
        return self._lin

    def outputs(self, x: np.ndarray) -> np.ndarray:
        """y = [F₀, N₀, q, q̇] per node at Θ = x (no derivatives)."""
        key = x.tobytes()
        if key == self._key:
            return self._lin[0]
        if key != self._state_key:
            q, qd, qdd = self.ev.motion(*self.motion(x))
            self._state = (self.ev.outputs(q, qd, qdd), q)
            self._state_key = key
        return self._state[0]

    def positions(self, x: np.ndarray) -> np.ndarray:
        """q (N, m) per node at Θ = x."""
        self.outputs(x)
        return self._lin[4][0] if x.tobytes() == self._key else self._state[1]

    def residuals(self, x: np.ndarray) -> np.ndarray:
        return (self.outputs(x)[:, :6] * self.scale).ravel()

    def output_jacobian(self, x: np.ndarray, rows: slice) -> np.ndarray:
        """∂y[:, rows]/∂x, shape (N, len(rows), n_free·r)."""
        _, dq, dv, da, _ = self._linearised(x)
        b = self.basis
        jac = (np.einsum("nki,nf->nkfi", dq[:, rows], b.values)
               + np.einsum("nki,nf->nkfi", dv[:, rows], b.rates)
               + np.einsum("nki,nf->nkfi", da[:, rows], b.accelerations))
        return jac.reshape(jac.shape[0], jac.shape[1], -1)

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        jac = self.output_jacobian(x, slice(0, 6)) * self.scale[:, :, None]
        return jac.reshape(-1, jac.shape[-1])

    def value(self, x: np.ndarray) -> float:
        res = self.residuals(x)
        return float(res @ res)

    def fit(self, qr_samples: np.ndarray) -> np.ndarray:
        """Θ whose q_r(t) best fits given samples (warm start from another plan or basis)."""
        theta, *_ = np.linalg.lstsq(self.basis.values, qr_samples - self.qr0, rcond=None)
        return theta.ravel()


def _limit_constraints(cost: IntegralCost, x0: np.ndarray, margins: tuple[float, float]):
    """SLSQP inequality constraints g(x) ≥ 0 for joint position and speed limits at every node,
    each limit moved inwards by ``margins`` (position, speed) so that they also hold between nodes."""
    chain = cost.ev.chain
    m = chain.dof
    low, high = chain.lower_limits + margins[0], chain.upper_limits - margins[0]
    vmax = chain.velocity_limits - margins[1]
    active_pos = np.isfinite(low) & (np.abs(low) < 1e8) | np.isfinite(high) & (np.abs(high) < 1e8)
    active_vel = np.isfinite(vmax) & (vmax < 1e8)

    def values(x):
        y = cost.outputs(x)
        q, qd = y[:, 6:6 + m], y[:, 6 + m:]
        parts = [(q - low)[:, active_pos], (high - q)[:, active_pos], (vmax - qd)[:, active_vel],
                 (vmax + qd)[:, active_vel]]
        return np.concatenate([p.ravel() for p in parts])

    def jac(x):
        jq = cost.output_jacobian(x, slice(6, 6 + m))
        jv = cost.output_jacobian(x, slice(6 + m, 6 + 2 * m))
        parts = [jq[:, active_pos], -jq[:, active_pos], -jv[:, active_vel], jv[:, active_vel]]
        return np.concatenate([p.reshape(-1, x0.size) for p in parts])

    return {"type": "ineq", "fun": values, "jac": jac}


def _violation(q: np.ndarray, qd: np.ndarray, chain) -> tuple[float, float]:
    """How far samples exceed the (position, speed) limits; zero where they do not."""
    low, high, vmax = chain.lower_limits, chain.upper_limits, chain.velocity_limits
    return (float(max(np.max(low - q), np.max(q - high), 0.0)), float(max(np.max(np.abs(qd) - vmax), 0.0)))


def solve_unconstrained(cost: IntegralCost, x0: np.ndarray) -> np.ndarray:
    """Minimise J by trust-region Gauss–Newton (``scipy.optimize.least_squares``, TRF).

    It stops when a step gains less than ``GAUSS_NEWTON_FTOL`` relative: J is
    a large-residual problem whose Gauss–Newton tail converges only linearly,
    and refinement needs J to 1e-4, not to rounding.
    """
    return least_squares(cost.residuals, x0, jac=cost.jacobian, method="trf", x_scale=1.0,
                         ftol=GAUSS_NEWTON_FTOL, xtol=1e-12, gtol=1e-12, max_nfev=100).x


def _interpolate_q(t_new: np.ndarray, t_old: np.ndarray, q_old: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(t_new, t_old, q_old[:, j]) for j in range(q_old.shape[1])])


def optimise(problem: PlanningProblem, weights: CostWeights, starts: dict[str, tuple[np.ndarray, np.ndarray]] | None = None):
    """Converged optimum: (spline of the last level, its Θ, history of (intervals, J), evaluations).

    J is integrated by Gauss–Legendre quadrature on a partition at least twice
    as fine as the spline's and the same on every level (not on the output
    grid, which a fine spline could exploit between samples).
    ``starts`` maps a label to (t, q) samples of another plan, used as extra
    initial guesses on the first level (the zero start, q_r held still as in
    ``fixed``, is always tried).
    """
    s = problem.settings
    timing = problem.path().timing
    intervals = s.global_intervals
    history: list[tuple[int, float]] = []
    evaluations = 0
    best = None  # (t, q) of the best motion so far
    previous = None
    while True:
        breaks = knot_times(timing, intervals)
        quadrature_breaks = knot_times(timing, max(QUADRATURE_INTERVALS, 2 * intervals))
        nodes, quad = gauss_nodes(quadrature_breaks, QUADRATURE_POINTS)
        guess = None if best is None else _interpolate_q(nodes, *best)
        ev = PathEvaluator(problem, nodes, guess)
        basis = SplineBasis.build(nodes, breaks, s.global_zero_end_acceleration)
        cost = IntegralCost(ev, basis, weights, quad)
        red = ev.red
        if best is None:
            guesses = [np.zeros(basis.size * len(red))]
            for t_s, q_s in (starts or {}).values():
                guesses.append(cost.fit(_interpolate_q(nodes, t_s, q_s[:, red])))
        else:
            guesses = [cost.fit(guess[:, red])]
        results = []
        for x0 in guesses:
            ev.q_last = guess
            x = solve_unconstrained(cost, x0)
            results.append((cost.value(x), x))
        value, x = min(results, key=lambda item: item[0])
        y = cost.outputs(x)
        m = problem.chain.dof
        if max(_violation(y[:, 6:6 + m], y[:, 6 + m:], problem.chain)) > 0.0:
            x, value = _constrained(cost, x, guesses[0], (0.0, 0.0))
        evaluations += ev.evaluations
        history.append((intervals, value))
        best = (nodes, cost.positions(x))
        converged = previous is not None and abs(previous - value) <= s.global_tolerance * abs(value)
        if converged or 2 * intervals > s.global_max_intervals:
            return cost, x, history, evaluations, converged
        previous = value
        intervals *= 2


def _constrained(cost: IntegralCost, x: np.ndarray, x_safe: np.ndarray,
                 margins: tuple[float, float]) -> tuple[np.ndarray, float]:
    """Minimise J under the joint limits (moved in by ``margins``); start from x_safe if it is feasible."""
    constraint = _limit_constraints(cost, x, margins)
    start = x_safe if np.min(constraint["fun"](x_safe)) >= 0.0 else x
    sol = minimize(cost.value, start, jac=lambda z: 2.0 * cost.jacobian(z).T @ cost.residuals(z), method="SLSQP",
                   constraints=[constraint], options={"maxiter": 300, "ftol": 1e-12})
    worst = float(np.min(constraint["fun"](sol.x)))
    if worst < -1e-9:
        chain = cost.ev.chain
        raise JointLimitViolation(
            f"no rest-to-rest motion along this path keeps within the joint limits of {', '.join(chain.joint_names)}: "
            f"the best found still exceeds a limit by {-worst:.3g}"
        )
    return sol.x, cost.value(sol.x)


def _on_grid(problem: PlanningProblem, cost: IntegralCost, x: np.ndarray, intervals: int):
    """(t, q, q̇, q̈) of the spline Θ = x on the output grid."""
    theta = x.reshape(cost.basis.size, cost.r)
    t = problem.sample_times()
    breaks = knot_times(problem.path().timing, intervals)
    basis = SplineBasis.build(t, breaks, problem.settings.global_zero_end_acceleration)
    ev = PathEvaluator(problem, t, _interpolate_q(t, cost.ev.t, cost.positions(x)))
    q, qd, qdd = ev.motion(cost.qr0 + basis.values @ theta, basis.rates @ theta, basis.accelerations @ theta)
    return t, q, qd, qdd


def plan_global(problem: PlanningProblem, weights: CostWeights, cost_name: str, combined: CostWeights | None = None,
                starts: dict[str, tuple[np.ndarray, np.ndarray]] | None = None) -> Plan:
    """The integral-cost optimum, rest to rest; see the module docstring."""
    started = time.perf_counter()
    cost, x, history, evaluations, converged = optimise(problem, weights, starts)
    intervals = history[-1][0]
    t, q, qd, qdd = _on_grid(problem, cost, x, intervals)
    margins = np.zeros(2)
    for _ in range(LIMIT_TIGHTENINGS):  # limits hold at the quadrature nodes; make them hold on the grid too
        excess = np.array(_violation(q, qd, problem.chain))
        if not np.any(excess > 0.0):
            break
        margins = margins + 2.0 * excess
        x, value = _constrained(cost, x, np.zeros_like(x), tuple(margins))
        history[-1] = (intervals, value)
        t, q, qd, qdd = _on_grid(problem, cost, x, intervals)
    refinement = ", ".join(f"{k} intervals: J = {v:.10g}" for k, v in history)
    notes = [f"integral cost (Gauss quadrature); spline refinement {refinement}"]
    if not converged:
        notes.append(f"J not converged to {problem.settings.global_tolerance:g} relative by "
                     f"{history[-1][0]} spline intervals (global_max_intervals)")
    return assemble(problem, "global", cost_name, weights, t, q, qd, qdd, started, evaluations,
                    combined=combined, notes=tuple(notes))
