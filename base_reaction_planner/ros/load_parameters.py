"""Console script ``load_parameters``: params files (and a URDF) into a running planner node, in ONE atomic set.

    load_parameters NODE [PARAMS.yaml ...] [--urdf ARM.urdf] [--timeout S]
    ros2 run base_reaction_planner load_parameters /base_reaction_planner \\
        config/space_arm_7dof.yaml --urdf config/space_arm_7dof.urdf

What ``ros2 param load`` cannot do for this node: it sends the parameters one
at a time (the node checks each change as a whole parameter set, so a new
arm, whose robot_description needs its robot.tip_link, robot.redundant_joints
and start_positions, is refused half-way), and it re-parses every value's
text (a URDF fails with a YAML ScannerError, 1e-10 becomes a string). Here:

* each file is parsed once (PyYAML); its sections ``/**`` and the node's
  (``/ns/name``, ``name`` without the slash, or the bare node name, as the
  shipped config files key it), nested keys as dotted names; later sections
  and files win; ``--urdf`` sets robot_description to the file's text
  byte for byte;
* values are typed by the parameter table (``duration: 2`` is a double, a
  ``null`` of a joint_limits.* entry unsets it; unset entries the node does not
  have are left out), read-only parameters (rclpy's
  ``start_type_description_service``, in every dump) are skipped;
* when the values make a different arm, the node's ``joint_limits.*`` entries
  of joints that arm lacks (the old arm's) are unset in the same set;
* everything goes in one SetParametersAtomically call: the node takes all
  or nothing, and says why not.

Exit status: 0 set; 1 refused by the node (its reason on stderr); 2 bad
arguments or files; 3 the node's parameter services not found within
``--timeout``. Run it with the network rule in force (ROS_AUTOMATIC_DISCOVERY_RANGE=
LOCALHOST, a ROS_DOMAIN_ID), like every ROS process.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from base_reaction_planner import parameters
from base_reaction_planner.core.model import joint_limits

PROG = 'load_parameters'


class UsageError(Exception):
    """A bad argument or file (exit status 2)."""


def _flatten(tree: dict, prefix: str = '') -> dict:
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(_flatten(value, f'{prefix}{key}.'))
        else:
            out[f'{prefix}{key}'] = value
    return out


def section_keys(node: str) -> list[str]:
    """The top-level keys of a params file that address ``node`` (a name like ``/ns/name``), in the order applied."""
    full = node if node.startswith('/') else '/' + node
    return ['/**', full.rsplit('/', 1)[1], full.lstrip('/'), full]


def file_values(path: Path, node: str) -> dict:
    """The parameters a params file gives ``node``: {dotted name: value as YAML reads it}."""
    import yaml

    try:
        tree = yaml.safe_load(path.read_text(encoding='utf-8'))
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f'cannot read {path}: {getattr(exc, "strerror", None) or exc}') from None
    except yaml.YAMLError as exc:
        raise UsageError(f'{path} is not valid YAML: {exc}') from None
    if not isinstance(tree, dict):
        raise UsageError(f"{path}: expected '<node>: ros__parameters: ...' at the top")
    values, found = {}, False
    for key in dict.fromkeys(section_keys(node)):
        section = tree.get(key)
        if section is None:
            continue
        if not isinstance(section, dict) or not isinstance(section.get('ros__parameters'), dict):
            raise UsageError(f"{path}: section {key!r} has no 'ros__parameters' mapping")
        values.update(_flatten(section['ros__parameters']))
        found = True
    if not found:
        raise UsageError(f"{path} has no parameters for {node} (keys: {', '.join(map(str, tree))}; "
                         f"looked for {', '.join(dict.fromkeys(section_keys(node)))})")
    return values


def requested_values(node: str, files: list[Path], urdf: Path | None) -> dict:
    """{name: value} of the files (later ones win) and the URDF, each value in its parameter's kind."""
    values = {}
    for path in files:
        values.update(file_values(path, node))
    if urdf is not None:
        try:
            values['robot_description'] = urdf.read_text(encoding='utf-8')
        except (OSError, UnicodeDecodeError) as exc:
            raise UsageError(f'cannot read {urdf}: {getattr(exc, "strerror", None) or exc}') from None
    if not values:
        raise UsageError('nothing to set: give a params file or --urdf')
    return {name: parameters.retype(name, value) for name, value in values.items()}


