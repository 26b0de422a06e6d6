"""Planner configuration: the parameter table, the params-file reader, model building.

One table (:data:`PARAMETERS`) drives the ROS node's parameter declarations
and the command line's checks, so both read the same YAML file
(``config/nasa_4dof.yaml``, ROS 2 params format) the same way. Nested keys
become dotted names (``robot.dh_a``), as ROS 2 does.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .model import joint_limits
from .model.chain import PRISMATIC, REVOLUTE, Inertial, JointLimits, SerialChain
from .model.dh import DHRow, dh_chain
from .cost import COST_CASES
from .path.cycloid import ROOTS
from .path.timing import TIMING_LAWS
from .model.transforms import translation, xyz_rpy_transform
from .model.urdf import URDFError, chain_from_urdf
from .planner import DEFAULT_METHOD, METHODS
from .problem import STEP_SOLVERS, HookeJeevesOptions, PlannerSettings
from .task import POSITION, TASKS

NODE_NAME = "base_reaction_planner"
DH_BASE_FRAME = "base_link"
"""The base frame of a DH-table arm when ``robot.base_frame`` is empty."""
PUBLISH_MODES = ("realtime", "burst")


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter: default, kind (float, int, str, bool, float[], str[]), meaning, bounds."""

    name: str
    default: object
    kind: str
    description: str
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()


