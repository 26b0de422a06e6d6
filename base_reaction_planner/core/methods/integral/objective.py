"""The global method's nonlinear program: the integral cost and the joint limits at the nodes.

    min_Θ  J(Θ) = Σ_n w_n R_nᵀ Q R_n        (R = [F₀; N₀; L], Gauss–Legendre weights w_n)
    s.t.   lower ≤ q_j(t_n) ≤ upper,  |q̇_j(t_n)| ≤ v_j,  |q̈_j(t_n)| ≤ a_j,  |τ_j(t_n)| ≤ e_j
           for every joint j and node n (τ the joint efforts of Newton–Euler),

except that the redundant joints' own position, velocity and acceleration
limits bound the control points of q_r, q̇_r and q̈_r instead (linear in Θ):
a B-spline lies in the convex hull of its control points, so these hold at
every instant, not only at the nodes, and a limit-riding arc is a run of
control points on the bound rather than a spline bouncing off it at nodes.

with q_r(t) the spline of :mod:`.basis` and everything else from the
path (:mod:`.sensitivity`). L is the arm's angular momentum about the base
origin (the ``momentum`` cost, weight w₃): L = A(q) q̇ from the q and q̇ among
the outputs, its derivative dL/dz = ∂L/∂q dq/dz + A(q) dq̇/dz one complex step
of :func:`...model.newton_euler.momentum` along (dq/dz, dq̇/dz) per column of
z, batched over the nodes; its curvature in the exact Hessian is that of
L(q, q̇) (central differences of those complex steps) plus that of q and q̇
in z (:meth:`...sensitivity.PathSensitivity.curvature` with ∂(λᵀL)/∂(q, q̇)
as weights), as for the wrench. A tiny regularisation ε Σ_n w_n |q̇_r(t_n)|² (ε of
order 1e-9 of J, see the planner) picks the least redundant motion among
motions of equal cost: a joint that does not change the base reaction (a
wrist roll whose body's centre of mass lies on its axis, for the force) then
stays still instead of drifting along a flat direction of J. J, the constraints and their first and second
derivatives are sums over the nodes, assembled through the spline's local
windows. Infinite limits are none.

Besides the joint limits the program may carry the optimiser's own bounds
(:mod:`.default_bounds`: accelerations of redundant joints without a limit,
and jerks, both on control points) and the base-wrench limits
``max_base_force``, ``max_base_moment`` as |F₀(t_n)|² ≤ F²max, |N₀(t_n)|² ≤
N²max at every node, and ``max_base_angular_momentum`` as |L(t_n)|² ≤ L²max
(appended after the control-point rows, node-major, the limited ones of
F₀, N₀, L in that order).
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.cost import CostWeights
from base_reaction_planner.core.errors import PlanningError
from base_reaction_planner.core.methods.integral.basis import SplineBasis
from base_reaction_planner.core.methods.integral.default_bounds import OptimiserBounds
from base_reaction_planner.core.methods.integral.sensitivity import COMPLEX_STEP, PathSensitivity
from base_reaction_planner.core.model.newton_euler import momentum
from base_reaction_planner.core.solvers.sqp import EvaluationFailure

JERK = 4  # the hull label of a jerk bound (0–3: position, velocity, acceleration, effort)
SCREEN = 0.25  # node constraints further than this fraction of their limit from it stay out of the subproblems
INSIDE = 2e-6  # every limit is moved in by this fraction: a solution within the optimiser's tolerance is within it
MOMENTUM_CURVATURE_STEP = 1e-5  # central-difference step in (q, q̇) for L's curvature, along each q_r column's u


class IntegralProblem:
    """J and the limit constraints as a :class:`~...solvers.sqp.SmoothProblem` in Θ (basis-major, size·r)."""

    def __init__(self, sensitivity: PathSensitivity, basis: SplineBasis, weights: CostWeights,
                 quadrature: np.ndarray, margins: np.ndarray | None = None, regularisation: float = 0.0,
                 bounds: OptimiserBounds | None = None, wrench_margins: np.ndarray | None = None):
        self.sens = sensitivity
        self.basis = basis
        chain = sensitivity.chain
        m = chain.dof
        self.m = m
        self.r = len(sensitivity.red)
        self.qr0 = sensitivity.problem.start_positions[sensitivity.red]
        k = sensitivity.outputs_size
        wrench = np.array([weights.force] * 3 + [weights.moment] * 3 + [weights.momentum] * 3)
        self.square_weights = quadrature[:, None] * wrench[None, :]  # (N, 9): J = Σ sw · R², R = [F₀, N₀, L]
        self.regularisation = regularisation  # ε [cost units · s² / rad²]
        self.rate_weights = regularisation * quadrature  # (N,): ε w_n on |q̇_r|²
        margins = np.zeros((4, m)) if margins is None else np.asarray(margins, dtype=float).reshape(4, m)
        upper = np.full(k, np.inf)
        lower = np.full(k, -np.inf)
        upper[6:6 + m], lower[6:6 + m] = chain.upper_limits - margins[0], chain.lower_limits + margins[0]
        accelerations = chain.acceleration_limits if bounds is None else bounds.accelerations
        for block, limit in ((1, chain.velocity_limits), (2, accelerations), (3, chain.effort_limits)):
            upper[6 + block * m:6 + (block + 1) * m] = limit - margins[block]
            lower[6 + block * m:6 + (block + 1) * m] = -limit + margins[block]
        jerks = np.full(m, np.inf) if bounds is None else bounds.jerks
        self.hull, self.hull_bounds, self.hull_times, self.hull_labels = self._hull_constraints(upper, lower, jerks)
        settings = sensitivity.problem.settings
        wrench_margins = np.zeros(3) if wrench_margins is None else np.asarray(wrench_margins, dtype=float)
        given = np.array([settings.max_base_force, settings.max_base_moment, settings.max_base_angular_momentum])
        self.wrench_limited = np.flatnonzero(given > 0.0)
        self.wrench_limits = (given - wrench_margins)[self.wrench_limited]  # [N | N m | N m s] where limited
        self.uses_momentum = weights.momentum > 0.0 or given[2] > 0.0  # whether L is needed at all
        for block in range(3):  # the redundant joints' q, q̇, q̈ are bounded through their control points
            rows = [6 + block * m + j for j in sensitivity.red]
            upper[rows], lower[rows] = np.inf, -np.inf
        self.upper_rows = np.flatnonzero(np.isfinite(upper))
        self.lower_rows = np.flatnonzero(np.isfinite(lower))
        self.upper, self.lower = upper, lower
        # each constraint is divided by its limit's size (1 for positions near zero): c is relative
        self.upper_scale = np.maximum(np.abs(upper[self.upper_rows]), 1.0 * (self.upper_rows < 6 + m) + 1e-12)
        self.lower_scale = np.maximum(np.abs(lower[self.lower_rows]), 1.0 * (self.lower_rows < 6 + m) + 1e-12)
        self.evaluated: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def _hull_constraints(self, upper: np.ndarray, lower: np.ndarray, jerks: np.ndarray):
        """(G, h, times, labels): G Θ ≤ h bounds the control points of the redundant joints' q − q(0), q̇, q̈
        and, where ``jerks`` is finite, q⃛.

        ``labels`` (K, 3): joint index, quantity (0 position, 1 velocity, 2 acceleration, 4 jerk), +1 upper /
        −1 lower.
        """
        m, r, size = self.m, self.r, self.basis.size
        rows, bounds, times, labels = [], [], [], []
        for block in range(4):
            if block == 3 and not np.any(np.isfinite(jerks[self.sens.red])):
                break
            points, when = self.basis.control_points(block)
            for i, joint in enumerate(self.sens.red):
                offset = self.qr0[i] if block == 0 else 0.0
                sides = (((1.0, jerks[joint]), (-1.0, -jerks[joint])) if block == 3 else
                         ((1.0, upper[6 + block * m + joint]), (-1.0, lower[6 + block * m + joint])))
                for sign, bound in sides:
                    if not np.isfinite(bound):
                        continue
                    scale = max(abs(bound), 1.0) if block == 0 else abs(bound)
                    g = np.zeros((points.shape[0], size, r))
                    g[:, :, i] = sign * points / scale
                    rows.append(g.reshape(points.shape[0], size * r))
                    bounds.append(np.full(points.shape[0], sign * (bound - offset) / scale))
                    times.append(when)
                    labels.append(np.tile([joint, JERK if block == 3 else block, sign], (points.shape[0], 1)))
        if not rows:
            return np.zeros((0, size * r)), np.zeros(0), np.zeros(0), np.zeros((0, 3), dtype=int)
        return np.vstack(rows), np.concatenate(bounds), np.concatenate(times), np.vstack(labels).astype(int)

    @property
    def size(self) -> int:
        return self.basis.size * self.r

    def motion(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_r, q̇_r, q̈_r) at the nodes, each (N, r), for Θ = x."""
        theta = np.asarray(x, dtype=float).reshape(self.basis.size, self.r)
        b = self.basis
        return self.qr0 + b.values @ theta, b.rates @ theta, b.accelerations @ theta

    def outputs(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(y (N, 6 + 4m), q (N, m)) at Θ = x; :class:`EvaluationFailure` where the path cannot be followed."""
        key = x.tobytes()
        if key not in self.evaluated:
            try:
                self.evaluated = {key: self.sens.outputs(*self.motion(x))}
            except PlanningError as exc:
                raise EvaluationFailure(str(exc)) from exc
        return self.evaluated[key]

    def _constraints(self, y: np.ndarray) -> np.ndarray:
        """c ≤ 0 relative to each limit's size: upper rows, then lower rows, each node-major."""
        return INSIDE + np.concatenate([((y[:, self.upper_rows] - self.upper[self.upper_rows]) / self.upper_scale).ravel(),
                                        ((self.lower[self.lower_rows] - y[:, self.lower_rows]) / self.lower_scale).ravel()])

    def reactions(self, y: np.ndarray) -> np.ndarray:
        """R = [F₀, N₀, L] (N, 9) of outputs y; L (the arm's angular momentum about the base origin, from the
        outputs' q and q̇) zero where neither the cost nor a limit needs it."""
        m = self.m
        angular = (momentum(self.sens.chain, y[:, 6:6 + m], y[:, 6 + m:6 + 2 * m])[1] if self.uses_momentum else
                   np.zeros((y.shape[0], 3)))
        return np.hstack([y[:, :6], angular])

    def reaction_derivatives(self, y: np.ndarray, dy: np.ndarray) -> np.ndarray:
        """dR/dz (N, 9, 3r): dy's F₀, N₀ rows and dL/dz, a complex step of L(q, q̇) along (dq/dz, dq̇/dz)."""
        n, _, z = dy.shape
        if not self.uses_momentum:
            return np.concatenate([dy[:, :6], np.zeros((n, 3, z))], axis=1)
        m, h = self.m, COMPLEX_STEP
        q = (y[:, None, 6:6 + m] + 1j * h * np.swapaxes(dy[:, 6:6 + m], 1, 2)).reshape(n * z, m)
        qd = (y[:, None, 6 + m:6 + 2 * m] + 1j * h * np.swapaxes(dy[:, 6 + m:6 + 2 * m], 1, 2)).reshape(n * z, m)
        angular = momentum(self.sens.chain, q, qd)[1].imag.reshape(n, z, 3) / h
        return np.concatenate([dy[:, :6], np.swapaxes(angular, 1, 2)], axis=1)

    def cost(self, reactions: np.ndarray) -> float:
        """J of the reactions R = [F₀, N₀, L] (:meth:`reactions`; without the regularisation)."""
        return float(np.sum(self.square_weights * reactions ** 2))

    def _regularisation(self, x: np.ndarray) -> float:
        qdr = self.basis.rates @ np.asarray(x, dtype=float).reshape(self.basis.size, self.r)
        return float(np.sum(self.rate_weights[:, None] * qdr * qdr))

    def values(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        y, _ = self.outputs(x)
        reactions = self.reactions(y)
        return self.cost(reactions) + self._regularisation(x), self._all_constraints(y, reactions, x)

    def _wrench_constraints(self, reactions: np.ndarray) -> np.ndarray:
        """c ≤ 0 of the base-wrench and momentum limits, |R|²/R²max − 1, node-major ((N, limited) flattened)."""
        if not self.wrench_limited.size:
            return np.zeros(0)
        squares = np.sum(reactions.reshape(-1, 3, 3) ** 2, axis=2)  # (N, 3): |F₀|², |N₀|², |L|²
        return (INSIDE + squares[:, self.wrench_limited] / self.wrench_limits**2 - 1.0).ravel()

    def _all_constraints(self, y: np.ndarray, reactions: np.ndarray, x: np.ndarray) -> np.ndarray:
        """c ≤ 0: node rows (upper, then lower), then the control-point rows, then the base-wrench and momentum
        rows."""
        return np.concatenate([self._constraints(y), self.hull @ x - self.hull_bounds + INSIDE,
                               self._wrench_constraints(reactions)])

    @property
    def node_rows(self) -> int:
        """How many node constraints (upper and lower joint-limit rows) come first in c."""
        return self.sens.t.size * (self.upper_rows.size + self.lower_rows.size)

    def hull_multipliers(self, multipliers: np.ndarray) -> np.ndarray:
        """The control-point rows' part of a multiplier vector."""
        return multipliers[self.node_rows:self.node_rows + self.hull.shape[0]]

    def wrench_multipliers(self, multipliers: np.ndarray) -> np.ndarray:
        """(N, limited): the base-wrench and momentum rows' part of a multiplier vector."""
        start = self.node_rows + self.hull.shape[0]
        return multipliers[start:].reshape(self.sens.t.size, self.wrench_limited.size)

    def derivatives(self, x: np.ndarray, multipliers: np.ndarray | None, exact: bool = True):
        """(J, ∇J, ∇²L, c, ∇c) at Θ = x.

        ``exact``: the curvature of L = J + Σ μ c exact per node; else the
        Gauss–Newton part 2 Σ w ∇R ∇Rᵀ only (positive semi-definite, cheap).
        """
        try:
            qr, qdr, qddr = self.motion(x)
            y, dy, q = self.sens.first_order(qr, qdr, qddr)
        except PlanningError as exc:
            raise EvaluationFailure(str(exc)) from exc
        self.evaluated = {x.tobytes(): (y, q)}
        reactions, d_reactions = self.reactions(y), self.reaction_derivatives(y, dy)
        n, k = y.shape
        r = self.r
        # ∂/∂y of L per node: 2 sw y on the wrench rows, ±μ on the limit rows
        weights = np.zeros((n, k))
        weights[:, :6] = 2.0 * self.square_weights[:, :6] * y[:, :6]
        nu, nl = n * self.upper_rows.size, n * self.lower_rows.size
        mu = np.zeros(nu + nl) if multipliers is None else np.asarray(multipliers, dtype=float)[:nu + nl]
        weights[:, self.upper_rows] += mu[:nu].reshape(n, -1) / self.upper_scale
        weights[:, self.lower_rows] -= mu[nu:].reshape(n, -1) / self.lower_scale
        gradient_z = np.einsum("nki,nk->ni", d_reactions, 2.0 * self.square_weights * reactions)
        gradient_z[:, r:2 * r] += 2.0 * self.rate_weights[:, None] * qdr
        gauss_newton = 2.0 * np.einsum("nki,nk,nkj->nij", d_reactions, self.square_weights, d_reactions)
        angular_weights = 2.0 * self.square_weights[:, 6:9] * reactions[:, 6:9]  # λ_L (N, 3) of ∇²(λ_Lᵀ L)
        rate_block = np.arange(r, 2 * r)
        gauss_newton[:, rate_block, rate_block] += 2.0 * self.rate_weights[:, None]
        if self.wrench_limited.size and multipliers is not None:  # ν (|R|²/R²max − 1): 2ν/R²max (dRᵀdR + R·d²R)
            # the dRᵀdR part is positive semi-definite and belongs to the cheap model too: without it a step that
            # turns R to lower J looks free to the linearised |R|² ≤ R²max, and lands outside it
            scaled = self.wrench_multipliers(np.asarray(multipliers, dtype=float)) / self.wrench_limits**2
            for column, which in enumerate(self.wrench_limited):
                rows = slice(3 * which, 3 * which + 3)
                gauss_newton += 2.0 * scaled[:, column, None, None] * np.einsum("nki,nkj->nij", d_reactions[:, rows],
                                                                                 d_reactions[:, rows])
                if exact and which < 2:
                    weights[:, rows] += 2.0 * scaled[:, column, None] * y[:, rows]
                elif exact:  # L is not among y: its weight λ_L goes through L's own curvature below
                    angular_weights = angular_weights + 2.0 * scaled[:, column, None] * reactions[:, 6:9]
        if exact and self.uses_momentum and np.any(angular_weights):
            through_y, own = self._momentum_curvature(y, dy, angular_weights)
            weights[:, 6:6 + 2 * self.m] += through_y
            gauss_newton += own
        if exact:
            gauss_newton = gauss_newton + self.sens.curvature(qr, qdr, qddr, weights, dy)
        per_node = gauss_newton.reshape(n, 3, r, 3, r)
        grad = self.basis.gradient(gradient_z.reshape(n, 3, r))
        hess = self.basis.hessian(per_node)
        c = self._all_constraints(y, reactions, x)
        node_count = self.node_rows
        near = np.flatnonzero(c[:node_count] >= -SCREEN)  # (c relative to the limit)
        hull_count = self.hull.shape[0]
        wrench_near = np.flatnonzero(c[node_count + hull_count:] >= -SCREEN)
        index = np.concatenate([near, node_count + np.arange(hull_count), node_count + hull_count + wrench_near])
        rows = np.vstack([self._constraint_jacobian(dy, near), self.hull,
                          self._wrench_jacobian(reactions, d_reactions, wrench_near)])
        return self.cost(reactions) + self._regularisation(x), grad, hess, c, (index, rows)

    def _momentum_curvature(self, y: np.ndarray, dy: np.ndarray, angular_weights: np.ndarray):
        """∇²_z (λᵀL) per node in two parts, for weights λ (N, 3) on L:

        * g = ∂(λᵀL)/∂(q, q̇) (N, 2m): weights on the outputs' q and q̇ columns, whose own curvature in z
          (through IK) :meth:`PathSensitivity.curvature` adds;
        * H (N, 3r, 3r) = D²(λᵀL)[u_i, u_j], u_i = (dq/dz_i, dq̇/dz_i): L's curvature in (q, q̇). Only the q_r
          and q̇_r columns have a u (L does not depend on q̈), and L = A(q)q̇ is linear in q̇, so H is central
          differences along the q_r columns' u of the complex-step derivatives along every u.
        """
        m, r, h = self.m, self.r, COMPLEX_STEP
        n = y.shape[0]
        state = y[:, 6:6 + 2 * m]  # (q, q̇) per node
        u = np.swapaxes(dy[:, 6:6 + 2 * m, :2 * r], 1, 2)  # (N, 2r, 2m)

        def derivatives(points, directions):  # (N, P, 2m), (N, D, 2m) -> dL along each direction, (N, P, D, 3)
            c = (points[:, :, None, :] + 1j * h * directions[:, None, :, :]).reshape(-1, 2 * m)
            shape = (n, points.shape[1], directions.shape[1], 3)
            return (momentum(self.sens.chain, c[:, :m], c[:, m:])[1].imag / h).reshape(shape)

        unit = np.broadcast_to(np.eye(2 * m), (n, 2 * m, 2 * m))
        through_y = np.einsum("nka,na->nk", derivatives(state[:, None], unit)[:, 0], angular_weights)
        step = MOMENTUM_CURVATURE_STEP / np.linalg.norm(u[:, :r], axis=2)  # (N, r): |u| >= 1 (dq_r/dq_r = 1)
        shifts = step[:, :, None] * u[:, :r]
        d = derivatives(np.concatenate([state[:, None] + shifts, state[:, None] - shifts], axis=1), u)
        second = np.einsum("njia,na->nji", d[:, :r] - d[:, r:], angular_weights) / (2.0 * step[:, :, None])
        own = np.zeros((n, 3 * r, 3 * r))
        own[:, :r, :r] = 0.5 * (second[:, :, :r] + np.swapaxes(second[:, :, :r], 1, 2))
        own[:, :r, r:2 * r] = second[:, :, r:]
        own[:, r:2 * r, :r] = np.swapaxes(second[:, :, r:], 1, 2)
        return through_y, own

    def _wrench_jacobian(self, y: np.ndarray, dy: np.ndarray, flat: np.ndarray) -> np.ndarray:
        """∇c of the base-wrench and momentum rows ``flat`` (indices into their node-major block), (M, size·r),
        from R (N, 9) = ``y`` and dR/dz = ``dy``."""
        if not flat.size:
            return np.zeros((0, self.size))
        node, column = np.divmod(flat, self.wrench_limited.size)
        which = self.wrench_limited[column]
        rows = 3 * which[:, None] + np.arange(3)[None, :]  # (M, 3): the rows of F₀, N₀ or L
        values = y[node[:, None], rows]  # (M, 3)
        d = np.einsum("ka,kai->ki", values, dy[node[:, None], rows]) * (2.0 / self.wrench_limits[column] ** 2)[:, None]
        d = d.reshape(flat.size, 3, self.r)
        return np.einsum("kai,kaf->kfi", d, self.basis.stacked()[node]).reshape(flat.size, self.size)

    def _constraint_jacobian(self, dy: np.ndarray, flat: np.ndarray) -> np.ndarray:
        """∇c of the node constraints ``flat`` (indices into the upper-then-lower, node-major rows), (M, size·r)."""
        n = dy.shape[0]
        nu = n * self.upper_rows.size
        upper = flat < nu
        node = np.where(upper, flat // max(self.upper_rows.size, 1),
                        (flat - nu) // max(self.lower_rows.size, 1))
        output = np.where(upper, self.upper_rows[flat % max(self.upper_rows.size, 1)] if self.upper_rows.size else 0,
                          self.lower_rows[(flat - nu) % max(self.lower_rows.size, 1)] if self.lower_rows.size else 0)
        columns = np.where(upper, flat % max(self.upper_rows.size, 1), (flat - nu) % max(self.lower_rows.size, 1))
        scale = np.where(upper, self.upper_scale[columns] if self.upper_rows.size else 1.0,
                         self.lower_scale[columns] if self.lower_rows.size else 1.0)
        sign = np.where(upper, 1.0, -1.0) / scale
        d = dy[node, output].reshape(flat.size, 3, self.r) * sign[:, None, None]
        return np.einsum("kai,kaf->kfi", d, self.basis.stacked()[node]).reshape(flat.size, self.size)

    def node_values(self, x: np.ndarray) -> np.ndarray:
        """q (N, m) at the nodes for Θ = x (from the last evaluation when it was at x)."""
        return self.outputs(x)[1]
