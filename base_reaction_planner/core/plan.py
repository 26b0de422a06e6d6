"""What every method returns: sampled joint motion, the base reaction it causes, a summary."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from base_reaction_planner.core.cost import CostWeights, Objective, combined_weights
from base_reaction_planner.core.model.kinematics import ChainFrames, chain_frames, chain_rates
from base_reaction_planner.core.model.newton_euler import (
    Dynamics,
    base_wrench,
    inverse_dynamics,
    momentum,
    momentum_of_motion,
)
from base_reaction_planner.core.problem import PlanningProblem


@dataclass(frozen=True)
class Jump:
    """A step change of joint velocity at ``time``: an impulse on the base.

    ``impulse_force`` = −ΔP [N s] and ``impulse_moment`` = −ΔL₀ [N m s] (about
    the base origin): what the arm delivers to the base in that instant.
    """

    time: float
    velocity_before: np.ndarray
    velocity_after: np.ndarray
    impulse_force: np.ndarray
    impulse_moment: np.ndarray


@dataclass(frozen=True)
class AccelerationStep:
    """A step change of joint acceleration at ``time``, velocities continuous: the base wrench steps with it.

    A sampled trajectory holds one side only: an output sample at ``time``
    carries the ``after`` side, for q̈ and for the wrench alike; except the
    last sample, whose step at T is back to rest after the motion (``after``
    is zero q̈, the arm held still), which carries the ``before`` side.
    """

    time: float  # [s]
    acceleration_before: np.ndarray  # q̈(t⁻), (m,) [rad/s² | m/s²]
    acceleration_after: np.ndarray  # q̈(t⁺)
    force_before: np.ndarray  # F₀(t⁻) [N]
    force_after: np.ndarray  # F₀(t⁺) [N]
    moment_before: np.ndarray  # N₀(t⁻) [N m]
    moment_after: np.ndarray  # N₀(t⁺) [N m]

    @cached_property
    def size(self) -> float:
        """max_i |Δq̈_i| [rad/s² | m/s²] (computed once: the summary and the checks ask for every step's)."""
        return float(np.max(np.abs(self.acceleration_after - self.acceleration_before)))


@dataclass(frozen=True)
class StepRecord:
    """The per-step optimiser's own view: (F₀, N₀) at each step end (left limit)."""

    time: np.ndarray  # (K,) [s]
    base_force: np.ndarray  # (K, 3) [N]
    base_moment: np.ndarray  # (K, 3) [N m]
    evaluations: np.ndarray  # (K,) cost evaluations per step


@dataclass(frozen=True)
class PlanSummary:
    """Figures of merit of a plan (SI units, base frame)."""

    peak_force: float
    peak_moment: float
    rms_force: float
    rms_moment: float
    cost_integral: float  # ∫B dt of the plan's own cost case
    cost_integrals: dict  # ∫B dt per case: "force" [N² s], "moment" [N² m² s], "momentum" [N² m² s³] (∫|L|² dt),
    # "combined" [s] when its weights are known
    impulse_count: int
    max_impulse_force: float  # largest |−ΔP| of one jump [N s]
    max_impulse_moment: float  # largest |−ΔL₀| of one jump [N m s]
    total_impulse_force: float  # Σ|−ΔP| over jumps [N s]
    total_impulse_moment: float  # Σ|−ΔL₀| over jumps [N m s]
    max_tracking_error: float  # max |r(t) − g(q)| over the samples [m]
    start_speed: float  # max |q̇_i| at t = 0
    end_speed: float  # max |q̇_i| of the last sample (for `report`: before its final stop, itself a jump)
    planning_time: float  # wall time [s]; for `combined` via plan_cases, with the force and moment plans it needs
    evaluations: int  # base-wrench evaluations spent planning
    acceleration_step_count: int = 0  # instants where q̈ steps (velocities continuous), e.g. `local`'s step boundaries
    max_acceleration_step: float = 0.0  # largest max_i |Δq̈_i| of one step [rad/s² | m/s²]
    max_force_step: float = 0.0  # largest |ΔF₀| of one step [N]
    max_moment_step: float = 0.0  # largest |ΔN₀| of one step [N m]
    max_orientation_error: float = 0.0  # pose task: max angle between the target and the tool's orientation [rad]
    peak_linear_momentum: float = 0.0  # max |P| of the arm, base held [kg m/s = N s]
    peak_angular_momentum: float = 0.0  # max |L| about the base origin, base held [kg m²/s = N m s]

    def as_dict(self) -> dict:
        return {k: (dict(v) if isinstance(v, dict) else v) for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class Plan:
    """A planned motion sampled on the output grid.

    ``base_force``/``base_moment`` are the RNEA of the sampled (q, q̇, q̈)
    exactly: what the base would feel if a controller followed the samples.
    """

    problem: PlanningProblem
    method: str
    cost: str
    weights: CostWeights
    time: np.ndarray  # (N,) [s]
    positions: np.ndarray  # (N, m)
    velocities: np.ndarray  # (N, m)
    accelerations: np.ndarray  # (N, m)
    ee_position: np.ndarray  # (N, 3) g(q) [m]
    ee_target: np.ndarray  # (N, 3) r(t) [m]
    base_force: np.ndarray  # (N, 3) F₀ [N]
    base_moment: np.ndarray  # (N, 3) N₀ [N m]
    joint_efforts: np.ndarray  # (N, m)
    summary: PlanSummary
    linear_momentum: np.ndarray  # (N, 3) the arm's P [N s], base held, base axes
    angular_momentum: np.ndarray  # (N, 3) the arm's L about the base origin [N m s], base axes
    jumps: tuple[Jump, ...] = ()
    steps: StepRecord | None = None
    executable: bool = True
    notes: tuple[str, ...] = field(default_factory=tuple)
    acceleration_steps: tuple[AccelerationStep, ...] = ()

    @property
    def joint_names(self) -> list[str]:
        return self.problem.chain.joint_names

    @property
    def base_frame(self) -> str:
        return self.problem.chain.base_frame

    def with_cost(self, cost: str, weights: CostWeights) -> "Plan":
        """The same motion judged by another cost case (for methods whose motion ignores the cost)."""
        own = integrate(self.time, weights.evaluate(self.base_force, self.base_moment, self.angular_momentum))
        return replace(self, cost=cost, weights=weights, summary=replace(self.summary, cost_integral=own))

    def with_combined_integral(self, weights: CostWeights) -> "Plan":
        """The same plan with ∫B dt of the combined case filled in."""
        integrals = dict(self.summary.cost_integrals)
        integrals["combined"] = integrate(self.time, weights.evaluate(self.base_force, self.base_moment))
        return replace(self, summary=replace(self.summary, cost_integrals=integrals))


def integrate(t: np.ndarray, y: np.ndarray) -> float:
    """Trapezoidal ∫ y dt on the output grid."""
    return float(np.trapezoid(y, t))


def mean_square(t: np.ndarray, vectors: np.ndarray) -> float:
    """Time average of |x|² over [t₀, t_N]."""
    return integrate(t, np.sum(vectors * vectors, axis=1)) / float(t[-1] - t[0])


def jump_at(problem: PlanningProblem, t: float, q: np.ndarray, before: np.ndarray, after: np.ndarray) -> Jump:
    """The impulse (−ΔP, −ΔL₀) that a velocity step before → after at q delivers to the base."""
    p0, l0 = momentum(problem.chain, q, before)
    p1, l1 = momentum(problem.chain, q, after)
    return Jump(float(t), np.array(before), np.array(after), -(p1 - p0)[0], -(l1 - l0)[0])


def rest_steps(problem: PlanningProblem, motion: "JointMotion",
               declared: tuple[AccelerationStep, ...] = ()) -> tuple[AccelerationStep, ...]:
    """The acceleration steps at the ends of a motion at rest there: from rest (q̈ = 0 before t = 0) to the first
    sample's q̈, and from the last sample's q̈ back to rest after T, where those are not zero and not ``declared``.

    A method whose joint accelerations are free at the ends (``global`` by default, ``local``'s first step, an
    optimised speed law whose s̈ steps from zero) starts and stops the base wrench with such a step.
    """
    t, q, qd, qdd = motion.time, motion.positions, motion.velocities, motion.accelerations
    scale = max(1.0, float(np.max(np.abs(qdd)))) if qdd.size else 1.0
    out = []
    for k in (0, t.size - 1):
        at_rest = float(np.max(np.abs(qd[k]))) <= 1e-12 * max(1.0, float(np.max(np.abs(qd))))
        if not at_rest or float(np.max(np.abs(qdd[k]))) <= 1e-9 * scale:
            continue
        if any(abs(s.time - t[k]) <= 1e-9 for s in declared):
            continue
        rest = np.zeros_like(qdd[k])
        sides = np.vstack([rest, qdd[k]]) if k == 0 else np.vstack([qdd[k], rest])
        force, moment = base_wrench(problem.chain, np.vstack([q[k], q[k]]), np.vstack([qd[k], qd[k]]), sides)
        out.append(AccelerationStep(float(t[k]), sides[0], sides[1], force[0], force[1], moment[0], moment[1]))
    return tuple(out)


def rest_step_note(steps: tuple[AccelerationStep, ...]) -> str:
    """What a plan says about its steps from and back to rest."""
    parts = [f"{'from rest at t = 0' if s.time == 0.0 else 'back to rest after T'} by up to {s.size:.4g} rad/s^2 "
             f"(base force by {float(np.linalg.norm(s.force_after - s.force_before)):.4g} N)" for s in steps]
    return ("the joint accelerations step " + " and ".join(parts) + ", counted in the summary's acceleration "
            "steps; the last point carries the acceleration before its step (m/s^2 for a prismatic joint)")


@dataclass(frozen=True)
class JointMotion:
    """Joint motion sampled at ``time`` (N,) [s]: q, q̇, q̈ (N, m) [rad | m and their rates]."""

    time: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray


def assemble(problem: PlanningProblem, method: str, objective: Objective, motion: JointMotion, started: float, *,
             evaluations: int = 0, jumps: tuple[Jump, ...] = (), steps: StepRecord | None = None,
             executable: bool = True, notes: tuple[str, ...] = (),
             acceleration_steps: tuple[AccelerationStep, ...] = (), frames: ChainFrames | None = None,
             dynamics: Dynamics | None = None, targets: np.ndarray | None = None) -> Plan:
    """A method's motion as a :class:`Plan`: the base reaction (Newton–Euler) at every sample, and the summary.

    ``started`` = time.perf_counter() when the method started; ``evaluations``:
    base-wrench evaluations it spent; the rest is what the method knows of its
    own motion (velocity jumps, its step record, acceleration steps, notes). The steps from and back to rest at
    the ends (:func:`rest_steps`) are added here, for every method.
    A method that has already computed them at the samples passes the frames of q, the dynamics of
    (q, q̇, q̈) and the path's targets r(t) (``problem.path().evaluate(t)[0]``); they are computed here otherwise.
    """
    t, q, qd, qdd = motion.time, motion.positions, motion.velocities, motion.accelerations
    ends = rest_steps(problem, motion, tuple(acceleration_steps))
    acceleration_steps = tuple(sorted(tuple(acceleration_steps) + ends, key=lambda s: s.time))
    if ends:
        notes = tuple(notes) + (rest_step_note(ends),)
    dyn = inverse_dynamics(problem.chain, q, qd, qdd) if dynamics is None else dynamics
    targets = problem.path().evaluate(t)[0] if targets is None else targets
    frames = chain_frames(problem.chain, q) if frames is None else frames
    linear_momentum, angular_momentum = momentum_of_motion(problem.chain, chain_rates(problem.chain, frames, qd))
    summary = summarise(problem, objective, motion, dyn.base_force, dyn.base_moment, frames, targets, started,
                        evaluations, tuple(jumps), tuple(acceleration_steps), angular_momentum)
    summary = replace(summary, peak_linear_momentum=float(np.max(np.linalg.norm(linear_momentum, axis=1))),
                      peak_angular_momentum=float(np.max(np.linalg.norm(angular_momentum, axis=1))))
    return Plan(
        problem=problem,
        method=method,
        cost=objective.cost,
        weights=objective.weights,
        time=t,
        positions=q,
        velocities=qd,
        accelerations=qdd,
        ee_position=frames.ee_position,
        ee_target=targets[:, :3],
        base_force=dyn.base_force,
        base_moment=dyn.base_moment,
        joint_efforts=dyn.joint_efforts,
        summary=summary,
        linear_momentum=linear_momentum,
        angular_momentum=angular_momentum,
        jumps=tuple(jumps),
        steps=steps,
        executable=executable,
        notes=tuple(notes) + problem.notes(),
        acceleration_steps=tuple(acceleration_steps),
    )


def summarise(problem: PlanningProblem, objective: Objective, motion: JointMotion, force: np.ndarray,
              moment: np.ndarray, frames, targets: np.ndarray, started: float, evaluations: int,
              jumps: tuple[Jump, ...], acceleration_steps: tuple[AccelerationStep, ...],
              angular_momentum: np.ndarray) -> PlanSummary:
    """The figures of merit of a sampled motion, its base wrench (F₀, N₀ (N, 3), base frame) and the arm's angular
    momentum L about the base origin (N, 3)."""
    t, qd = motion.time, motion.velocities
    fmag, nmag = np.linalg.norm(force, axis=1), np.linalg.norm(moment, axis=1)
    duration = float(t[-1] - t[0])
    integrals = {"force": integrate(t, fmag**2), "moment": integrate(t, nmag**2),
                 "momentum": integrate(t, np.sum(angular_momentum * angular_momentum, axis=1))}
    if objective.combined is not None:
        integrals["combined"] = integrate(t, objective.combined.evaluate(force, moment))
    jf = [float(np.linalg.norm(j.impulse_force)) for j in jumps]
    jm = [float(np.linalg.norm(j.impulse_moment)) for j in jumps]
    return PlanSummary(
        peak_force=float(fmag.max()),
        peak_moment=float(nmag.max()),
        rms_force=float(np.sqrt(integrals["force"] / duration)),
        rms_moment=float(np.sqrt(integrals["moment"] / duration)),
        cost_integral=integrate(t, objective.weights.evaluate(force, moment, angular_momentum)),
        cost_integrals=integrals,
        impulse_count=len(jumps),
        max_impulse_force=max(jf, default=0.0),
        max_impulse_moment=max(jm, default=0.0),
        total_impulse_force=float(sum(jf)),
        total_impulse_moment=float(sum(jm)),
        max_tracking_error=float(np.max(np.linalg.norm(frames.ee_position - targets[:, :3], axis=1))),
        start_speed=float(np.max(np.abs(qd[0]))),
        end_speed=float(np.max(np.abs(qd[-1]))),
        planning_time=time.perf_counter() - started,
        evaluations=int(evaluations),
        acceleration_step_count=len(acceleration_steps),
        max_acceleration_step=max((a.size for a in acceleration_steps), default=0.0),
        max_force_step=max((float(np.linalg.norm(a.force_after - a.force_before)) for a in acceleration_steps),
                           default=0.0),
        max_moment_step=max((float(np.linalg.norm(a.moment_after - a.moment_before)) for a in acceleration_steps),
                            default=0.0),
        max_orientation_error=float(np.max(problem.task_space().orientation_error(targets, frames))),
    )


def combined_from(force_plan: Plan, moment_plan: Plan) -> CostWeights:
    """Eqs. (38)–(39): weights from the ``force`` and ``moment`` plans of one method."""
    return combined_weights(
        mean_square(force_plan.time, force_plan.base_force),
        mean_square(moment_plan.time, moment_plan.base_moment),
    )
