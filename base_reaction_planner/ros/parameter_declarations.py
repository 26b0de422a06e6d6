"""The node's parameter declarations: a ParameterDescriptor per entry of the parameter table.

The table itself (names, kinds, defaults, bounds, descriptions) is
:mod:`base_reaction_planner.parameters.schema`; this module only says it in
rcl_interfaces terms, so ``ros2 param describe`` shows the same.
"""

from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType

from base_reaction_planner.core.model import joint_limits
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
