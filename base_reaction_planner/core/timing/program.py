"""The timing problems in the phase plane β(s) = ṡ², discretised as TOPP-RA does.

Grid 0 = s₀ < s₁ < … < s_N = D; unknowns β_k = ṡ²(s_k), β₀ = β_N = 0 (rest to
rest). On segment k the path acceleration s̈ is constant, u_k = (β_{k+1} − β_k)
/ (2Δs_k), so β is linear in s, s(t) quadratic in t, and the segment lasts
Δt_k = 2Δs_k / (√β_k + √β_{k+1}). With ``zero_end_acceleration`` the first and
the last segment are instead a constant-jerk ramp from rest (s̈ = 0 at the end
point): s = j t³/6, so β = β₁ (s/s₁)^{4/3}, s̈ rises to 2β₁/(3Δs₀) and the
segment lasts 3Δs₀/√β₁ (mirrored at the goal).

Every quantity a limit or a cost needs is affine in (β_k, β_{k+1}) at either
end of a segment: s̈ itself, the base wrench W = a s̈ + b β + c, joint
accelerations q′ s̈ + q″ β and efforts a_τ s̈ + b_τ β + c_τ. Limits hold at both
ends of every segment, so on both sides of each step of s̈ (between the ends
W deviates from its chord by O(Δs²)). Joint speeds: q′² β ≤ v² at the nodes.

Costs (all convex in β for a fixed joint path):

* ``integral``: ∫ wᵀ|W|² dt, per segment Δt_k (|W⁺|² + W⁺·W⁻ + |W⁻|²)/3
  (exact if W is linear in time there), with Δt_k = γΔs/(√β_k + √β_{k+1}):
  a convex quadratic over a concave function;
* ``duration``: Σ Δt_k, convex;
* ``peak``: an extra unknown p with ‖W‖_w ≤ p at every segment end.

A family of limits may be *scaled* by p: ``"linear"`` ‖·‖ ≤ p L (a second-order
cone: the peak problem) or ``"square"`` ‖·‖² ≤ p L² (q′²β ≤ p v² for speeds),
which makes p the largest squared ratio of every family at once: the phase-I
problem that looks for a feasible start.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from base_reaction_planner.core.timing.coefficients import PathCoefficients


@dataclass(frozen=True)
class SegmentMaps:
    """s̈ at the left and right end of each segment as (N, 2) maps of (β_k, β_{k+1}), and Δt_k's factor γ_k."""

    left: np.ndarray  # (N, 2)
    right: np.ndarray  # (N, 2)
    gamma: np.ndarray  # (N,): Δt_k = γ_k Δs_k / (√β_k + √β_{k+1})

    @classmethod
    def build(cls, ds: np.ndarray, zero_end_acceleration: bool) -> "SegmentMaps":
        half = 0.5 / ds
        left = np.column_stack([-half, half])
        right = left.copy()
        gamma = np.full(ds.size, 2.0)
        if zero_end_acceleration:
            # constant-jerk ramps: s̈ = 0 at the rest end, 2β/(3Δs) at the other
            left[0] = (0.0, 0.0)
            right[0] = (0.0, 2.0 / (3.0 * ds[0]))
            left[-1] = (-2.0 / (3.0 * ds[-1]), 0.0)
            right[-1] = (0.0, 0.0)
            gamma[0] = gamma[-1] = 3.0
        return cls(left, right, gamma)


SCALINGS = ("fixed", "linear", "square")


