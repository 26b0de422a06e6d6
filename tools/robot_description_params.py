#!/usr/bin/env python3
"""Write a ROS 2 params file that sets ``robot_description`` to a URDF file's text.

    tools/robot_description_params.py ARM.urdf OUT.yaml

``make run URDF=...`` and ``make demo`` pass it to ``planner_node`` as a second
``--params-file``: a URDF is too long and too full of quotes for ``-p
robot_description:=...`` on a command line (ROS parses that value as YAML).
The launch file reads the URDF itself (argument ``urdf``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def params_text(urdf: str) -> str:
    """The params file: every node (``/**``) gets ``robot_description`` = the URDF text.

    The text is written as a double-quoted YAML scalar (JSON's string syntax is
    YAML's), so no character of the URDF needs care.
    """
    return f"/**:\n  ros__parameters:\n    robot_description: {json.dumps(urdf)}\n"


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
