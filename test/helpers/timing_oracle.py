"""An independent oracle for the time-optimal and min-peak speed laws (a helper module, not a test).

The continuous problem along the report's line with the redundant joints
held: the shortest rest-to-rest motion with |F₀| ≤ F_max (or |N₀| ≤ N_max)
and |s̈| ≤ A. It is solved here without the planner's phase-plane code, the
classical way (Bobrow, Shin & McKay): integrate the largest admissible path
acceleration forward from rest at s = 0 and the largest deceleration
backward from rest at s = D; where the two curves ṡ²(s) cross is the
switch, T = t_forward(s*) + t_backward(s*). Valid when neither curve meets
the maximum-velocity curve (no admissible s̈) before they cross; the oracle
asserts it.

Path coefficients come from Pinocchio: q(s) by IK (the core's resolver, on a
fine grid), q′(s) and q″(s) by differentiating a quintic spline through
q(s) (not eqs. 19–20), a = RNEA(q, 0, q′) − RNEA(q, 0, 0),
b = RNEA(q, q′, q″) − RNEA(q, 0, 0), evaluated by cubic splines in s.
ODEs in σ = √s (forward) and σ = √(D − s) (backward), which keeps them
regular at rest: dβ/dσ = ±4σ u, dt/dσ = 2σ/√β.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline, make_interp_spline
from scipy.optimize import brentq

from helpers.pinocchio_oracle import pin_base_reaction, pinocchio_model

NODES = 3001


class PathOracle:
    """a(s), b(s) of the force (cols 0:3) or moment (3:6) along the report's line, from Pinocchio."""

    def __init__(self, problem, columns=slice(0, 3), nodes: int = NODES):
        self.problem = problem
        start, goal = problem.start_point, problem.goal
        self.distance = float(np.linalg.norm(goal - start))
        direction = (goal - start) / self.distance
        x = np.arange(nodes) / (nodes - 1)
        s = self.distance * 0.5 * (1.0 - np.cos(np.pi * x))
        resolver = problem.resolver()
        red = list(resolver.split.redundant)
        q = resolver.track(s, start + s[:, None] * direction, np.tile(problem.start_positions[red], (nodes, 1)),
                           problem.start_positions)
        spline = make_interp_spline(s, q, k=5)
        dq, ddq = spline.derivative(1)(s), spline.derivative(2)(s)
        model, _ = pinocchio_model("nasa_4dof", problem.chain.gravity)
        data = model.createData()
        a = np.empty((nodes, 6))
        b = np.empty((nodes, 6))
        zero = np.zeros(q.shape[1])
        for k in range(nodes):
            static = np.concatenate(pin_base_reaction(model, data, q[k], zero, zero)[:2])
            a[k] = np.concatenate(pin_base_reaction(model, data, q[k], zero, dq[k])[:2]) - static
            b[k] = np.concatenate(pin_base_reaction(model, data, q[k], dq[k], ddq[k])[:2]) - static
        self.a = CubicSpline(s, a[:, columns])
        self.b = CubicSpline(s, b[:, columns])

    def wrench(self, s, u, beta) -> np.ndarray:
        """The bounded part of W at (s, s̈ = u, ṡ² = β)."""
        return self.a(s) * np.asarray(u)[..., None] + self.b(s) * np.asarray(beta)[..., None]

    def interval(self, s: float, beta: float, limit: float, max_acceleration: float) -> tuple[float, float, float]:
        """(u_min, u_max, margin) of the admissible s̈ at (s, β); margin < 0: none admissible."""
        a, b = self.a(s), self.b(s) * beta
        aa, ab, bb = a @ a, a @ b, b @ b
        disc = ab * ab - aa * (bb - limit * limit)
        if disc < 0.0:
            return 0.0, 0.0, disc
        root = np.sqrt(disc)
        low, high = max((-ab - root) / aa, -max_acceleration), min((-ab + root) / aa, max_acceleration)
        return low, high, min(disc, high - low)

    def time_optimal(self, limit: float, max_acceleration: float) -> float:
        """The exact shortest duration T [s] (to the ODE tolerance)."""
        d = self.distance
        root_d = np.sqrt(d)

        def forward(sigma, y):
            s = sigma * sigma
            low, high, _ = self.interval(s, y[0], limit, max_acceleration)
            return [4.0 * sigma * high, 2.0 * sigma / np.sqrt(max(y[0], 1e-300)) if sigma > 0 else 0.0]

        def backward(sigma, y):
            s = d - sigma * sigma
            low, high, _ = self.interval(s, y[0], limit, max_acceleration)
            return [-4.0 * sigma * low, 2.0 * sigma / np.sqrt(max(y[0], 1e-300)) if sigma > 0 else 0.0]

        def dead_end(which):
            def event(sigma, y):
                s = sigma * sigma if which == "f" else d - sigma * sigma
                return self.interval(s, y[0], limit, max_acceleration)[2]
            event.terminal = True
            return event

        # dt/dσ at σ = 0 is the limit 2/√(2u₀) (β ≈ 2u₀ s); start a hair away from rest with the series
        def start(s_end, sign):
            u0 = self.interval(s_end, 0.0, limit, max_acceleration)[1 if sign > 0 else 0]
            eps = 1e-9 * d
            return np.sqrt(eps), [2.0 * abs(u0) * eps, np.sqrt(2.0 * eps / abs(u0))]

        opts = dict(rtol=1e-11, atol=1e-14, dense_output=True, method="DOP853")
        s0, y0 = start(0.0, +1)
        fwd = solve_ivp(forward, (s0, root_d), y0, events=dead_end("f"), **opts)
        s1, y1 = start(d, -1)
        bwd = solve_ivp(backward, (s1, root_d), y1, events=dead_end("b"), **opts)

        def gap(s):
            return fwd.sol(np.sqrt(s))[0] - bwd.sol(np.sqrt(d - s))[0]

        lo, hi = fwd.t[-1] ** 2, d - bwd.t[-1] ** 2  # each curve is defined on [0, lo] and [hi, d]
        assert hi < lo, "forward and backward curves do not overlap: they meet the maximum-velocity curve first"
        s_star = brentq(gap, hi + 1e-15, lo - 1e-15, xtol=1e-15, rtol=1e-14)
        return float(fwd.sol(np.sqrt(s_star))[1] + bwd.sol(np.sqrt(d - s_star))[1])

    def min_peak(self, duration: float, max_acceleration: float, bracket: tuple[float, float]) -> float:
        """The least peak F such that the shortest motion within it lasts ``duration`` (T*(F) is decreasing)."""
        return brentq(lambda f: self.time_optimal(f, max_acceleration) - duration, *bracket, xtol=1e-9, rtol=1e-9)