@dataclass(frozen=True)
class Bound:
    """Rows ‖G_i (β_k, β_{k+1}) + c_i‖ ≤ L_i on segments k = ``segment`` (``scale``: ≤ p L_i, or ‖·‖² ≤ p L_i²)."""

    label: str
    segment: np.ndarray  # (K,) int
    gain: np.ndarray  # (K, d, 2)
    offset: np.ndarray  # (K, d)
    limit: np.ndarray  # (K,)
    at: np.ndarray  # (K,) node index where the row applies (for messages)
    scale: str = "fixed"  # one of SCALINGS
    names: tuple[str, ...] = ()  # per-row owner (a joint), for messages; empty: the label says it
    gram: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.scale not in SCALINGS:
            raise ValueError(f"scale must be one of {SCALINGS}, got {self.scale!r}")
        object.__setattr__(self, "gram", np.einsum("kdi,kdj->kij", self.gain, self.gain))

    def values(self, beta: np.ndarray) -> np.ndarray:
        """(K, d): the bounded quantity at β (full vector)."""
        k = self.segment
        return self.gain[:, :, 0] * beta[k, None] + self.gain[:, :, 1] * beta[k + 1, None] + self.offset

    def ratios(self, beta: np.ndarray) -> np.ndarray:
        """(K,) ‖·‖ / L."""
        return np.linalg.norm(self.values(beta), axis=1) / self.limit

    @property
    def scaled(self) -> bool:
        return self.scale != "fixed"

    def scaled_ratios(self, beta: np.ndarray) -> np.ndarray:
        """(K,) the least p with the rows inside under ``scale``: ‖·‖/L (linear) or (‖·‖/L)² (square)."""
        r = self.ratios(beta)
        return r * r if self.scale == "square" else r

    def with_scale(self, scale: str) -> "Bound":
        return Bound(self.label, self.segment, self.gain, self.offset, self.limit, self.at, scale, self.names)


@dataclass(frozen=True)
class SpeedBound:
    """Rows q′_i² β_k ≤ v_i² at nodes k = ``node`` (``scale`` "square": ≤ p v_i²)."""

    label: str
    node: np.ndarray  # (K,) int
    weight: np.ndarray  # (K,) q′²
    limit: np.ndarray  # (K,) v²
    scale: str = "fixed"  # "fixed" or "square"
    names: tuple[str, ...] = ()

    @property
    def scaled(self) -> bool:
        return self.scale != "fixed"

    def ratios(self, beta: np.ndarray) -> np.ndarray:
        """(K,) |q̇| / v."""
        return np.sqrt(self.scaled_ratios(beta))

    def scaled_ratios(self, beta: np.ndarray) -> np.ndarray:
        """(K,) the least p with the rows inside when scaled (q′²β ≤ p v²): (|q̇|/v)²."""
        return np.maximum(self.weight * beta[self.node], 0.0) / self.limit

    def with_scale(self, scale: str) -> "SpeedBound":
        if scale == "linear":
            raise ValueError("a speed bound scales as 'square' only (q'^2 beta <= p v^2 stays convex)")
        return SpeedBound(self.label, self.node, self.weight, self.limit, scale, self.names)


def _end_maps(node_a: np.ndarray, node_b: np.ndarray, node_c: np.ndarray, maps: SegmentMaps):
    """Affine maps (gain (2N, d, 2), offset (2N, d), segment (2N,), node (2N,)) of a s̈ + b β + c at both ends
    of each segment: left ends first, then right ends."""
    n = maps.left.shape[0]
    k = np.arange(n)
    left = node_a[:-1, :, None] * maps.left[:, None, :]
    left[:, :, 0] += node_b[:-1]
    right = node_a[1:, :, None] * maps.right[:, None, :]
    right[:, :, 1] += node_b[1:]
    gain = np.concatenate([left, right])
    offset = np.concatenate([node_c[:-1], node_c[1:]])
    return gain, offset, np.concatenate([k, k]), np.concatenate([k, k + 1])


@dataclass(frozen=True)
class Limits:
    """What the timing must respect: |s̈| ≤ ``max_acceleration``, base-wrench norms (inf: none), joint limits."""

    max_acceleration: float
    max_base_force: float = np.inf
    max_base_moment: float = np.inf
    max_base_angular_momentum: float = np.inf  # on the arm's |L| about the base origin [N m s]
    joint_velocity: np.ndarray | None = None  # (m,), inf: none
    joint_acceleration: np.ndarray | None = None
    joint_effort: np.ndarray | None = None
    joint_names: tuple[str, ...] = ()