_HALF_PI = float(np.pi / 2)
PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("robot_description", "", "str", "the robot's URDF (XML text); empty: the DH table (robot.joint_names "
                  "... robot.velocity_limits)"),
    ParameterSpec("robot.base_link", "", "str", "URDF: the chain's root link (empty: the URDF's root link)"),
    ParameterSpec("robot.tip_link", "", "str", "URDF: the chain's tip link"),
    ParameterSpec("robot.base_frame", "", "str", "frame of the base; wrench and goal are in it (empty: the chain's "
                  "root link with a URDF, base_link with the DH table)"),
    ParameterSpec("robot.joint_names", ["joint_1", "joint_2", "joint_3", "joint_4"], "str[]", "joint names, base outwards"),
    ParameterSpec("robot.joint_types", ["revolute"] * 4, "str[]", "revolute or prismatic, one per joint",
                  choices=(REVOLUTE, PRISMATIC)),
    ParameterSpec("robot.dh_a", [0.0, 1.0, 0.0, 1.0], "float[]", "standard DH a_i [m]"),
    ParameterSpec("robot.dh_alpha", [-_HALF_PI, _HALF_PI, _HALF_PI, 0.0], "float[]", "standard DH alpha_i [rad]"),
    ParameterSpec("robot.dh_d", [0.0] * 4, "float[]", "standard DH d_i [m] (offset for prismatic joints)"),
    ParameterSpec("robot.dh_theta", [0.0] * 4, "float[]", "standard DH theta_i [rad] (offset for revolute joints)"),
    ParameterSpec("robot.base_xyz", [0.5, 0.0, 0.0], "float[]", "frame 0 in the base frame: translation [m] (A0)"),
    ParameterSpec("robot.base_rpy", [0.0, 0.0, 0.0], "float[]", "frame 0 in the base frame: roll, pitch, yaw [rad]"),
    ParameterSpec("robot.tool_xyz", [0.0, 0.0, 0.0], "float[]", "end-effector point in the last frame [m]"),
    ParameterSpec("robot.masses", [0.0, 10.0, 0.0, 10.0], "float[]", "mass of body i (moves with frame i) [kg]"),
    ParameterSpec("robot.centers_of_mass", [0.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.0], "float[]",
                  "x, y, z of each body's centre of mass in its own frame [m], 3 per body"),
    ParameterSpec("robot.inertias", [0.0] * 6 + [0.01, 0.0, 0.0, 10 / 12, 0.0, 10 / 12] + [0.0] * 6
                  + [0.01, 0.0, 0.0, 10 / 12, 0.0, 10 / 12], "float[]",
                  "ixx, ixy, ixz, iyy, iyz, izz of each body about its centre of mass, own frame axes [kg m^2], 6 per body"),
    ParameterSpec("robot.position_lower", [-1e9] * 4, "float[]", "lower joint position limits [rad or m]"),
    ParameterSpec("robot.position_upper", [1e9] * 4, "float[]", "upper joint position limits [rad or m]"),
    ParameterSpec("robot.velocity_limits", [1e9] * 4, "float[]", "joint speed limits [rad/s or m/s], > 0"),
    ParameterSpec("robot.gravity", [0.0, 0.0, 0.0], "float[]", "gravity in the base frame [m/s^2]; zero in orbit"),
    ParameterSpec("robot.redundant_joints", ["joint_1"], "str[]", "the redundant joints q_r (m - 3 of them; task pose: "
                  "m - 6, or the first m - 6 of the m - 3)"),
    ParameterSpec("start_positions", [0.0, 0.37183426, -1.10714872, 2.1639961], "float[]",
                  "start configuration used when a request and joint_states give none [rad or m]"),
    ParameterSpec("goal", [1.2, -0.5, 0.2], "float[]", "default end-effector goal in the base frame [m] (CLI)"),
    ParameterSpec("duration", 2.0, "float", "default motion time T [s]", low=1e-3, high=1e4),
    ParameterSpec("max_acceleration", 2.0, "float", "default bound on the end-effector acceleration [m/s^2]", low=1e-9, high=1e6),
    ParameterSpec("task", POSITION, "str", "default task: position (the tool point follows the line) or pose (the "
                  "tool's orientation too: held, or turned to goal_orientation; arms of 6 joints or more)",
                  choices=TASKS),
    ParameterSpec("max_angular_acceleration", 1.0, "float", "default bound on the tool's angular acceleration "
                  "|omega_dot| for task pose [rad/s^2]", low=1e-9, high=1e6),
    ParameterSpec("time_step", 0.1, "float", "default optimisation step of the per-step methods [s]", low=1e-4, high=1e3),
    ParameterSpec("cost", "combined", "str", "default cost case", choices=COST_CASES),
    ParameterSpec("method", DEFAULT_METHOD, "str", "default planning method", choices=METHODS),
    ParameterSpec("sample_period", 0.01, "float", "output sample spacing [s]", low=1e-4, high=10.0),
    ParameterSpec("cycloid_root", "upper", "str", "cycloid root: upper (report's c) or lower", choices=ROOTS),
    ParameterSpec("shape_degree", 1, "int", "degree k of the shape functions f = [1, t, ..., t^k]", low=0, high=6),
    ParameterSpec("ik_tolerance", 1e-10, "float", "end-effector tracking tolerance [m]", low=1e-14, high=1e-3),
    ParameterSpec("max_condition", 1e8, "float", "cond(J_n) above this is a singular path", low=10.0, high=1e16),
    ParameterSpec("local_brake_time", 0.5, "float", "local method: terminal braking phase [s]", low=0.0, high=1e4),
    ParameterSpec("step_solver", "newton", "str", "local method's per-step optimiser", choices=STEP_SOLVERS),
    ParameterSpec("report_step_solver", "hooke_jeeves", "str", "report method's per-step optimiser (the report: "
                  "hooke_jeeves)", choices=STEP_SOLVERS),
    ParameterSpec("hooke_jeeves.initial_step", 0.1, "float", "Hooke-Jeeves initial step", low=1e-9, high=1e3),
    ParameterSpec("hooke_jeeves.tolerance", 1e-7, "float", "Hooke-Jeeves final step", low=1e-15, high=1.0),
    ParameterSpec("hooke_jeeves.max_evaluations", 2000, "int", "Hooke-Jeeves evaluations per step", low=10,
                  high=10**7),
    ParameterSpec("global_intervals", 8, "int", "global method: spline intervals of the first refinement level",
                  low=2, high=4096),
    ParameterSpec("global_max_intervals", 128, "int", "global method: refinement stops here at the latest", low=2,
                  high=65536),
    ParameterSpec("global_tolerance", 1e-4, "float", "global method: relative change of J that ends refinement",
                  low=1e-12, high=1.0),
    ParameterSpec("global_zero_end_acceleration", False, "bool",
                  "global method: also zero joint accelerations (and so base reaction) at both ends"),
    ParameterSpec("timing", "cycloid", "str", "default speed law along the line: the report's cycloid, or optimised "
                  "for the base (optimal: least integral cost; min_peak: least peak; time_optimal: fastest within "
                  "the limits)", choices=TIMING_LAWS),
    ParameterSpec("timing_zero_end_acceleration", False, "bool",
                  "optimised speed laws: also zero path acceleration (and so base reaction) at both ends"),
    ParameterSpec("max_base_force", 0.0, "float", "default limit on the base force |F0| every plan keeps [N]; 0: none",
                  low=0.0, high=1e9),
    ParameterSpec("max_base_moment", 0.0, "float", "default limit on the base moment |N0| every plan keeps [N m]; "
                  "0: none", low=0.0, high=1e9),
    ParameterSpec("wrench_publish_mode", "realtime", "str", "base_wrench playback: realtime or burst (node only)",
                  choices=PUBLISH_MODES),
    ParameterSpec("trajectory_efforts", True, "bool", "fill the trajectory's effort fields with the planned joint "
                  "efforts (false for a JointTrajectoryController without an effort interface)"),
)
SPECS = {spec.name: spec for spec in PARAMETERS}
DH_TABLE_PARAMETERS = ("robot.joint_names", "robot.joint_types", "robot.dh_a", "robot.dh_alpha", "robot.dh_d",
                       "robot.dh_theta", "robot.base_xyz", "robot.base_rpy", "robot.masses", "robot.centers_of_mass",
                       "robot.inertias", "robot.position_lower", "robot.position_upper", "robot.velocity_limits")
