"""A point-to-point planning request and the settings every method shares."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .model.chain import SerialChain
from .path.cycloid import ROOTS, CycloidProfile
from .errors import InvalidRequest, InvalidStartState
from .model.kinematics import forward_kinematics
from .model.vectors import norm
from .path.line import StraightLinePath
from .path.timing import TIMING_LAWS, TimingLaw
from .redundancy import JointSplit, Resolver


STEP_SOLVERS = ("newton", "hooke_jeeves")

MIN_SAMPLE_INTERVALS = 64
"""The output grid has at least this many intervals: a motion shorter than 64 sample periods is sampled finer
(so that the cycloid's bound on |c| for the grid stays above c*, see path.cycloid)."""


@dataclass(frozen=True)
class HookeJeevesOptions:
    """Direct search of §6.5: initial step [rad/s per coefficient], stop below ``tolerance``."""

    initial_step: float = 0.1
    tolerance: float = 1e-7
    max_evaluations: int = 2000


@dataclass(frozen=True)
class PlannerSettings:
    """Settings shared by the methods; defaults are the report's where it has one."""

    time_step: float = 0.1  # optimisation step Δt [s] (§8.3)
    sample_period: float = 0.01  # output grid [s], independent of Δt
    cycloid_root: str = "upper"  # "upper": the report's c; "lower": the other root
    shape_degree: int = 1  # k in f = [1, t, …, t^k], eq. (25); the report: 1
    ik_tolerance: float = 1e-10  # |r(t) − g(q)| [m] every sample must meet
    max_condition: float = 1e8  # cond(J_n) above this is a singular path
    local_brake_time: float = 0.5  # `local`: length of the terminal braking phase [s]
    step_solver: str = "newton"  # `local`'s per-step optimiser: "newton" or "hooke_jeeves"
    report_step_solver: str = "hooke_jeeves"  # `report`'s: Hooke–Jeeves, as the report did, or "newton"
    hooke_jeeves: HookeJeevesOptions = field(default_factory=HookeJeevesOptions)
    global_intervals: int = 8  # `global`: spline intervals of the first level
    global_max_intervals: int = 128  # `global`: refinement stops here at the latest
    global_tolerance: float = 1e-4  # `global`: relative change of J that ends refinement
    global_zero_end_acceleration: bool = False  # `global`: q̈ = 0 at both ends too (slower convergence)
    timing: str = "cycloid"  # speed law along the line: one of TIMING_LAWS (core/timing)
    timing_zero_end_acceleration: bool = False  # optimised laws: s̈ = 0 at both ends too
    max_base_force: float = 0.0  # limit on |F₀| [N] every plan must keep; 0: none
    max_base_moment: float = 0.0  # limit on |N₀| [N m]; 0: none

    def __post_init__(self) -> None:
        for name in ("time_step", "sample_period", "ik_tolerance", "max_condition"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0.0:
                raise InvalidRequest(f"{name} must be a finite number > 0, got {value}")
        if not np.isfinite(self.local_brake_time) or self.local_brake_time < 0.0:
            raise InvalidRequest(f"local_brake_time must be finite and >= 0 s, got {self.local_brake_time}")
        if self.cycloid_root not in ROOTS:
            raise InvalidRequest(f"cycloid_root must be one of {ROOTS}, got {self.cycloid_root!r}")
        if int(self.shape_degree) != self.shape_degree or self.shape_degree < 0:
            raise InvalidRequest(f"shape_degree must be an integer >= 0, got {self.shape_degree}")
        if int(self.global_intervals) != self.global_intervals or self.global_intervals < 2:
            raise InvalidRequest(f"global_intervals must be an integer >= 2, got {self.global_intervals}")
        if self.global_max_intervals < self.global_intervals:
            raise InvalidRequest("global_max_intervals must be >= global_intervals")
        if not np.isfinite(self.global_tolerance) or self.global_tolerance <= 0.0:
            raise InvalidRequest(f"global_tolerance must be a finite number > 0, got {self.global_tolerance}")
        for name in ("step_solver", "report_step_solver"):
            if getattr(self, name) not in STEP_SOLVERS:
                raise InvalidRequest(f"{name} must be 'newton' or 'hooke_jeeves', got {getattr(self, name)!r}")
        if self.timing not in TIMING_LAWS:
            raise InvalidRequest(f"unknown timing {self.timing!r}; known timings: {', '.join(TIMING_LAWS)}")
        for name, unit in (("max_base_force", "N"), ("max_base_moment", "N m")):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0.0:
                raise InvalidRequest(f"{name} must be finite and >= 0 {unit} (0: no limit), got {value}")


@dataclass(frozen=True)
class PlanningProblem:
    """Move the end effector in a straight line from FK(start) to ``goal``, rest to rest."""

    chain: SerialChain
    start_positions: np.ndarray  # q₀ [rad | m], at rest
    goal: np.ndarray  # r_f in the base frame [m]
    duration: float  # T [s]
    max_acceleration: float  # |v̇|max [m/s²]
    redundant_joints: tuple[str, ...] = ("joint_1",)
    settings: PlannerSettings = field(default_factory=PlannerSettings)
    timing_law: TimingLaw | None = None  # s(t) along the line; None: the report's cycloid from the settings

    def __post_init__(self) -> None:
        # Malformed fields first (InvalidRequest), then the start state (InvalidStartState): the first two
        # steps of the error precedence (planner.validate has the whole order).
        q0 = np.asarray(self.start_positions, dtype=float)
        if q0.shape != (self.chain.dof,):
            raise InvalidRequest(
                f"start_positions needs {self.chain.dof} values ({', '.join(self.chain.joint_names)}), got {q0.size}"
            )
        if not np.all(np.isfinite(q0)):
            raise InvalidRequest(f"start_positions must be finite, got {q0.tolist()}")
        goal = np.asarray(self.goal, dtype=float)
        if goal.shape != (3,) or not np.all(np.isfinite(goal)):
            raise InvalidRequest(f"goal must be 3 finite coordinates [m], got {np.ravel(goal).tolist()}")
        for name in ("duration", "max_acceleration"):
            value = float(getattr(self, name))
            if not np.isfinite(value) or value <= 0.0:
                raise InvalidRequest(f"{name} must be a finite number > 0, got {value}")
            object.__setattr__(self, name, value)
        object.__setattr__(self, "start_positions", q0)
        object.__setattr__(self, "goal", goal)
        object.__setattr__(self, "redundant_joints", tuple(self.redundant_joints))
        low, high = self.chain.lower_limits, self.chain.upper_limits
        outside = (q0 < low) | (q0 > high)
        if np.any(outside):
            k = int(np.argmax(outside))
            raise InvalidStartState(
                f"start position of {self.chain.joint_names[k]} = {q0[k]:.6g} is outside its limits "
                f"[{low[k]:.6g}, {high[k]:.6g}]"
            )

    @property
    def start_point(self) -> np.ndarray:
        """r_i = g(q₀) [m]."""
        return forward_kinematics(self.chain, self.start_positions)

    @property
    def distance(self) -> float:
        """D = |r_f − r_i| [m]."""
        return norm(self.goal - self.start_point)

    @property
    def is_zero_motion(self) -> bool:
        """The goal is already reached: D ≤ ``ik_tolerance``, the accuracy every sample of a plan is held to."""
        return self.distance <= self.settings.ik_tolerance

    @property
    def sample_spacing(self) -> float:
        """The output grid's spacing δ [s]: ``sample_period``, or T / MIN_SAMPLE_INTERVALS for shorter motions."""
        return min(self.settings.sample_period, self.duration / MIN_SAMPLE_INTERVALS)

    def path(self) -> StraightLinePath:
        """The straight line of §5 under ``timing_law``, by default the cycloid (eqs. 3–8).

        The cycloid is resolved by the output grid (``resolution``: see
        :mod:`.path.cycloid`); raises :class:`InfeasibleTiming` when no
        cycloid meets the duration and acceleration bound.
        """
        start = self.start_point
        distance = norm(self.goal - start)
        law = self.timing_law
        if law is None:
            law = CycloidProfile.solve(self.duration, distance, self.max_acceleration, self.settings.cycloid_root,
                                       resolution=self.sample_spacing)
        elif abs(law.distance - distance) > 1e-12 * max(1.0, distance) or law.duration != self.duration:
            raise InvalidRequest(f"timing law covers {law.distance:g} m in {law.duration:g} s, the problem "
                                 f"{distance:g} m in {self.duration:g} s")
        return StraightLinePath(start, self.goal, law)

    def notes(self) -> tuple[str, ...]:
        """What a plan of this problem should tell its user about the problem itself (not the method)."""
        out = []
        law = self.path().timing
        if getattr(law, "capped", False):
            out.append(
                f"the cycloid's c is bounded at {law.c:.6g} so that the output grid (every {self.sample_spacing:g} s) "
                f"resolves the acceleration: peak |v̇| = {law.max_acceleration:.6g} m/s^2, below the requested "
                f"max_acceleration {self.max_acceleration:g} m/s^2"
            )
        if self.sample_spacing < self.settings.sample_period:
            out.append(f"output every {self.sample_spacing:.6g} s (T / {MIN_SAMPLE_INTERVALS}): a motion of "
                       f"{self.duration:g} s is shorter than {MIN_SAMPLE_INTERVALS} sample periods")
        return tuple(out)

    def split(self) -> JointSplit:
        return JointSplit.from_names(self.chain, self.redundant_joints)

    def resolver(self) -> Resolver:
        s = self.settings
        return Resolver(self.chain, self.split(), tolerance=s.ik_tolerance, max_condition=s.max_condition)

    def sample_times(self) -> np.ndarray:
        """Output grid 0, δ, 2δ, …, T (δ = ``sample_spacing``; the last interval may be shorter)."""
        delta = self.sample_spacing
        count = int(np.floor(self.duration / delta + 1e-9))
        t = np.arange(count + 1) * delta
        t = t[t < self.duration - 1e-9 * max(1.0, self.duration)]
        return np.append(t, self.duration)
