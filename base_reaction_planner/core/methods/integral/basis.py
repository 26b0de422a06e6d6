"""The redundant joints' motion of the global method: a clamped quintic B-spline, rest to rest.

q_r(t) = q_r(0) + Σ_f B_f(t) c_f per redundant joint, on breakpoints
0 = t₀ < … < t_K = T. The end conditions fix or tie coefficients, which keeps
every basis function local (at most p + 1 = 6 are non-zero at any t):

* q_r(0) given: c₀ = 0 (the offset is q_r(0));
* q̇_r(0) = 0: c₁ = c₀ = 0;  q̇_r(T) = 0: c_{n−1} = c_{n−2};
* with zero end accelerations also c₂ = 0 and c_{n−3} = c_{n−2}.

The free coefficients Θ are ordered basis-major (Θ[f, i]: function f, joint i),
so a quantity at one instant depends on a window of at most 6 r consecutive
parameters, and Hessians are banded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline

DEGREE = 5


def _reduction(full: int, zero_end_acceleration: bool) -> np.ndarray:
    """E (full × reduced): full coefficients = E · free coefficients, the end conditions built in."""
    first = 3 if zero_end_acceleration else 2  # c₀ = c₁ (= c₂) = 0
    tied = 3 if zero_end_acceleration else 2  # the last `tied` coefficients are equal
    free = full - first - (tied - 1)
    if free < 1:
        raise ValueError(f"a spline with {full} coefficients has no free ones under these end conditions")
    out = np.zeros((full, free))
    for k in range(free):
        out[first + k, k] = 1.0
    out[full - tied:, free - 1] = 1.0
    return out


@dataclass(frozen=True)
class SplineBasis:
    """Φ, Φ̇, Φ̈ of the free coefficients at N times, with each time's window of non-zero functions.

    ``values[n] @ Θ`` is q_r(t_n) − q_r(0) for Θ of shape (size, r).
    """

    breaks: np.ndarray  # (K + 1,) [s]
    values: np.ndarray  # (N, size)
    rates: np.ndarray  # (N, size) [1/s]
    accelerations: np.ndarray  # (N, size) [1/s²]
    window_start: np.ndarray  # (N,) first free function that may be non-zero at t_n
    zero_end_acceleration: bool
    knots: np.ndarray  # the clamped knot vector
    reduction: np.ndarray  # E (full × size): full coefficients = E Θ

    WIDTH = DEGREE + 1

    @classmethod
    def build(cls, t: np.ndarray, breaks: np.ndarray, zero_end_acceleration: bool) -> "SplineBasis":
        """The basis on ``breaks`` evaluated at times ``t`` (within [0, T])."""
        breaks = np.asarray(breaks, dtype=float)
        t = np.asarray(t, dtype=float)
        p = DEGREE
        duration = float(breaks[-1])
        knots = np.concatenate([np.zeros(p + 1), breaks[1:-1], np.full(p + 1, duration)])
        full = breaks.size - 1 + p
        spline = BSpline(knots, np.eye(full), p, extrapolate=False)
        reduction = _reduction(full, zero_end_acceleration)
        tt = np.clip(t, 0.0, duration)
        values = np.nan_to_num(spline(tt)) @ reduction
        rates = np.nan_to_num(spline.derivative(1)(tt)) @ reduction
        accelerations = np.nan_to_num(spline.derivative(2)(tt)) @ reduction
        interval = np.clip(np.searchsorted(breaks, tt, side="right") - 1, 0, breaks.size - 2)
        first = 3 if zero_end_acceleration else 2
        size = reduction.shape[1]
        start = np.clip(interval - first, 0, max(size - cls.WIDTH, 0))
        return cls(breaks, values, rates, accelerations, start, zero_end_acceleration, knots, reduction)

    @property
    def size(self) -> int:
        return self.values.shape[1]

    @property
    def intervals(self) -> int:
        return self.breaks.size - 1

    def stacked(self) -> np.ndarray:
        """(N, 3, size): Φ, Φ̇, Φ̈ stacked per time."""
        return np.stack([self.values, self.rates, self.accelerations], axis=1)

    def windows(self) -> tuple[np.ndarray, np.ndarray]:
        """(index (N, w) of each time's window, (N, 3, w) Φ, Φ̇, Φ̈ on it), w = min(6, size)."""
        width = min(self.WIDTH, self.size)
        index = self.window_start[:, None] + np.arange(width)[None, :]
        local = np.take_along_axis(self.stacked(), np.broadcast_to(index[:, None, :], (index.shape[0], 3, width)),
                                   axis=2)
        return index, local

    def gradient(self, per_time: np.ndarray) -> np.ndarray:
        """Σ_n (Φ_n ⊗ I)ᵀ g_n for per-time gradients g_n w.r.t. (q_r, q̇_r, q̈_r), shape (N, 3, r) → (size·r,)."""
        return np.einsum("naf,nai->fi", self.stacked(), per_time).ravel()

    def hessian(self, per_time: np.ndarray) -> np.ndarray:
        """Σ_n (Φ_n ⊗ I)ᵀ G_n (Φ_n ⊗ I) for per-time Hessians G_n, shape (N, 3, r, 3, r) → (size·r, size·r).

        Each time contributes a block on its window only (banded result).
        """
        r = per_time.shape[2]
        index, local = self.windows()
        width = index.shape[1]
        blocks = np.einsum("naf,naibj,nbg->nfigj", local, per_time, local, optimize=True)
        out = np.zeros((self.size, r, self.size, r))
        starts = self.window_start
        for start in np.unique(starts):
            block = blocks[starts == start].sum(axis=0)
            out[start:start + width, :, start:start + width, :] += block
        return out.reshape(self.size * r, self.size * r)

    def control_points(self, order: int) -> tuple[np.ndarray, np.ndarray]:
        """(M, times): the control points of the order-th derivative of q_r − q_r(0) are M Θ, at their
        Greville abscissae ``times`` [s]. A B-spline lies in the convex hull of its control points, so
        bounds on M Θ bound the derivative at every t, not only at samples."""
        p = DEGREE
        knots = self.knots
        matrix = self.reduction
        for k in range(order):
            degree = p - k
            inner = knots[k + 1:knots.size - k - 1]
            n = matrix.shape[0]
            span = inner[degree:degree + n - 1] - inner[:n - 1]
            diff = np.zeros((n - 1, n))
            rows = np.arange(n - 1)
            diff[rows, rows + 1] = degree / span
            diff[rows, rows] = -degree / span
            matrix = diff @ matrix
        degree = p - order
        inner = knots[order:knots.size - order]
        count = matrix.shape[0]
        times = np.array([inner[i + 1:i + degree + 1].mean() for i in range(count)])
        return matrix, times

    def fit(self, offsets: np.ndarray) -> np.ndarray:
        """Θ (size·r,) whose q_r(t) − q_r(0) best fits ``offsets`` (N, r) at the basis' times (least squares)."""
        theta, *_ = np.linalg.lstsq(self.values, offsets, rcond=None)
        return theta.ravel()