"""The robot model of the DH table: not used when ``robot_description`` holds a URDF."""
URDF_PARAMETERS = ("robot.base_link", "robot.tip_link")
"""Parameters of the URDF chain: only meaningful with a ``robot_description``."""


class ConfigError(ValueError):
    """A params file or parameter value that cannot be used."""


def defaults() -> dict:
    """Every parameter at its default value."""
    return {spec.name: (list(spec.default) if isinstance(spec.default, list) else spec.default) for spec in PARAMETERS}


def _flatten(tree: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flatten(value, name + "."))
        else:
            out[name] = value
    return out


def check_value(name: str, value):
    """The value coerced to the parameter's kind, or :class:`ConfigError` saying why not.

    Besides :data:`PARAMETERS`, the family ``joint_limits.<joint>.<field>``
    (MoveIt's joint_limits.yaml layout, :mod:`.model.joint_limits`) is accepted.
    """
    if joint_limits.is_joint_limit(name):
        try:
            return joint_limits.check_value(name, value)
        except joint_limits.JointLimitsError as exc:
            raise ConfigError(str(exc)) from None
    spec = SPECS.get(name)
    if spec is None:
        raise ConfigError(f"unknown parameter {name!r}")
    kind = spec.kind
    try:
        if kind == "float":
            if isinstance(value, bool):
                raise TypeError
            value = float(value)
        elif kind == "int":
            if isinstance(value, bool) or int(value) != value:
                raise TypeError
            value = int(value)
        elif kind == "bool":
            if not isinstance(value, bool):
                raise TypeError
        elif kind == "str":
            if not isinstance(value, str):
                raise TypeError
        elif kind == "float[]":
            if isinstance(value, (str, bytes)) or any(isinstance(v, bool) for v in value):
                raise TypeError
            value = [float(v) for v in value]
        elif kind == "str[]":
            if isinstance(value, (str, bytes)) or not all(isinstance(v, str) for v in value):
                raise TypeError
            value = list(value)
    except (TypeError, ValueError):
        raise ConfigError(f"parameter {name!r} must be of type {kind}, got {value!r}") from None
    items = value if isinstance(value, list) else [value]
    if kind in ("float", "int", "float[]") and not all(np.isfinite(v) for v in items):
        raise ConfigError(f"parameter {name!r} must be finite, got {value!r}")
    if spec.low is not None and any(v < spec.low for v in items):
        raise ConfigError(f"parameter {name!r} must be >= {spec.low:g}, got {value!r}")
    if spec.high is not None and any(v > spec.high for v in items):
        raise ConfigError(f"parameter {name!r} must be <= {spec.high:g}, got {value!r}")
    if spec.choices and any(v not in spec.choices for v in items):
        raise ConfigError(f"parameter {name!r} must be one of {', '.join(spec.choices)}, got {value!r}")
    return value


