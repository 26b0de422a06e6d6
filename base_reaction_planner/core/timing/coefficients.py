"""The base wrench along a fixed joint path is affine in s̈ and ṡ²: W = a(s) s̈ + b(s) ṡ² + c(s).

The end effector runs along the straight line r(s) = r_i + s u (eq. 9 with the
arc length s as parameter; for a pose task the path of :mod:`..path.pose`,
whose task coordinates are affine in s as well); the redundant joints follow a given path q_r(s)
(:class:`HeldRedundant`: q_r = q_r(0), the ``fixed`` method's). q(s) is the
exact IK of eq. (18); q′ = dq/ds and q″ = d²q/ds² are eqs. (19)–(20) at unit
path speed (v = u, v̇ = 0, q̇_r = q_r′) and unit path acceleration. With
q̇ = q′ ṡ and q̈ = q′ s̈ + q″ ṡ², Newton–Euler gives for every s

* c(s) = RNEA(q, 0, 0): the static wrench (gravity; zero in orbit),
* a(s) = RNEA(q, 0, q′) − c: the wrench per unit s̈,
* b(s) = RNEA(q, q′, q″) − c: the wrench per unit ṡ²,

and the same for the joint efforts; the arm's angular momentum about the
base origin is l(s) ṡ with l = L(q, q′) (momentum is linear in the joint
speeds). Joint speeds are q′ ṡ, joint
accelerations q′ s̈ + q″ ṡ². Everything in the base frame, moments about its
origin, W = [F₀, N₀] (6 components) [N, N m]; s [m].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from scipy.interpolate import BSpline, make_lsq_spline

from base_reaction_planner.core.model.newton_euler import inverse_dynamics, momentum
from base_reaction_planner.core.problem import PlanningProblem

TRACK_NODES = 17
"""IK continuation (sequential, keeps the start's branch) runs on this many nodes, the rest are batch Newton."""


class RedundantPath(Protocol):
    """The redundant joints as a function of the arc length: q_r(s), q_r′(s), q_r″(s), each (K, r)."""

    def evaluate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ...


@dataclass(frozen=True)
class HeldRedundant:
    """q_r(s) = q_r(0): the redundant joints held still (the ``fixed`` method)."""

    value: np.ndarray  # (r,) [rad | m]

    def evaluate(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        qr = np.tile(np.asarray(self.value, dtype=float), (s.size, 1))
        return qr, np.zeros_like(qr), np.zeros_like(qr)


@dataclass(frozen=True)
class SplineRedundant:
    """q_r(s) as a cubic least-squares B-spline in s, fitted to samples of another plan."""

    knots: np.ndarray
    coefficients: np.ndarray  # (n, r)

    @classmethod
    def fit(cls, s: np.ndarray, qr: np.ndarray, distance: float, intervals: int = 24) -> "SplineRedundant":
        """Fit samples (s_i, q_r,i), s_i non-decreasing on [0, distance], with knots dense at both ends."""
        s = np.asarray(s, dtype=float)
        qr = np.asarray(qr, dtype=float).reshape(s.size, -1)
        keep = np.concatenate([[True], np.diff(s) > 1e-12 * max(distance, 1.0)])
        s, qr = s[keep], qr[keep]
        while True:
            inner = distance * end_dense(np.arange(1, intervals) / intervals)
            inner = inner[(inner > s[0]) & (inner < s[-1])]
            knots = np.concatenate([[s[0]] * 4, inner, [s[-1]] * 4])
            try:
                spline = make_lsq_spline(s, qr, knots, k=3)
                return cls(spline.t, spline.c)
            except (ValueError, np.linalg.LinAlgError):  # too few samples between knots
                if intervals <= 1:
                    raise
                intervals //= 2

    def evaluate(self, s):
        spline = BSpline(self.knots, self.coefficients, 3, extrapolate=True)
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return spline(s), spline(s, 1), spline(s, 2)


def end_dense(x: np.ndarray) -> np.ndarray:
    """g(x) = (1 − cos πx)/2 on [0, 1]: nodes s = D g(k/N) are dense at both ends, where s ∝ t² at rest."""
    return 0.5 * (1.0 - np.cos(np.pi * np.asarray(x, dtype=float)))


@dataclass(frozen=True)
class PathCoefficients:
    """W = a s̈ + b ṡ² + c, τ = a_τ s̈ + b_τ ṡ² + c_τ, q̇ = q′ ṡ, q̈ = q′ s̈ + q″ ṡ² at nodes s (K,)."""

    s: np.ndarray  # (K,) [m]
    q: np.ndarray  # (K, m)
    dq: np.ndarray  # (K, m) q′ [rad/m | -]
    ddq: np.ndarray  # (K, m) q″
    wrench_a: np.ndarray  # (K, 6) [N s²/m, N s²]
    wrench_b: np.ndarray  # (K, 6)
    wrench_c: np.ndarray  # (K, 6) [N, N m]
    effort_a: np.ndarray  # (K, m)
    effort_b: np.ndarray  # (K, m)
    effort_c: np.ndarray  # (K, m)
    momentum_l: np.ndarray  # (K, 3) angular momentum per unit path speed [N m s² / m]: L = l ṡ

    @property
    def has_static_load(self) -> bool:
        """True when W or τ at rest is not zero (gravity)."""
        return bool(np.any(self.wrench_c != 0.0) or np.any(self.effort_c != 0.0))


def path_coefficients(problem: PlanningProblem, s: np.ndarray, redundant: RedundantPath | None = None,
                      q_guess: np.ndarray | None = None) -> PathCoefficients:
    """The coefficients at arc lengths ``s`` (increasing, from 0) along the problem's line.

    ``redundant`` defaults to the redundant joints held at their start values.
    IK keeps the start configuration's branch: continuation on a subset of the
    nodes, batch Newton on the rest (``q_guess``, if given, replaces both).
    Raises the resolver's :class:`SingularPath` / :class:`GoalUnreachable`.
    """
    s = np.asarray(s, dtype=float)
    resolver = problem.resolver()
    red, non = list(resolver.split.redundant), list(resolver.split.nonredundant)
    if redundant is None:
        redundant = HeldRedundant(problem.start_positions[red])
    targets, unit = problem.path_geometry().at(s)
    qr, dqr, ddqr = redundant.evaluate(s)
    if q_guess is None:
        coarse = np.unique(np.linspace(0, s.size - 1, min(TRACK_NODES, s.size)).round().astype(int))
        q_coarse = resolver.track(s[coarse], targets[coarse], qr[coarse], problem.start_positions)
        q_guess = np.column_stack([np.interp(s, s[coarse], q_coarse[:, j]) for j in range(q_coarse.shape[1])])
    q = resolver.solve_positions(s, targets, qr, q_guess[:, non])
    dq = resolver.velocities(q, unit, dqr)
    ddq = resolver.accelerations(q, dq, np.zeros_like(unit), ddqr)
    zero = np.zeros_like(q)
    chain = problem.chain
    static = inverse_dynamics(chain, q, zero, zero)
    per_acc = inverse_dynamics(chain, q, zero, dq)
    per_speed = inverse_dynamics(chain, q, dq, ddq)

    def wrench(d):
        return np.hstack([d.base_force, d.base_moment])

    c = wrench(static)
    return PathCoefficients(
        s=s, q=q, dq=dq, ddq=ddq,
        wrench_a=wrench(per_acc) - c, wrench_b=wrench(per_speed) - c, wrench_c=c,
        effort_a=per_acc.joint_efforts - static.joint_efforts,
        effort_b=per_speed.joint_efforts - static.joint_efforts,
        effort_c=static.joint_efforts,
        momentum_l=momentum(chain, q, dq)[1],
    )
