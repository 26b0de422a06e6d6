"""The parameter table: every parameter of the node and the command line, declared once.

Each entry gives its name, kind (``float``, ``int``, ``bool``, ``str``,
``float[]``, ``str[]``), default, description, bounds and allowed values.
Defaults are not written here but taken from where they live: the
planner's settings and request defaults (:mod:`base_reaction_planner.core.settings`)
and the report's arm (:mod:`base_reaction_planner.core.model.reference_arm`).
Nested params-file keys are dotted names (``robot.dh_a``), as ROS 2 does.
Besides this table, the family ``joint_limits.<joint>.<field>`` (MoveIt's
joint_limits.yaml layout, :mod:`base_reaction_planner.core.model.joint_limits`) is accepted.

``scope`` is ``planning`` for what changes a plan and ``node`` for what only
the ROS node uses (the command line accepts and ignores those, so both can
read one file).
"""

from __future__ import annotations

from dataclasses import dataclass

from base_reaction_planner.core.cost import COST_CASES
from base_reaction_planner.core.model import reference_arm
from base_reaction_planner.core.model.chain import NO_LIMIT, PRISMATIC, REVOLUTE
from base_reaction_planner.core.planner import METHODS
from base_reaction_planner.core.settings import REQUEST_DEFAULTS, STEP_SOLVERS, PlannerSettings
from base_reaction_planner.core.task import TASKS
from base_reaction_planner.core.timing.cycloid import ROOTS
from base_reaction_planner.core.timing.law import TIMING_LAWS

NODE_NAME = "base_reaction_planner"
"""The node's name, and the key of its section in a params file."""
PUBLISH_MODES = ("realtime", "burst")
"""How the node plays back a plan's predicted base wrench."""
CONTROLLER_INTERFACES = ("action", "topic")
"""How the node hands a trajectory to the arm's controller (``controller.interface``)."""
KINDS = ("float", "int", "bool", "str", "float[]", "str[]")
SIZES = {
    "": "",
    "3": "3 values",
    "per joint": "one value per joint of the arm",
    "3 per joint": "3 values per joint of the arm",
    "6 per joint": "6 values per joint of the arm",
    "6": "6 values",
    "redundant": "names of the arm's joints, (number of joints - 3) of them; task pose: (number of joints - 6), "
                 "or the first of the (number of joints - 3)",
}
"""How many values an array parameter holds (``ParameterSpec.size``), in words."""


class ConfigError(ValueError):
    """A params file or parameter value that cannot be used."""


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter: kind, default, meaning, bounds (``low``, ``high``), allowed values, scope."""

    name: str
    default: object
    kind: str
    description: str
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()
    size: str = ""  # arrays: a key of SIZES
    scope: str = "planning"  # "planning" or "node" (the ROS node only)

    def __post_init__(self) -> None:
        if self.kind not in KINDS or self.scope not in ("planning", "node") or self.size not in SIZES:
            raise ValueError(f"parameter {self.name!r}: kind {self.kind!r} / scope {self.scope!r} / size {self.size!r}")

    @property
    def constraints(self) -> str:
        """What a value must be besides its kind and range, in words ('' if nothing)."""
        out = []
        if self.choices:
            each = "each entry " if self.kind.endswith("[]") else ""
            out.append(f"{each}one of: {', '.join(self.choices)}")
        if self.size:
            out.append(SIZES[self.size])
        return "; ".join(out)


_SETTINGS = PlannerSettings()


def _setting(name: str, kind: str, description: str, **bounds) -> ParameterSpec:
    """A parameter whose default is the planner settings' field of the same name."""
    return ParameterSpec(name, getattr(_SETTINGS, name), kind, description, **bounds)


def _request(name: str, kind: str, description: str, **bounds) -> ParameterSpec:
    """A parameter whose default is the request default of the same name."""
    return ParameterSpec(name, getattr(REQUEST_DEFAULTS, name), kind, description, **bounds)


def _dh_defaults() -> dict[str, list]:
    """The robot.* DH-table defaults: the report's arm."""
    rows = reference_arm.dh_rows()
    inertias = []
    for row in rows:
        i = row.inertial.inertia
        inertias += [i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2]]
    return {
        "robot.joint_names": [row.name for row in rows],
        "robot.joint_types": [row.joint_type for row in rows],
        "robot.dh_a": [row.a for row in rows],
        "robot.dh_alpha": [row.alpha for row in rows],
        "robot.dh_d": [row.d for row in rows],
        "robot.dh_theta": [row.theta for row in rows],
        "robot.base_xyz": [float(v) for v in reference_arm.BASE_TRANSFORM[:3, 3]],
        "robot.masses": [row.inertial.mass for row in rows],
        "robot.centers_of_mass": [float(v) for row in rows for v in row.inertial.com],
        "robot.inertias": [float(v) for v in inertias],
    }


