"""A point-to-point planning problem: the arm, where it starts, where the tool goes, how fast."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from base_reaction_planner.core.errors import InfeasibleTiming, InvalidRequest, InvalidStartState
from base_reaction_planner.core.model.chain import SerialChain
from base_reaction_planner.core.model.kinematics import end_effector_pose, forward_kinematics
from base_reaction_planner.core.model.rotations import (
    QUATERNION_TOLERANCE,
    quaternion_matrix,
    quaternion_norm_error,
)
from base_reaction_planner.core.model.vectors import norm
from base_reaction_planner.core.path.line import StraightLinePath
from base_reaction_planner.core.path.pose import PosePath
from base_reaction_planner.core.redundancy import JointSplit, Resolver
from base_reaction_planner.core.settings import (
    MIN_SAMPLE_INTERVALS,
    REQUEST_DEFAULTS,
    PlannerSettings,
)
from base_reaction_planner.core.task import DIMENSIONS, POSE, POSITION, TASKS, TaskSpace
from base_reaction_planner.core.timing.cycloid import CycloidProfile, minimum_acceleration
from base_reaction_planner.core.timing.law import TimingLaw

POSE_MIN_JOINTS = 6
"""A pose task needs at least this many joints (J_n is 6 × 6)."""

BOUND_NOTE_TOLERANCE = 0.01
"""A plan remarks on an acceleration bound it does not reach (the grid bounds the cycloid's c) only when its
peak is more than this fraction below it: the output grid itself shows a cycloid's peak within about 1 %."""

ACCELERATION_BOUNDS = ("max_acceleration", "max_angular_acceleration")
"""The problem's bounds on the speed law, by field name."""


@dataclass(frozen=True)
class PathParameter:
    """The scalar s that the speed law drives along the path, from 0 to ``length``."""

    length: float  # L: the tool point's distance D [m], or the turn angle θ [rad] of a turn in place
    max_acceleration: float  # the bound on |s̈| [m/s² | rad/s²]
    unit: str  # "m" or "rad"
    bound: str  # which parameter sets the bound, for messages
    source: str = "max_acceleration"  # the field of the problem the bound comes from (ACCELERATION_BOUNDS)


@dataclass(frozen=True)
class PlanningProblem:
    """Move the end effector in a straight line from FK(start) to ``goal``, rest to rest.

    With ``task`` ``"pose"`` the tool frame also turns, about one fixed axis,
    from its start orientation to ``goal_orientation`` (None: it holds the
    start orientation), under the same normalised speed law (:mod:`.path.pose`).
    """

    chain: SerialChain
    start_positions: np.ndarray  # q₀ [rad | m], at rest
    goal: np.ndarray  # r_f in the base frame [m]
    duration: float  # T [s]
    max_acceleration: float  # |v̇|max [m/s²]
    redundant_joints: tuple[str, ...] = ("joint_1",)
    settings: PlannerSettings = field(default_factory=PlannerSettings)
    timing_law: TimingLaw | None = None  # s(t) along the line; None: the report's cycloid from the settings
    task: str = POSITION  # what the end effector follows: "position" (its point) or "pose" (point and orientation)
    goal_orientation: np.ndarray | None = None  # pose: the tool frame's (x, y, z, w) in the base frame; None: hold
    max_angular_acceleration: float = REQUEST_DEFAULTS.max_angular_acceleration  # pose: bound on |ω̇| [rad/s²]
    # of ACCELERATION_BOUNDS, those the caller left at a default (e.g. the node's parameter for a request's 0):
    # a bound the caller did not ask for is not remarked on when the plan stays below it
    default_bounds: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        # Malformed fields first (InvalidRequest), then the start state (InvalidStartState): the first two
        # steps of the error precedence (planner.validate has the whole order).
        self._check_task()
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
        object.__setattr__(self, "default_bounds", frozenset(self.default_bounds))
        low, high = self.chain.lower_limits, self.chain.upper_limits
        outside = (q0 < low) | (q0 > high)
        if np.any(outside):
            k = int(np.argmax(outside))
            raise InvalidStartState(
                f"start position of {self.chain.joint_names[k]} = {q0[k]:.6g} is outside its limits "
                f"[{low[k]:.6g}, {high[k]:.6g}]"
            )

    def _check_task(self) -> None:
        """The task fields, as :class:`InvalidRequest` (a malformed request, first in the error precedence)."""
        if self.task not in TASKS:
            raise InvalidRequest(f"unknown task {self.task!r}; known tasks: {', '.join(TASKS)}")
        alpha = float(self.max_angular_acceleration)
        if not np.isfinite(alpha) or alpha <= 0.0:
            raise InvalidRequest(f"max_angular_acceleration must be a finite number > 0 rad/s^2, got {alpha}")
        object.__setattr__(self, "max_angular_acceleration", alpha)
        if self.task == POSITION:
            if self.goal_orientation is not None:
                raise InvalidRequest("goal_orientation is given but the task is 'position' (the tool point only); "
                                     "ask for task 'pose' to turn the tool")
            return
        m = self.chain.dof
        if m < POSE_MIN_JOINTS:
            raise InvalidRequest(
                f"task 'pose' needs an arm of at least {POSE_MIN_JOINTS} joints to set the tool's position and "
                f"orientation; this arm has {m} ({', '.join(self.chain.joint_names)}): use task 'position'")
        if self.goal_orientation is not None:
            quat = np.asarray(self.goal_orientation, dtype=float)
            if quat.shape != (4,) or not np.all(np.isfinite(quat)):
                raise InvalidRequest(f"goal_orientation must be 4 finite numbers (x, y, z, w), got "
                                     f"{np.ravel(quat).tolist()}")
            if not np.any(quat):
                quat = None  # all zeros: hold the start orientation
            elif quaternion_norm_error(quat) > QUATERNION_TOLERANCE:
                raise InvalidRequest(
                    f"goal_orientation (x, y, z, w) = {quat.tolist()} is not a unit quaternion: its norm is "
                    f"{np.linalg.norm(quat):.6g}, more than {QUATERNION_TOLERANCE:g} from 1 (all zeros: hold the "
                    "start orientation)")
            else:
                quat = quat / np.linalg.norm(quat)
            object.__setattr__(self, "goal_orientation", quat)
        self.split()  # the redundant joints left for the pose (m − 6), before anything is planned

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
        """The goal is already reached: D ≤ ``ik_tolerance``, the accuracy every sample of a plan is held to
        (for a pose task the turn's angle too, in rad)."""
        tol = self.settings.ik_tolerance
        if self.distance > tol:
            return False
        return self.task == POSITION or self.path_geometry().angle <= tol

    @property
    def sample_spacing(self) -> float:
        """The output grid's spacing δ [s]: ``sample_period``, or T / MIN_SAMPLE_INTERVALS for shorter motions."""
        return min(self.settings.sample_period, self.duration / MIN_SAMPLE_INTERVALS)

    @property
    def start_rotation(self) -> np.ndarray:
        """R_i (3, 3): the tool frame's orientation at q₀, base frame."""
        return end_effector_pose(self.chain, self.start_positions)[:3, :3]

    @property
    def goal_rotation(self) -> np.ndarray:
        """R_f (3, 3): ``goal_orientation``, or R_i when it is None (the orientation is held)."""
        if self.goal_orientation is None:
            return self.start_rotation
        return quaternion_matrix(self.goal_orientation)

    def task_space(self) -> TaskSpace:
        return TaskSpace.of(self.task, self.chain)

    def path_geometry(self) -> StraightLinePath | PosePath:
        """The path without a timing law: :meth:`at` (targets and d/ds at path parameters s) only."""
        if self.task == POSE:
            return PosePath(self.start_point, self.goal, self.start_rotation, self.goal_rotation, None)
        return StraightLinePath(self.start_point, self.goal, None)

    def path_parameter(self) -> PathParameter:
        """What the speed law drives: L and the bound on |s̈|.

        The position task: s is the arc length, |s̈| ≤ ``max_acceleration``.
        A pose task: σ = s/L is shared by the point and the turn, so |v̇| =
        D|σ̈| ≤ ``max_acceleration`` and |ω̇| = θ|σ̈| ≤ ``max_angular_acceleration``
        (each where it moves) give |s̈| ≤ L min(A/D, α/θ); for a turn in place
        (D = 0) s is the angle, L = θ, |s̈| ≤ α.
        """
        geometry = self.path_geometry()
        distance = norm(self.goal - geometry.start)
        linear = PathParameter(distance, self.max_acceleration, "m", f"max_acceleration {self.max_acceleration:g} m/s^2")
        if self.task == POSITION:
            return linear
        angle, alpha = geometry.angle, self.max_angular_acceleration
        angular = f"max_angular_acceleration {alpha:g} rad/s^2"
        if angle == 0.0:
            return linear
        if distance == 0.0:
            return PathParameter(angle, alpha, "rad", angular, "max_angular_acceleration")
        if self.max_acceleration <= alpha * distance / angle:
            return linear
        return PathParameter(distance, alpha * distance / angle, "m",
                             f"{angular} (turning {angle:.6g} rad along {distance:.6g} m)", "max_angular_acceleration")

    def path(self) -> StraightLinePath | PosePath:
        """The straight line of §5 under ``timing_law``, by default the cycloid (eqs. 3–8); for a pose task
        with the tool's turn (:mod:`.path.pose`)."""
        param = self.path_parameter()
        law = self.timing_law
        if law is None:
            self._check_turn_timing()
            law = CycloidProfile.solve(self.duration, param.length, param.max_acceleration,
                                       self.settings.cycloid_root, resolution=self.sample_spacing)
        elif abs(law.distance - param.length) > 1e-12 * max(1.0, param.length) or law.duration != self.duration:
            raise InvalidRequest(f"timing law covers {law.distance:g} {param.unit} in {law.duration:g} s, the "
                                 f"problem {param.length:g} {param.unit} in {self.duration:g} s")
        return replace(self.path_geometry(), timing=law)

    def _check_turn_timing(self) -> None:
        """:class:`InfeasibleTiming` when no cycloid turns the tool by θ in T within ``max_angular_acceleration``."""
        if self.task != POSE:
            return
        angle = self.path_geometry().angle
        need = minimum_acceleration(angle, self.duration)
        if angle > 0.0 and self.max_angular_acceleration * (1.0 + 1e-12) < need:
            raise InfeasibleTiming(
                f"max_angular_acceleration {self.max_angular_acceleration:g} rad/s^2 is too low to turn the tool "
                f"{angle:g} rad in {self.duration:g} s with a cycloid: the smallest feasible "
                f"max_angular_acceleration is {need:.6g} rad/s^2")

    def notes(self) -> tuple[str, ...]:
        """What a plan of this problem should tell its user about the problem itself (not the method).

        A bound of the caller's own (not in :attr:`default_bounds`) that the cycloid does not reach, by more
        than :data:`BOUND_NOTE_TOLERANCE`, because the output grid bounds its c: the caller asked for that
        acceleration. A default bound the plan stays below is an upper limit kept, nothing to remark on
        (a longer motion than the default's peaks lower).
        """
        out = []
        law = self.path().timing
        if getattr(law, "capped", False):
            param = self.path_parameter()
            if (param.source not in self.default_bounds
                    and law.max_acceleration < (1.0 - BOUND_NOTE_TOLERANCE) * param.max_acceleration):
                out.append(
                    f"{param.bound} is not reached: the cycloid peaks at |s̈| = {law.max_acceleration:.6g} "
                    f"{param.unit}/s^2 (of {param.max_acceleration:.6g} {param.unit}/s^2 allowed), its c is bounded "
                    f"at {law.c:.6g} so that the output grid (every {self.sample_spacing:g} s) resolves the "
                    f"acceleration")
        if self.sample_spacing < self.settings.sample_period:
            out.append(f"output every {self.sample_spacing:.6g} s (T / {MIN_SAMPLE_INTERVALS}): a motion of "
                       f"{self.duration:g} s is shorter than {MIN_SAMPLE_INTERVALS} sample periods")
        return tuple(out)

    def split(self) -> JointSplit:
        """q_r and q_n: ``redundant_joints`` lists m − n joints; a pose task also takes the first m − 6 of the
        position task's m − 3."""
        names = tuple(self.redundant_joints)
        if self.task == POSE:
            m = self.chain.dof
            if len(names) == m - 3:
                names = names[:m - 6]
            elif len(names) != m - 6:
                raise InvalidRequest(
                    f"task 'pose' on a {m}-joint arm leaves {m - 6} redundant joint(s): robot.redundant_joints must "
                    f"name {m - 6}, or the position task's {m - 3} of which the pose task takes the first {m - 6}; "
                    f"got {list(names)}")
        return JointSplit.from_names(self.chain, names, DIMENSIONS[self.task])

    def resolver(self) -> Resolver:
        s = self.settings
        return Resolver(self.chain, self.split(), tolerance=s.ik_tolerance, max_condition=s.max_condition,
                        task=self.task_space())

    def sample_times(self) -> np.ndarray:
        """Output grid 0, δ, 2δ, …, T (δ = ``sample_spacing``; the last interval may be shorter)."""
        delta = self.sample_spacing
        count = int(np.floor(self.duration / delta + 1e-9))
        t = np.arange(count + 1) * delta
        t = t[t < self.duration - 1e-9 * max(1.0, self.duration)]
        return np.append(t, self.duration)
