"""Every default of the planner, in one place.

:class:`PlannerSettings` holds how the methods plan (shared by every
method); :class:`RequestDefaults` what a request that leaves a field empty
asks for. The node's and the command line's parameter table
(:mod:`base_reaction_planner.parameters.schema`) takes its defaults from
here, so a Python caller, a node user and a CLI user get the same plan for
the same request.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from base_reaction_planner.core.errors import InvalidRequest
from base_reaction_planner.core.task import POSITION
from base_reaction_planner.core.timing.cycloid import ROOTS
from base_reaction_planner.core.timing.law import TIMING_LAWS

STEP_SOLVERS = ("newton", "hooke_jeeves")
"""Per-step optimisers of the stepwise methods: Newton on B at the step end, or the report's direct search."""

MIN_SAMPLE_INTERVALS = 64
"""The output grid has at least this many intervals: a motion shorter than 64 sample periods is sampled finer
(so that the cycloid's bound on |c| for the grid stays above c*, see :mod:`.timing.cycloid`)."""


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
    max_condition: float = 1e8  # cond(J_n) above this is a singular path (IK refuses it)
    near_singular_condition: float = 100.0  # a plan the output grid does not resolve where cond(J_n) exceeds this
    # is SINGULAR_PATH (the path's fault), else UNRESOLVED_MOTION (the method's motion is too fast for the grid)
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
    max_base_angular_momentum: float = 0.0  # limit on the arm's |L| about the base origin [N m s]; 0: none

    def __post_init__(self) -> None:
        for name in ("time_step", "sample_period", "ik_tolerance", "max_condition", "near_singular_condition"):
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
        for name, unit in (("max_base_force", "N"), ("max_base_moment", "N m"), ("max_base_angular_momentum", "N m s")):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0.0:
                raise InvalidRequest(f"{name} must be finite and >= 0 {unit} (0: no limit), got {value}")


@dataclass(frozen=True)
class RequestDefaults:
    """What a request gets for a field it leaves empty (the report's §8.1 example where it has one)."""

    duration: float = 2.0  # T [s]
    max_acceleration: float = 2.0  # bound on the tool's |v̇| [m/s²]
    max_angular_acceleration: float = 1.0  # task pose: bound on the tool's |ω̇| [rad/s²]
    task: str = POSITION  # "position" (the tool point) or "pose"
    method: str = "global"  # one of core.methods.METHODS
    cost: str = "combined"  # one of core.cost.COST_CASES


REQUEST_DEFAULTS = RequestDefaults()