_DH = _dh_defaults()
_JOINTS = len(_DH["robot.joint_names"])


def _robot(name: str, kind: str, description: str, **kw) -> ParameterSpec:
    return ParameterSpec(name, _DH[name], kind, description, **kw)


PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("robot_description", "", "str", "the robot's URDF (XML text); empty: the DH table (robot.joint_names "
                  "... robot.velocity_limits)"),
    ParameterSpec("robot.base_link", "", "str", "URDF: the chain's root link (empty: the URDF's root link)"),
    ParameterSpec("robot.tip_link", "", "str", "URDF: the chain's tip link"),
    ParameterSpec("robot.base_frame", "", "str", "frame of the base; wrench and goal are in it (empty: the chain's "
                  "root link with a URDF, base_link with the DH table)"),
    _robot("robot.joint_names", "str[]", "joint names, base outwards"),
    _robot("robot.joint_types", "str[]", "revolute or prismatic, one per joint", choices=(REVOLUTE, PRISMATIC), size="per joint"),
    _robot("robot.dh_a", "float[]", "standard DH a_i [m]", size="per joint"),
    _robot("robot.dh_alpha", "float[]", "standard DH alpha_i [rad]", size="per joint"),
    _robot("robot.dh_d", "float[]", "standard DH d_i [m] (offset for prismatic joints)", size="per joint"),
    _robot("robot.dh_theta", "float[]", "standard DH theta_i [rad] (offset for revolute joints)", size="per joint"),
    _robot("robot.base_xyz", "float[]", "frame 0 in the base frame: translation [m] (A0)", size="3"),
    ParameterSpec("robot.base_rpy", [0.0, 0.0, 0.0], "float[]", "frame 0 in the base frame: roll, pitch, yaw [rad]", size="3"),
    ParameterSpec("robot.tool_xyz", [0.0, 0.0, 0.0], "float[]", "end-effector point in the last frame [m]", size="3"),
    _robot("robot.masses", "float[]", "mass of body i (moves with frame i) [kg]", size="per joint"),
    _robot("robot.centers_of_mass", "float[]", "x, y, z of each body's centre of mass in its own frame [m], 3 per body", size="3 per joint"),
    _robot("robot.inertias", "float[]", "ixx, ixy, ixz, iyy, iyz, izz of each body about its centre of mass, own "
           "frame axes [kg m^2], 6 per body", size="6 per joint"),
    ParameterSpec("robot.position_lower", [-NO_LIMIT] * _JOINTS, "float[]",
                  f"lower joint position limits [rad or m]; -{NO_LIMIT:g} or below: none", size="per joint"),
    ParameterSpec("robot.position_upper", [NO_LIMIT] * _JOINTS, "float[]",
                  f"upper joint position limits [rad or m]; {NO_LIMIT:g} or above: none", size="per joint"),
    ParameterSpec("robot.velocity_limits", [NO_LIMIT] * _JOINTS, "float[]",
                  f"joint speed limits [rad/s or m/s], > 0; {NO_LIMIT:g} or above: none", size="per joint"),
    ParameterSpec("robot.gravity", [0.0, 0.0, 0.0], "float[]", "gravity in the base frame [m/s^2]; zero in orbit", size="3"),
    ParameterSpec("robot.redundant_joints", ["joint_1"], "str[]", "the redundant joints q_r (m - 3 of them; task pose: "
                  "m - 6, or the first m - 6 of the m - 3)", size="redundant"),
    ParameterSpec("start_positions", [float(v) for v in reference_arm.START_POSITIONS], "float[]",
                  "start configuration used when a request and joint_states give none [rad or m]", size="per joint"),
    ParameterSpec("goal", [float(v) for v in reference_arm.GOAL_POINT], "float[]",
                  "default end-effector goal in the base frame [m] (CLI)", size="3"),
    _request("duration", "float", "default motion time T [s]", low=1e-3, high=1e4),
    _request("max_acceleration", "float", "default bound on the end-effector acceleration [m/s^2]", low=1e-9, high=1e6),
    _request("task", "str", "default task: position (the tool point follows the line) or pose (the tool's orientation "
             "too: held, or turned to goal_orientation; arms of 6 joints or more)", choices=TASKS),
    _request("max_angular_acceleration", "float", "default bound on the tool's angular acceleration |omega_dot| for "
             "task pose [rad/s^2]", low=1e-9, high=1e6),
    _setting("time_step", "float", "default optimisation step of the per-step methods [s]", low=1e-4, high=1e3),
    _request("cost", "str", "default cost case (momentum: the integral of |L|^2, the arm's angular momentum about "
             "the base origin; method global with timing cycloid optimises it, local per step, fixed and pinv answer it)",
             choices=COST_CASES),
    _request("method", "str", "default planning method", choices=METHODS),
    _setting("sample_period", "float", "output sample spacing [s]", low=1e-4, high=10.0),
    _setting("cycloid_root", "str", "cycloid root: upper (report's c) or lower", choices=ROOTS),
    _setting("shape_degree", "int", "degree k of the shape functions f = [1, t, ..., t^k]", low=0, high=6),
    _setting("ik_tolerance", "float", "end-effector tracking tolerance [m]", low=1e-14, high=1e-3),
    _setting("max_condition", "float", "cond(J_n) above this is a singular path", low=10.0, high=1e16),
    _setting("near_singular_condition", "float", "a plan its output grid does not resolve is singular_path where "
             "cond(J_n) exceeds this there, else unresolved_motion (too fast for sample_period)", low=1.0, high=1e16),
    _setting("local_brake_time", "float", "local method: terminal braking phase [s]", low=0.0, high=1e4),
    _setting("step_solver", "str", "local method's per-step optimiser", choices=STEP_SOLVERS),
    _setting("report_step_solver", "str", "report method's per-step optimiser (the report: hooke_jeeves)",
             choices=STEP_SOLVERS),
    ParameterSpec("hooke_jeeves.initial_step", _SETTINGS.hooke_jeeves.initial_step, "float",
                  "Hooke-Jeeves initial step", low=1e-9, high=1e3),
    ParameterSpec("hooke_jeeves.tolerance", _SETTINGS.hooke_jeeves.tolerance, "float", "Hooke-Jeeves final step",
                  low=1e-15, high=1.0),
    ParameterSpec("hooke_jeeves.max_evaluations", _SETTINGS.hooke_jeeves.max_evaluations, "int",
                  "Hooke-Jeeves evaluations per step", low=10, high=10**7),
    _setting("global_intervals", "int", "global method: spline intervals of the first refinement level",
             low=2, high=4096),
    _setting("global_max_intervals", "int", "global method: refinement stops here at the latest", low=2, high=65536),
    _setting("global_tolerance", "float", "global method: relative change of J that ends refinement",
             low=1e-12, high=1.0),
    _setting("global_zero_end_acceleration", "bool",
             "global method: also zero joint accelerations (and so base reaction) at both ends"),
    _setting("timing", "str", "default speed law along the line: the report's cycloid, or optimised for the base "
             "(optimal: least integral cost; min_peak: least peak; time_optimal: fastest within the limits)",
             choices=TIMING_LAWS),
    _setting("timing_zero_end_acceleration", "bool",
             "optimised speed laws: also zero path acceleration (and so base reaction) at both ends"),
    _setting("max_base_force", "float", "default limit on the base force |F0| every plan keeps [N]; 0: none",
             low=0.0, high=NO_LIMIT),
    _setting("max_base_moment", "float", "default limit on the base moment |N0| every plan keeps [N m]; 0: none",
             low=0.0, high=NO_LIMIT),
    _setting("max_base_angular_momentum", "float", "default limit on the arm's angular momentum |L| about the base "
             "origin every plan keeps [N m s] (what the attitude control must absorb); 0: none", low=0.0, high=NO_LIMIT),
    ParameterSpec("base.mass", 0.0, "float", "the spacecraft body the arm is mounted on: its mass [kg]; 0: no body "
                  "given, no free-floating prediction", low=0.0, high=NO_LIMIT),
    ParameterSpec("base.center_of_mass", [0.0, 0.0, 0.0], "float[]", "the spacecraft body's centre of mass in the "
                  "base frame [m]", size="3"),
    ParameterSpec("base.inertia", [0.0] * 6, "float[]", "the spacecraft body's inertia about its centre of mass, "
                  "base axes: ixx, ixy, ixz, iyy, iyz, izz [kg m^2] (URDF order)", size="6"),
    ParameterSpec("wrench_publish_mode", "realtime", "str", "base_wrench playback: realtime or burst",
                  choices=PUBLISH_MODES, scope="node"),
    ParameterSpec("trajectory_efforts", True, "bool", "fill the trajectory's effort fields with the planned joint "
                  "efforts (false for a JointTrajectoryController without an effort interface)", scope="node"),
    ParameterSpec("controller.name", "", "str", "the arm's trajectory controller (a ros2_control "
                  "JointTrajectoryController, e.g. canadarm_joint_trajectory_controller; a relative name resolves in "
                  "the node's namespace); empty: execution off", scope="node"),
    ParameterSpec("controller.interface", "action", "str", "how a plan is sent: action (control_msgs "
                  "FollowJointTrajectory on <name>/follow_joint_trajectory, the result reported; the topic when "
                  "control_msgs cannot be imported) or topic (once on <name>/joint_trajectory, no result)",
                  choices=CONTROLLER_INTERFACES, scope="node"),
    ParameterSpec("controller.start_tolerance", 0.01, "float", "a plan is sent only if its start is within this of "
                  "the latest joint_states, every joint [rad or m]", low=1e-9, high=10.0, scope="node"),
    ParameterSpec("controller.connect_timeout", 2.0, "float", "how long a send waits for the controller's "
                  "subscription or action server, and for the goal's acceptance [s]", low=0.0, high=600.0,
                  scope="node"),
    ParameterSpec("controller.result_timeout", 5.0, "float", "action: how long past the trajectory's duration "
                  "(and goal_time_tolerance) a call waits for the controller's result; a later result is only "
                  "published on ~/execution_result [s]", low=0.0, high=3600.0, scope="node"),
    ParameterSpec("controller.goal_time_tolerance", 0.0, "float", "action: the goal's goal_time_tolerance [s]; 0: "
                  "the controller's own", low=0.0, high=3600.0, scope="node"),
    ParameterSpec("controller.goal_position_tolerance", 0.0, "float", "action: every joint's goal position "
                  "tolerance [rad or m]; 0: the controller's own", low=0.0, high=10.0, scope="node"),
    ParameterSpec("controller.goal_velocity_tolerance", 0.0, "float", "action: every joint's goal velocity "
                  "tolerance [rad/s or m/s]; 0: the controller's own", low=0.0, high=100.0, scope="node"),
    ParameterSpec("markers.force_scale", 0.02, "float", "~/plan_markers: length of a base-force arrow per newton "
                  "[m/N]", low=0.0, high=100.0, scope="node"),
    ParameterSpec("markers.moment_scale", 0.02, "float", "~/plan_markers: length of a base-moment arrow per "
                  "newton metre [m/(N m)]", low=0.0, high=100.0, scope="node"),
    ParameterSpec("markers.arrow_count", 20, "int", "~/plan_markers: force and moment arrows along the tool path, "
                  "at regular intervals of the trajectory's samples (first and last included)", low=2, high=1000,
                  scope="node"),
)
SPECS = {spec.name: spec for spec in PARAMETERS}
DH_TABLE_PARAMETERS = ("robot.joint_names", "robot.joint_types", "robot.dh_a", "robot.dh_alpha", "robot.dh_d",
                       "robot.dh_theta", "robot.base_xyz", "robot.base_rpy", "robot.masses", "robot.centers_of_mass",
                       "robot.inertias", "robot.position_lower", "robot.position_upper", "robot.velocity_limits")
"""The robot model of the DH table: not used when ``robot_description`` holds a URDF."""
URDF_PARAMETERS = ("robot.base_link", "robot.tip_link")
"""Parameters of the URDF chain: only meaningful with a ``robot_description``."""
MODEL_PARAMETERS = ("robot_description", "robot.tool_xyz", "robot.gravity", "robot.base_frame", *URDF_PARAMETERS,
                    *DH_TABLE_PARAMETERS)
"""The parameters the arm is built from (with the ``joint_limits.*`` family)."""


def defaults() -> dict:
    """Every parameter at its default value (a fresh copy)."""
    return {spec.name: (list(spec.default) if isinstance(spec.default, list) else spec.default) for spec in PARAMETERS}