def build_bounds(coef: PathCoefficients, maps: SegmentMaps, limits: Limits) -> list:
    """The limit rows along the grid: s̈, base force, base moment, joint speed, acceleration, effort, and the
    arm's angular momentum (|l|² β ≤ L², linear in β as a joint speed is)."""
    n = maps.left.shape[0]
    k = np.arange(n)
    bounds: list = []
    # s̈: one row per segment for a constant s̈, the ramp's far end for a jerk segment
    acc_rows = np.where((maps.left == 0.0).all(axis=1)[:, None], maps.right, maps.left)
    bounds.append(Bound("path acceleration", k, acc_rows[:, None, :], np.zeros((n, 1)),
                        np.full(n, limits.max_acceleration), k))
    wa, wb, wc = coef.wrench_a, coef.wrench_b, coef.wrench_c
    for label, cols, limit in (("base force", slice(0, 3), limits.max_base_force),
                               ("base moment", slice(3, 6), limits.max_base_moment)):
        if np.isfinite(limit):
            gain, offset, seg, at = _end_maps(wa[:, cols], wb[:, cols], wc[:, cols], maps)
            bounds.append(Bound(label, seg, gain, offset, np.full(seg.size, float(limit)), at))
    names = limits.joint_names or tuple(f"joint {j + 1}" for j in range(coef.q.shape[1]))
    rows = {"joint acceleration": (limits.joint_acceleration, coef.dq, coef.ddq, np.zeros_like(coef.dq)),
            "joint effort": (limits.joint_effort, coef.effort_a, coef.effort_b, coef.effort_c)}
    for label, (limit, a, b, c) in rows.items():
        if limit is None:
            continue
        limit = np.asarray(limit, dtype=float)
        for j in np.flatnonzero(np.isfinite(limit)):
            gain, offset, seg, at = _end_maps(a[:, j:j + 1], b[:, j:j + 1], c[:, j:j + 1], maps)
            bounds.append(Bound(label, seg, gain, offset, np.full(seg.size, limit[j]), at,
                                names=(names[j],) * seg.size))
    if limits.joint_velocity is not None:
        vmax = np.asarray(limits.joint_velocity, dtype=float)
        inner = np.arange(1, n)
        for j in np.flatnonzero(np.isfinite(vmax)):
            weight = coef.dq[inner, j] ** 2
            keep = weight > 0.0
            if keep.any():
                bounds.append(SpeedBound("joint velocity", inner[keep], weight[keep],
                                         np.full(int(keep.sum()), vmax[j] ** 2), names=(names[j],) * int(keep.sum())))
    if np.isfinite(limits.max_base_angular_momentum):
        inner = np.arange(1, n)
        weight = np.sum(coef.momentum_l[inner] ** 2, axis=1)
        keep = weight > 0.0
        if keep.any():
            bounds.append(SpeedBound("base angular momentum", inner[keep], weight[keep],
                                     np.full(int(keep.sum()), limits.max_base_angular_momentum ** 2)))
    return bounds


def wrench_bound(coef: PathCoefficients, maps: SegmentMaps, weights: np.ndarray) -> Bound:
    """‖√w ⊙ W‖ ≤ p at both ends of every segment (the peak problem); ``weights`` (6,) per wrench component."""
    root = np.sqrt(np.asarray(weights, dtype=float))
    cols = root > 0.0
    gain, offset, seg, at = _end_maps(coef.wrench_a[:, cols] * root[cols], coef.wrench_b[:, cols] * root[cols],
                                      coef.wrench_c[:, cols] * root[cols], maps)
    return Bound("peak", seg, gain, offset, np.ones(seg.size), at, scale="linear")


@dataclass(frozen=True)
class IntegralCost:
    """∫ wᵀ|W|² dt as Σ_k Δt_k (|W_k⁺|² + W_k⁺·W_{k+1}⁻ + |W_{k+1}⁻|²)_w / 3 (exact for W linear in t).

    Δt_k = γ_kΔs_k/(√β_k + √β_{k+1}); the quadratic form in (W⁺, W⁻) is
    positive definite, so each term is a convex quadratic over a concave
    function of β: convex.
    """

    gain: np.ndarray  # (2N, d, 2) weighted wrench maps, left ends then right ends
    offset: np.ndarray  # (2N, d)
    hessian: np.ndarray = field(init=False, repr=False)  # (N, 2, 2) ∂²E_k/∂(β_k, β_{k+1})², constant

    def __post_init__(self) -> None:
        n = self.gain.shape[0] // 2
        gl, gr = self.gain[:n], self.gain[n:]

        def gram(a, b):
            return np.einsum("kdi,kdj->kij", a, b)

        cross = gram(gl, gr)
        object.__setattr__(self, "hessian", 2.0 * gram(gl, gl) + 2.0 * gram(gr, gr) + cross
                           + np.swapaxes(cross, 1, 2))

    @classmethod
    def build(cls, coef: PathCoefficients, maps: SegmentMaps, weights: np.ndarray) -> "IntegralCost":
        root = np.sqrt(np.asarray(weights, dtype=float))
        gain, offset, _, _ = _end_maps(coef.wrench_a * root, coef.wrench_b * root, coef.wrench_c * root, maps)
        return cls(gain, offset)


