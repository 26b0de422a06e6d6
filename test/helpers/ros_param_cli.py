"""What the ``ros2 param`` verbs do, done with the rclpy functions they call (ros2cli itself is not on PyPI).

* ``ros2 param dump NODE`` (ros2param/verb/dump.py): list the names, get the
  values (``parameter_value_to_python``), nest them at the dots under
  ``{node: {ros__parameters: ...}}``, ``yaml.dump(..., default_flow_style=False)``;
* ``ros2 param load NODE FILE`` (ros2param/api ``load_parameter_file``):
  rclpy's ``AsyncParameterClient.load_parameter_file`` (``parameter_dict_from_yaml_file``,
  whose ``_unpack_parameter_dict`` re-parses ``str(value)`` with ``get_parameter_value``;
  then one SetParameters call, which the node's parameter service applies one
  parameter at a time);
* ``ros2 param set NODE NAME TEXT`` (ros2param/verb/set.py): ``get_parameter_value(TEXT)``.
"""

from __future__ import annotations

from helpers.ros_rig import wait_for


def _reply(future, timeout: float = 30.0):
    wait_for(future.done, timeout=timeout, what='parameter service reply')
    return future.result()


def _insert(tree: dict, name: str, value) -> None:
    head, dot, rest = name.partition('.')
    if dot:
        _insert(tree.setdefault(head, {}), rest, value)
    else:
        tree[name] = value


def dump(client, node_name: str) -> str:
    """The text ``ros2 param dump`` prints for the node behind ``client`` (an AsyncParameterClient)."""
    import yaml
    from rclpy.parameter import parameter_value_to_python

    names = sorted(_reply(client.list_parameters()).result.names)
    values = [parameter_value_to_python(v) for v in _reply(client.get_parameters(names)).values]
    tree = {node_name: {'ros__parameters': {}}}
    for name, value in zip(names, values):
        _insert(tree[node_name]['ros__parameters'], name, value)
    return yaml.dump(tree, default_flow_style=False)


def load(client, path) -> dict:
    """``ros2 param load NODE FILE``: {name: SetParametersResult}, in the file's order."""
    from rclpy.parameter import parameter_dict_from_yaml_file

    names = list(parameter_dict_from_yaml_file(str(path), True))
    results = _reply(client.load_parameter_file(str(path), use_wildcard=True)).results
    return dict(zip(names, results))


def set_text(client, name: str, text: str):
    """``ros2 param set NODE NAME TEXT``: the SetParametersResult."""
    from rcl_interfaces.msg import Parameter as ParameterMsg
    from rclpy.parameter import Parameter, get_parameter_value

    parameter = Parameter.from_parameter_msg(ParameterMsg(name=name, value=get_parameter_value(text)))
    (result,) = _reply(client.set_parameters([parameter])).results
    return result
