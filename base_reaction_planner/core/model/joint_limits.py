"""Joint-limit overrides laid out as MoveIt's ``joint_limits.yaml``: ``joint_limits.<joint>.<field>``.

For each quantity q of position, velocity, acceleration and effort
(MoveIt's ``moveit_msgs/JointLimits`` semantics, with effort as ros2_control
adds it):

* ``max_<q>`` (``min_position``, ``max_position``) replaces the URDF's or
  DH table's limit;
* ``has_<q>_limits: false`` removes the limit (a ``max_<q>`` beside it is
  ignored, as MoveIt ignores the ``max_acceleration: 0`` of its generated
  files);
* ``has_<q>_limits: true`` requires a limit: from ``max_<q>`` or else the
  model's; none at all is an error.

One difference from MoveIt: a ``max_<q>`` without ``has_<q>_limits`` is
applied, not ignored (so that ``ros2 param set`` of one key at a time works,
and a limit that is written down is never silently dropped).

Units: rad, rad/s, rad/s², N m (m, m/s, m/s², N for a prismatic joint). A
speed, acceleration or effort limit is > 0; the lower position limit is at
most the upper one. Jerk limits (``has_jerk_limits``, ``max_jerk``) are not
used by this planner and are refused, like any other field.
"""

from __future__ import annotations

import dataclasses
import math

from base_reaction_planner.core.model.chain import JointLimits, SerialChain

PREFIX = "joint_limits."
QUANTITIES = ("position", "velocity", "acceleration", "effort")
FLAGS = tuple(f"has_{q}_limits" for q in QUANTITIES)
BOUNDS = ("min_position", "max_position", "max_velocity", "max_acceleration", "max_effort")
FIELDS = FLAGS + BOUNDS
"""The fields of one joint's entry: ``has_*_limits`` are bool, the bounds numbers."""


class JointLimitsError(ValueError):
    """A ``joint_limits.*`` parameter that is malformed or names no joint of the chain."""


def is_joint_limit(name: str) -> bool:
    return name.startswith(PREFIX)


def split_name(name: str) -> tuple[str, str]:
    """``joint_limits.<joint>.<field>`` → (joint, field); the joint name may itself contain dots."""
    joint, dot, field = name[len(PREFIX):].rpartition(".")
    if not is_joint_limit(name) or not dot or not joint:
        raise JointLimitsError(f"parameter {name!r}: expected joint_limits.<joint>.<field>")
    if field not in FIELDS:
        hint = " (jerk limits are not used by this planner)" if "jerk" in field else ""
        raise JointLimitsError(f"parameter {name!r}: unknown joint-limits field {field!r}{hint}; "
                               f"known: {', '.join(FIELDS)}")
    return joint, field


def check_limit_value(name: str, value):
    """The value of ``joint_limits.<joint>.<field>`` coerced (bool, or float for a bound)."""
    _, field = split_name(name)
    if field in FLAGS:
        if not isinstance(value, bool):
            raise JointLimitsError(f"parameter {name!r} must be true or false, got {value!r}")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise JointLimitsError(f"parameter {name!r} must be a finite number, got {value!r}")
    return float(value)


_TARGETS = {"position": {"min_position": "lower", "max_position": "upper"}, "velocity": {"max_velocity": "velocity"},
            "acceleration": {"max_acceleration": "acceleration"}, "effort": {"max_effort": "effort"}}
"""Per quantity: field → JointLimits attribute."""


def _one_joint(limits: JointLimits, joint: str, fields: dict) -> JointLimits:
    values = {}
    for quantity, targets in _TARGETS.items():
        flag = f"has_{quantity}_limits"
        if fields.get(flag) is False:
            values.update({attr: (-math.inf if attr == "lower" else math.inf) for attr in targets.values()})
            continue
        values.update({attr: fields[key] for key, attr in targets.items() if key in fields})
        if fields.get(flag):
            for key, attr in targets.items():
                if not math.isfinite(values.get(attr, getattr(limits, attr))):
                    raise JointLimitsError(f"joint_limits.{joint}.{flag} is true but joint_limits.{joint}.{key} is "
                                           f"not set and the robot model has no such limit")
    try:
        return dataclasses.replace(limits, **values, owner=f"joint_limits.{joint}")
    except ValueError as exc:
        raise JointLimitsError(str(exc)) from None


def with_overrides(chain: SerialChain, params: dict) -> SerialChain:
    """``chain`` with the limits the ``joint_limits.*`` entries of ``params`` set; other keys are ignored."""
    by_joint: dict[str, dict] = {}
    for name, value in params.items():
        if is_joint_limit(name) and value is not None:
            joint, field = split_name(name)
            by_joint.setdefault(joint, {})[field] = check_limit_value(name, value)
    unknown = sorted(set(by_joint) - set(chain.joint_names))
    if unknown:
        raise JointLimitsError(f"joint_limits.{unknown[0]}: the chain has no joint {unknown[0]!r} "
                               f"(its joints: {', '.join(chain.joint_names)})")
    if not by_joint:
        return chain
    links = tuple(dataclasses.replace(link, limits=_one_joint(link.limits, link.name, by_joint[link.name]))
                  if link.name in by_joint else link for link in chain.links)
    return dataclasses.replace(chain, links=links)
