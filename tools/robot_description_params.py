#!/usr/bin/env python3
"""Write a ROS 2 params file that sets ``robot_description`` to a URDF file's text.

    tools/robot_description_params.py ARM.urdf OUT.yaml

``make run URDF=...`` and ``make demo`` pass it to ``planner_node`` as a second
``--params-file``: a URDF is too long and too full of quotes for ``-p
robot_description:=...`` on a command line (ROS parses that value as YAML).
The launch file reads the URDF itself (argument ``urdf``).

The file is for start-up (``--params-file``, rcl's parser reads it once).
``ros2 param load`` cannot load it into a running node: rclpy parses each
value's text a second time as YAML, and a URDF fails (ScannerError) or loses
its line breaks; use ``load_parameters NODE ARM.yaml --urdf ARM.urdf`` (this
package's console script) for a running node.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def params_text(urdf: str) -> str:
    """The params file: every node (``/**``) gets ``robot_description`` = the URDF text.

    The text is written as a double-quoted YAML scalar (JSON's string syntax is
    YAML's), so no character of the URDF needs care; non-ASCII characters as
    themselves (UTF-8): JSON would write one beyond U+FFFF as a surrogate pair
    (``\\ud83d\\ude80``), which YAML parsers, rcl's and PyYAML, refuse.
    """
    return f"/**:\n  ros__parameters:\n    robot_description: {json.dumps(urdf, ensure_ascii=False)}\n"


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    source, target = Path(argv[0]), Path(argv[1])
    try:
        text = source.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        print(f"robot_description_params: cannot read {source}: {getattr(exc, 'strerror', None) or exc}",
              file=sys.stderr)
        return 1
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(params_text(text), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
