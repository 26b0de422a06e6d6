"""Reading parameter values: the ROS 2 params-file format, and each value checked against the table.

A params file is YAML, ``<node name>: ros__parameters: {...}`` (or ``/**:``),
nested keys becoming dotted names. Every value goes through
:func:`check_value`, which coerces it to its parameter's kind and applies
its bounds; unknown names are an error, not ignored.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from base_reaction_planner.core.model import joint_limits
from base_reaction_planner.parameters.robot_model import build_chain
from base_reaction_planner.parameters.schema import NODE_NAME, SPECS, ConfigError, defaults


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
    (MoveIt's joint_limits.yaml layout, :mod:`base_reaction_planner.core.model.joint_limits`) is accepted.
    """
    if joint_limits.is_joint_limit(name):
        try:
            return joint_limits.check_limit_value(name, value)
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
    """Parameters from a ROS 2 params file, over the defaults; unknown keys, and a robot model that cannot be
    built, are an error.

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
