"""Values as the ROS 2 command-line tools deliver them, back in their parameter's kind.

``ros2 param load`` turns each value of the file back into text (``str``) and
``ros2 param set`` takes the command line's text; both then guess a type by
parsing the text with PyYAML (YAML 1.1, rclpy's ``get_parameter_value``). So
what ``ros2 param dump`` wrote does not come back as it was:

* a float whose ``repr`` has no ``.`` (1e-10, 5e-06, 1e+16) comes back a
  string, and a list holding one (``[1e-10, 2.0]``) one string;
* a whole number given for a float parameter comes back an integer, a list
  of them an integer list (``duration 2``, ``goal '[1, -0.5, 0]'``), and an
  empty list a bool list;
* an unset ``joint_limits.*`` entry, dumped as ``null``, comes back the string
  ``'None'``; rcl's parser (``--params-file`` at start-up) reads a plain
  ``null`` as the string ``'null'``.

:func:`retype` undoes this for the parameters of the table
(:data:`~.schema.SPECS`, by their kind) and the ``joint_limits.*`` family.
It only converts what is unambiguous; anything else comes back unchanged
for :func:`~.params_file.check_value` to accept or refuse as before.
"""

from __future__ import annotations

import math
import re

from base_reaction_planner.core.model import joint_limits
from base_reaction_planner.parameters.schema import SPECS

NULL_WORDS = frozenset({"", "~", "null", "Null", "NULL", "None"})
"""Texts that mean "no value": YAML's nulls and Python's ``str(None)``."""

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
"""A decimal number as YAML 1.2 writes one (``1e-10`` too, which YAML 1.1 reads as a string)."""


def _number(value):
    """``value`` as a float if it is a number or the text of one, else None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str) and _NUMBER.fullmatch(value.strip()):
        return float(value)
    return None


def _numbers(value):
    """``value`` as a list of floats if it is a list of numbers (or their texts) or the text of one, else None."""
    if isinstance(value, str):
        text = value.strip()
        if not (text.startswith("[") and text.endswith("]")):
            return None
        inner = text[1:-1].strip()
        value = [item.strip() for item in inner.split(",")] if inner else []
    if not isinstance(value, (list, tuple)):
        return None
    items = [_number(item) for item in value]
    return items if all(item is not None for item in items) else None


def is_null(value) -> bool:
    """Whether ``value`` is a null as the tools deliver one (None, or one of :data:`NULL_WORDS`)."""
    return value is None or (isinstance(value, str) and value.strip() in NULL_WORDS)


def retype(name: str, value):
    """``value`` of parameter ``name`` in the parameter's kind where the tools' re-parse changed it (module doc).

    ``joint_limits.*``: a null is None (unset), the text of a number a float
    (a bound), ``'true'`` / ``'false'`` a bool (a flag). Table parameters of
    kind float: a number or its text a float; float[]: a list of numbers, or
    the text of one, a list of floats; str[]: an empty list ``[]``. Unknown
    names, and values that cannot be read so, are returned unchanged.
    """
    if joint_limits.is_joint_limit(name):
        if is_null(value):
            return None
        try:
            _, field = joint_limits.split_name(name)
        except joint_limits.JointLimitsError:
            return value
        if field in joint_limits.FLAGS:
            return {"true": True, "false": False}.get(value.strip().lower(), value) if isinstance(value, str) \
                else value
        number = _number(value) if isinstance(value, str) else None
        return number if number is not None and math.isfinite(number) else value
    spec = SPECS.get(name)
    if spec is None:
        return value
    if spec.kind == "float":
        number = _number(value)
        return value if number is None else number
    if spec.kind == "float[]":
        numbers = _numbers(value)
        return value if numbers is None else numbers
    if spec.kind == "str[]" and isinstance(value, (list, tuple)) and len(value) == 0:
        return []
    return value