@dataclass
class Local:
    """Value, gradient and Hessian of a function of z = (β₁ … β_{N−1}[, p]): tridiagonal in β, bordered by p."""

    value: float
    grad: np.ndarray  # (n,)
    diag: np.ndarray  # (n,)
    off: np.ndarray  # (n − 1,)
    grad_p: float = 0.0
    cross: np.ndarray | None = None  # (n,) ∂²/∂β∂p
    pp: float = 0.0

    def add(self, other: "Local", scale: float = 1.0) -> "Local":
        cross = self.cross if other.cross is None else (
            other.cross * scale if self.cross is None else self.cross + other.cross * scale)
        return Local(self.value + scale * other.value, self.grad + scale * other.grad, self.diag + scale * other.diag,
                     self.off + scale * other.off, self.grad_p + scale * other.grad_p, cross, self.pp + scale * other.pp)


class TimingProgram:
    """One discretised timing problem: objective, limit rows, and the duration as a function of β.

    z holds β at the inner nodes 1 … N−1 and, for ``peak``, the peak p last.
    """

    def __init__(self, s: np.ndarray, maps: SegmentMaps, bounds: list, objective: str,
                 cost: IntegralCost | None = None):
        if objective not in ("integral", "duration", "peak"):
            raise ValueError(f"unknown objective {objective!r}")
        self.s = np.asarray(s, dtype=float)
        self.ds = np.diff(self.s)
        self.maps = maps
        self.bounds = list(bounds)
        self.objective = objective
        self.cost = cost
        self.n = self.s.size - 2
        self.has_peak = objective == "peak" or any(b.scaled for b in self.bounds)
        self._seg = np.arange(self.ds.size)

    # ---------------------------------------------------------------- variables

    def split(self, z: np.ndarray) -> tuple[np.ndarray, float]:
        beta = np.zeros(self.s.size)
        beta[1:-1] = z[: self.n]
        return beta, (float(z[self.n]) if self.has_peak else 0.0)

    def join(self, beta: np.ndarray, p: float | None = None) -> np.ndarray:
        inner = np.asarray(beta, dtype=float)[1:-1]
        return np.append(inner, p) if self.has_peak else inner.copy()

    def scaled(self, z: np.ndarray, kappa: float) -> np.ndarray:
        """β → κβ (time runs 1/√κ times as fast), p unchanged."""
        out = z.copy()
        out[: self.n] *= kappa
        return out

    @property
    def barrier_degree(self) -> float:
        """ν: the duality gap at a central point is at most μν (2 per norm row, 1 per other row)."""
        rows = self.n
        for b in self.bounds:
            rows += 2 * b.segment.size if isinstance(b, Bound) else b.node.size
        return float(rows)

    # ---------------------------------------------------------------- pieces

    def _sqrt_terms(self, beta: np.ndarray):
        """y_k = √β_k + √β_{k+1} and its first and second derivatives (zero at the fixed end nodes)."""
        root = np.sqrt(beta)
        free = np.zeros(beta.size, dtype=bool)
        free[1:-1] = True
        safe = np.where(free, beta, 1.0)
        d1 = np.where(free, 0.5 / np.sqrt(safe), 0.0)
        d2 = np.where(free, -0.25 / (safe * np.sqrt(safe)), 0.0)
        y = root[:-1] + root[1:]
        dy = np.column_stack([d1[:-1], d1[1:]])
        d2y = np.column_stack([d2[:-1], d2[1:]])
        return y, dy, d2y

    def _assemble(self, value: float, seg: np.ndarray, g: np.ndarray, h: np.ndarray,
                  gp: np.ndarray | None = None, hbp: np.ndarray | None = None, hpp: float = 0.0) -> Local:
        """Sum per-row pair derivatives g (K, 2), h (K, 2, 2) [and p parts] onto the free nodes."""
        size = self.s.size
        grad = np.bincount(seg, g[:, 0], size) + np.bincount(seg + 1, g[:, 1], size)
        diag = np.bincount(seg, h[:, 0, 0], size) + np.bincount(seg + 1, h[:, 1, 1], size)
        off = np.bincount(seg, h[:, 0, 1], size)
        local = Local(value, grad[1:-1], diag[1:-1], off[1:-2])
        if gp is not None:
            cross = np.bincount(seg, hbp[:, 0], size) + np.bincount(seg + 1, hbp[:, 1], size)
            local.grad_p = float(np.sum(gp))
            local.cross = cross[1:-1]
            local.pp = float(hpp)
        return local

    # ---------------------------------------------------------------- functions

    def duration(self, beta: np.ndarray) -> float:
        root = np.sqrt(beta)
        return float(np.sum(self.maps.gamma * self.ds / (root[:-1] + root[1:])))

    def duration_local(self, z: np.ndarray) -> Local:
        beta, _ = self.split(z)
        y, dy, d2y = self._sqrt_terms(beta)
        c = self.maps.gamma * self.ds
        value = float(np.sum(c / y))
        g = -(c / y**2)[:, None] * dy
        h = (2.0 * c / y**3)[:, None, None] * dy[:, :, None] * dy[:, None, :]
        h[:, 0, 0] -= c / y**2 * d2y[:, 0]
        h[:, 1, 1] -= c / y**2 * d2y[:, 1]
        return self._assemble(value, self._seg, g, h)

    def objective_value(self, z: np.ndarray) -> float:
        beta, p = self.split(z)
        if self.objective == "peak":
            return p
        if self.objective == "duration":
            return self.duration(beta)
        return self._integral(beta, order=0)

    def objective_local(self, z: np.ndarray) -> Local:
        beta, p = self.split(z)
        if self.objective == "duration":
            local = self.duration_local(z)
        elif self.objective == "integral":
            local = self._integral(beta, order=2)
        else:
            n = self.n
            local = Local(p, np.zeros(n), np.zeros(n), np.zeros(max(n - 1, 0)))
            local.grad_p = 1.0
        if self.has_peak and local.cross is None:
            local.cross = np.zeros(self.n)
        return local

    def _integral(self, beta: np.ndarray, order: int):
        """Σ_k Δt_k E_k with E_k = (|W⁺|² + W⁺·W⁻ + |W⁻|²)/3: exact when W is linear in time on the segment."""
        cost = self.cost
        n = self.ds.size
        k = self._seg
        gl, gr = cost.gain[:n], cost.gain[n:]
        wl = gl[:, :, 0] * beta[k, None] + gl[:, :, 1] * beta[k + 1, None] + cost.offset[:n]
        wr = gr[:, :, 0] * beta[k, None] + gr[:, :, 1] * beta[k + 1, None] + cost.offset[n:]
        energy = np.sum(wl * wl + wl * wr + wr * wr, axis=1)
        y, dy, d2y = self._sqrt_terms(beta)
        c = self.maps.gamma * self.ds / 3.0
        value = float(np.sum(c * energy / y))
        if order == 0:
            return value
        de = np.einsum("kd,kdi->ki", 2.0 * wl + wr, gl) + np.einsum("kd,kdi->ki", 2.0 * wr + wl, gr)
        d2e = cost.hessian
        g = c[:, None] * (de / y[:, None] - (energy / y**2)[:, None] * dy)
        h = d2e / y[:, None, None]
        h -= (de[:, :, None] * dy[:, None, :] + dy[:, :, None] * de[:, None, :]) / (y**2)[:, None, None]
        h += (2.0 * energy / y**3)[:, None, None] * dy[:, :, None] * dy[:, None, :]
        h[:, 0, 0] -= energy / y**2 * d2y[:, 0]
        h[:, 1, 1] -= energy / y**2 * d2y[:, 1]
        h *= c[:, None, None]
        return self._assemble(value, self._seg, g, h)

    def slacks(self, z: np.ndarray) -> list[np.ndarray]:
        """Per bound family, L² − ‖·‖² (or L² − q′²β); every entry > 0 inside."""
        beta, p = self.split(z)
        out = []
        for b in self.bounds:
            if isinstance(b, Bound):
                w = b.values(beta)
                square = b.limit**2 * {"fixed": 1.0, "linear": p * p, "square": p}[b.scale]
                out.append(square - np.sum(w * w, axis=1))
            else:
                out.append((p if b.scaled else 1.0) * b.limit - b.weight * beta[b.node])
        return out

    def feasible(self, z: np.ndarray) -> bool:
        return np.isfinite(self.barrier_value(z))

    def barrier_value(self, z: np.ndarray) -> float:
        """−Σ log(slack) − Σ log β_k; +inf outside."""
        beta, p = self.split(z)
        inner = beta[1:-1]
        if np.any(inner <= 0.0) or (self.has_peak and p <= 0.0):
            return np.inf
        total = -float(np.sum(np.log(inner)))
        for g in self.slacks(z):
            if not np.all(g > 0.0):
                return np.inf
            total -= float(np.sum(np.log(g)))
        return total

    def barrier_local(self, z: np.ndarray) -> Local:
        beta, p = self.split(z)
        n = self.n
        inner = beta[1:-1]
        local = Local(-float(np.sum(np.log(inner))), -1.0 / inner, 1.0 / inner**2, np.zeros(max(n - 1, 0)))
        if self.has_peak:
            local.cross = np.zeros(n)
        for b, slack in zip(self.bounds, self.slacks(z)):
            value = -float(np.sum(np.log(slack)))
            if isinstance(b, Bound):
                w = b.values(beta)
                dg = -2.0 * np.einsum("kd,kdi->ki", w, b.gain)  # ∂slack/∂(β_k, β_{k+1})
                hg = -2.0 * b.gram
                inv = 1.0 / slack
                g = -dg * inv[:, None]
                h = -hg * inv[:, None, None] + dg[:, :, None] * dg[:, None, :] * (inv**2)[:, None, None]
                if b.scaled:  # ∂slack/∂p and ∂²slack/∂p² of (pL)² or pL²
                    linear = b.scale == "linear"
                    dgp = 2.0 * p * b.limit**2 if linear else b.limit**2
                    d2gp = 2.0 * b.limit**2 if linear else 0.0
                    part = self._assemble(value, b.segment, g, h, -dgp * inv, dg * (dgp * inv**2)[:, None],
                                          float(np.sum(-d2gp * inv + (dgp * inv) ** 2)))
                else:
                    part = self._assemble(value, b.segment, g, h)
            else:
                inv = 1.0 / slack
                size = self.s.size
                grad = np.bincount(b.node, b.weight * inv, size)
                diag = np.bincount(b.node, (b.weight * inv) ** 2, size)
                part = Local(value, grad[1:-1], diag[1:-1], np.zeros(max(n - 1, 0)))
                if b.scaled:
                    cross = np.bincount(b.node, -b.weight * b.limit * inv**2, size)
                    part.grad_p = float(np.sum(-b.limit * inv))
                    part.cross = cross[1:-1]
                    part.pp = float(np.sum((b.limit * inv) ** 2))
            local = local.add(part)
        return local

    def worst(self, beta: np.ndarray) -> tuple[float, str, str, float]:
        """(largest ratio ‖·‖/L over the unscaled limit rows, its family label, its joint or "", its s) at β."""
        best = (0.0, "", "", 0.0)
        for b in self.bounds:
            if b.scaled:
                continue
            r = b.ratios(beta)
            if r.size and r.max() > best[0]:
                i = int(np.argmax(r))
                where = self.s[b.at[i]] if isinstance(b, Bound) else self.s[b.node[i]]
                best = (float(r[i]), b.label, b.names[i] if b.names else "", float(where))
        return best
