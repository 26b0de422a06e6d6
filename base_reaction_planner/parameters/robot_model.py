"""The arm the parameters describe: a URDF (``robot_description``) or the DH table (``robot.*``).

The ``joint_limits.<joint>.<field>`` entries then set or remove limits of
the chain's joints (:mod:`base_reaction_planner.core.model.joint_limits`).
"""

from __future__ import annotations

import numpy as np

from base_reaction_planner.core.model import joint_limits
from base_reaction_planner.core.model.chain import Inertial, JointLimits, SerialChain
from base_reaction_planner.core.model.dh import DHRow, dh_chain
from base_reaction_planner.core.model.transforms import translation, xyz_rpy_transform
from base_reaction_planner.core.model.urdf import URDFError, chain_from_urdf, parse_urdf
from base_reaction_planner.parameters.schema import URDF_PARAMETERS, ConfigError

DH_BASE_FRAME = "base_link"
"""The base frame of a DH-table arm when ``robot.base_frame`` is empty."""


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


def model_summary(params: dict, chain: SerialChain) -> str:
    """One line on where the robot model comes from (the node logs it)."""
    if params["robot_description"].strip():
        model = parse_urdf(params["robot_description"])
        source = f"URDF {model.name!r}, chain {params['robot.base_link'] or model.root} -> {params['robot.tip_link']}"
    else:
        source = "DH table"
    return (f"robot model: {source}, {chain.dof} joints ({', '.join(chain.joint_names)}), "
            f"{chain.total_mass:g} kg, base frame {chain.base_frame}")
