"""The node's parameter declarations: a ParameterDescriptor per entry of the parameter table, and typed values.

The table itself (names, kinds, defaults, bounds, descriptions) is
:mod:`base_reaction_planner.parameters.schema`; this module only says it in
rcl_interfaces terms, so ``ros2 param describe`` shows the same, and makes
rclpy Parameters of the declared type (:func:`typed_parameter`, :func:`retyped`).
"""

from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType
from rclpy.parameter import Parameter

from base_reaction_planner.core.model import joint_limits
from base_reaction_planner.parameters import SPECS, retype
from base_reaction_planner.parameters.schema import ParameterSpec

_PARAMETER_TYPES = {
    'float': ParameterType.PARAMETER_DOUBLE,
    'int': ParameterType.PARAMETER_INTEGER,
    'bool': ParameterType.PARAMETER_BOOL,
    'str': ParameterType.PARAMETER_STRING,
    'float[]': ParameterType.PARAMETER_DOUBLE_ARRAY,
    'str[]': ParameterType.PARAMETER_STRING_ARRAY,
}


def parameter_descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """The ParameterDescriptor of one entry of the parameter table (type, description, range, constraints)."""
    descriptor = ParameterDescriptor(
        name=spec.name, type=_PARAMETER_TYPES[spec.kind], description=spec.description)
    if spec.low is not None and spec.high is not None:
        if spec.kind == 'float':
            descriptor.floating_point_range = [
                FloatingPointRange(from_value=float(spec.low), to_value=float(spec.high), step=0.0)]
        elif spec.kind == 'int':
            descriptor.integer_range = [
                IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=1)]
    if spec.constraints:
        descriptor.additional_constraints = spec.constraints
    return descriptor


def joint_limit_descriptor(name: str) -> ParameterDescriptor:
    """The descriptor of ``joint_limits.<joint>.<field>`` (dynamically typed: MoveIt files write ``0`` for 0.0)."""
    _, field = joint_limits.split_name(name)
    kind = 'true or false' if field in joint_limits.FLAGS else 'a number'
    return ParameterDescriptor(
        name=name, dynamic_typing=True,
        description=f'joint limit override, MoveIt joint_limits.yaml layout ({field}); not set: the model\'s limit',
        additional_constraints=f'{kind}; max_* > 0, min_position <= max_position; has_*_limits false removes the '
                               'limit; unset (ros2 param delete): the robot model\'s limit')


def typed_parameter(name: str, value) -> Parameter:
    """An rclpy Parameter of ``value``, of its table entry's type (a float for ``2``, a double array for ``[]``);
    other names (``joint_limits.*``, rclpy's own) typed by the value, None as not set."""
    spec = SPECS.get(name)
    if spec is not None and value is not None:
        try:
            return Parameter(name, Parameter.Type(_PARAMETER_TYPES[spec.kind]), value)
        except (TypeError, ValueError):  # not of its kind: typed by the value, the node says what is wrong
            pass
    if value is None:
        return Parameter(name, Parameter.Type.NOT_SET, None)
    if isinstance(value, (list, tuple)) and value and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value) and any(
            isinstance(v, float) for v in value):
        value = [float(v) for v in value]  # [1, 0.5]: a double array
    return Parameter(name, value=value)


def retyped(parameter: Parameter) -> Parameter:
    """``parameter`` as the ROS 2 tools meant it (:func:`base_reaction_planner.parameters.retype`): ``1e-10`` a
    double, not the string rclpy's re-parse made of it; a dumped null of a ``joint_limits.*`` entry not set."""
    value = retype(parameter.name, parameter.value)
    if value is parameter.value:
        return parameter
    return typed_parameter(parameter.name, value)