def read_params_file(path, node_name: str = NODE_NAME, overrides: dict | None = None) -> dict:
    """Parameters from a ROS 2 params file, over the defaults; unknown keys are an error.

    ``overrides`` (e.g. ``robot_description`` read from a URDF file) apply on
    top of the file before the whole set is checked.
    """
    import yaml  # noqa: PLC0415 - only the file reader needs it

    path = Path(path)
    try:
        tree = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ConfigError(f"cannot read config {path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "syntax error"
        raise ConfigError(f"config {path} is not valid YAML{where}: {problem}") from None
    if not isinstance(tree, dict):
        raise ConfigError(f"config {path}: expected '{node_name}: ros__parameters: ...' at the top")
    section = tree.get(node_name, tree.get("/**"))
    if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"), dict):
        raise ConfigError(f"config {path}: expected '{node_name}: ros__parameters: ...' at the top")
    params = defaults()
    for name, value in _flatten(section["ros__parameters"]).items():
        try:
            params[name] = check_value(name, value)
        except ConfigError as exc:
            raise ConfigError(f"config {path}: {exc}") from None
    for name, value in (overrides or {}).items():
        params[name] = check_value(name, value)
    try:
        build_chain(params)
    except ConfigError as exc:
        raise ConfigError(f"config {path}: {exc}") from None
    return params


def _per_joint(params: dict, name: str, count: int, width: int = 1) -> np.ndarray:
    values = np.asarray(params[name], dtype=float)
    if values.size != count * width:
        raise ConfigError(f"parameter {name!r} needs {count * width} values ({width} per joint), got {values.size}")
    return values.reshape(count, width) if width > 1 else values


def build_chain(params: dict) -> SerialChain:
    """The :class:`SerialChain` the parameters describe, or :class:`ConfigError`.

    A non-empty ``robot_description`` is the URDF of the arm, the chain from
    ``robot.base_link`` to ``robot.tip_link``; otherwise the DH table. The
    ``joint_limits.*`` entries then set or remove limits of the chain's joints.
    """
    for key in ("robot.tool_xyz", "robot.gravity"):
        if len(params[key]) != 3:
            raise ConfigError(f"parameter {key!r} needs 3 values, got {len(params[key])}")
    chain = _urdf_chain(params) if params["robot_description"].strip() else _dh_chain(params)
    try:
        return joint_limits.with_overrides(chain, params)
    except joint_limits.JointLimitsError as exc:
        raise ConfigError(str(exc)) from None


def _urdf_chain(params: dict) -> SerialChain:
    if not params["robot.tip_link"]:
        raise ConfigError("robot_description is set but robot.tip_link is empty: name the chain's tip link")
    try:
        return chain_from_urdf(params["robot_description"], params["robot.base_link"], params["robot.tip_link"],
                               params["robot.tool_xyz"], params["robot.gravity"], params["robot.base_frame"])
    except URDFError as exc:
        raise ConfigError(f"robot_description: {exc}") from None


def _dh_chain(params: dict) -> SerialChain:
    for key in URDF_PARAMETERS:
        if params[key]:
            raise ConfigError(f"{key} is set ({params[key]!r}) but robot_description is empty: pass the arm's URDF "
                              "as robot_description (launch argument urdf, --urdf, make run URDF=...)")
    names = list(params["robot.joint_names"])
    m = len(names)
    if m == 0:
        raise ConfigError("robot.joint_names is empty")
    types = list(params["robot.joint_types"])
    if len(types) != m:
        raise ConfigError(f"robot.joint_types needs {m} entries, got {len(types)}")
    a, alpha, d, theta = (_per_joint(params, f"robot.dh_{k}", m) for k in ("a", "alpha", "d", "theta"))
    masses = _per_joint(params, "robot.masses", m)
    coms = _per_joint(params, "robot.centers_of_mass", m, 3)
    inertias = _per_joint(params, "robot.inertias", m, 6)
    low, high = _per_joint(params, "robot.position_lower", m), _per_joint(params, "robot.position_upper", m)
    vmax = _per_joint(params, "robot.velocity_limits", m)
    for key in ("robot.base_xyz", "robot.base_rpy"):
        if len(params[key]) != 3:
            raise ConfigError(f"parameter {key!r} needs 3 values, got {len(params[key])}")
    try:
        rows = []
        for i in range(m):
            ixx, ixy, ixz, iyy, iyz, izz = inertias[i]
            owner = f"joint {names[i]!r}"
            inertial = Inertial(masses[i], coms[i], np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]), owner)
            limits = JointLimits(low[i], high[i], vmax[i], owner=owner)
            rows.append(DHRow(names[i], types[i], a[i], alpha[i], d[i], theta[i], inertial, limits))
        return dh_chain(rows, xyz_rpy_transform(params["robot.base_xyz"], params["robot.base_rpy"]),
                        translation(params["robot.tool_xyz"]), params["robot.gravity"],
                        params["robot.base_frame"] or DH_BASE_FRAME)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None


def build_settings(params: dict, time_step: float | None = None) -> PlannerSettings:
    """The :class:`PlannerSettings` of the parameters (``time_step`` overrides the default)."""
    return PlannerSettings(
        time_step=float(time_step if time_step else params["time_step"]),
        sample_period=params["sample_period"],
        cycloid_root=params["cycloid_root"],
        shape_degree=params["shape_degree"],
        ik_tolerance=params["ik_tolerance"],
        max_condition=params["max_condition"],
        local_brake_time=params["local_brake_time"],
        step_solver=params["step_solver"],
        report_step_solver=params["report_step_solver"],
        hooke_jeeves=HookeJeevesOptions(params["hooke_jeeves.initial_step"], params["hooke_jeeves.tolerance"],
                                        params["hooke_jeeves.max_evaluations"]),
        global_intervals=params["global_intervals"],
        global_max_intervals=params["global_max_intervals"],
        global_tolerance=params["global_tolerance"],
        global_zero_end_acceleration=params["global_zero_end_acceleration"],
        timing=params["timing"],
        timing_zero_end_acceleration=params["timing_zero_end_acceleration"],
        max_base_force=params["max_base_force"],
        max_base_moment=params["max_base_moment"],
    )