def stale_joint_limits(current: dict, requested: dict) -> list[str]:
    """The ``joint_limits.*`` entries set on the node for joints that the arm of ``current`` + ``requested`` lacks
    and that ``requested`` does not name; none if that arm cannot be built (the node will say why)."""
    params = {k: v for k, v in current.items() if k in parameters.SPECS}
    params.update({k: v for k, v in requested.items() if k in parameters.SPECS})
    try:
        joints = set(parameters.build_chain({k: parameters.check_value(k, v) for k, v in params.items()}).joint_names)
    except (parameters.ConfigError, KeyError):
        return []
    return sorted(name for name, value in current.items()
                  if joint_limits.is_joint_limit(name) and value is not None and name not in requested
                  and joint_limits.split_name(name)[0] not in joints)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=PROG, description='Set params files (and a URDF) on a running base_reaction_planner node in one '
                               'atomic set.')
    parser.add_argument('node', help='the node, e.g. /base_reaction_planner')
    parser.add_argument('files', nargs='*', type=Path, metavar='PARAMS.yaml', help='ROS 2 params files')
    parser.add_argument('--urdf', type=Path, default=None, metavar='FILE',
                        help="a URDF file whose text becomes robot_description")
    parser.add_argument('--timeout', type=float, default=10.0, metavar='S',
                        help='wait this long for the node and each reply [s] (default %(default)g)')
    return parser


def _wait(executor, future, timeout: float, what: str):
    executor.spin_until_future_complete(future, timeout_sec=timeout)
    if not future.done():
        raise TimeoutError(f'no reply to {what} within {timeout:g} s')
    return future.result()


def load(node_name: str, values: dict, timeout: float = 10.0, context=None) -> tuple[bool, str]:
    """Set ``values`` on ``node_name`` in one atomic set; (successful, what happened). ``context``: an initialised
    rclpy Context (default: the global one)."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter, parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient

    from base_reaction_planner.ros.parameter_declarations import typed_parameter

    client_node = Node(f'load_parameters_{os.getpid()}', context=context, start_parameter_services=False,
                       enable_rosout=False)
    executor = SingleThreadedExecutor(context=client_node.context)
    executor.add_node(client_node)
    try:
        client = AsyncParameterClient(client_node, node_name)
        if not client.wait_for_services(timeout_sec=timeout):
            raise LookupError(f'no parameter services of {node_name} within {timeout:g} s')
        names = list(_wait(executor, client.list_parameters(), timeout, 'list_parameters').result.names)
        current = dict(zip(names, (parameter_value_to_python(v) for v in
                                   _wait(executor, client.get_parameters(names), timeout, 'get_parameters').values)))
        descriptors = _wait(executor, client.describe_parameters(names), timeout, 'describe_parameters').descriptors
        read_only = sorted(d.name for d in descriptors if d.read_only and d.name in values)
        notes = [f'skipped read-only {", ".join(read_only)}'] if read_only else []
        wanted = {k: v for k, v in values.items()
                  if k not in read_only and not (v is None and k not in current)}  # nothing to unset there
        stale = stale_joint_limits(current, wanted)
        if stale:
            notes.append(f'unset {len(stale)} joint_limits entries of joints the new arm lacks')
        batch = [typed_parameter(name, value) for name, value in wanted.items()]
        batch += [Parameter(name, Parameter.Type.NOT_SET, None) for name in stale]
        result = _wait(executor, client.set_parameters_atomically(batch), timeout,
                       'set_parameters_atomically').result
        if not result.successful:
            return False, f'{node_name} refused the {len(batch)} parameters: {result.reason}'
        return True, f'{node_name}: set {len(batch)} parameters atomically' + ''.join(f'; {n}' for n in notes)
    finally:
        executor.remove_node(client_node)
        executor.shutdown()
        client_node.destroy_node()


def main(argv: list[str] | None = None) -> int:
    import rclpy

    args = _parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        values = requested_values(args.node, args.files, args.urdf)
    except UsageError as exc:
        print(f'{PROG}: error: {exc}', file=sys.stderr)
        return 2
    rclpy.init()
    try:
        ok, message = load(args.node if args.node.startswith('/') else '/' + args.node, values, args.timeout)
    except (LookupError, TimeoutError) as exc:
        print(f'{PROG}: error: {exc}', file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        return 130
    finally:
        rclpy.try_shutdown()
    print(message if ok else f'{PROG}: {message}', file=sys.stdout if ok else sys.stderr)
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
