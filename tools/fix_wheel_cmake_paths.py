#!/usr/bin/env python3
"""Point the ROS wheels' exported CMake include paths at this interpreter.

The ROS 2 Jazzy wheels on PyPI were built in a manylinux container, and the
CMake export files of every message package (e.g.
``share/geometry_msgs/cmake/export_geometry_msgs__rosidl_generator_pyExport.cmake``)
name that container's Python headers and numpy headers, e.g.::

    /opt/python/cp311-cp311/include/python3.11
    /opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include

Those paths do not exist here, so CMake's generate step for any interface
package that depends on them fails with "includes non-existent path". This
script rewrites them, in ``<prefix>/share/*/cmake/*.cmake``, to the running
interpreter's own ``sysconfig.get_paths()['include']`` and
``numpy.get_include()``.

Run it with the venv's python (``.venv/bin/python tools/fix_wheel_cmake_paths.py``);
the prefix defaults to ``sys.prefix``. It is idempotent: a second run finds
nothing to change. Only paths that do not exist are rewritten, so a real ROS
install is left untouched.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import sysconfig
from pathlib import Path

# A path element inside a CMake list/string: no ';', '"' or whitespace.
_PYTHON_INCLUDE = re.compile(r'(?<![^;"\s])(/[^;"\s]*/include/python3\.\d+t?)(?![^;"\s])')
_NUMPY_INCLUDE = re.compile(
    r'(?<![^;"\s])(/[^;"\s]*/site-packages/numpy/(?:_core|core)/include)(?![^;"\s])'
)


def local_paths() -> tuple[str, str]:
    """Return this interpreter's Python include dir and numpy include dir."""
    py_include = sysconfig.get_paths()['include']
    try:
        import numpy
    except ImportError:  # pragma: no cover - numpy is a pinned requirement
        sys.exit('fix_wheel_cmake_paths: numpy is not installed in this interpreter')
    return py_include, numpy.get_include()


def rewrite_text(text: str, py_include: str, np_include: str) -> str:
    """Return ``text`` with non-existent foreign include paths replaced."""

    def sub(replacement: str):
        def _repl(match: re.Match[str]) -> str:
            path = match.group(1)
            if path == replacement or os.path.isdir(path):
                return path
            return replacement

        return _repl

    text = _PYTHON_INCLUDE.sub(sub(py_include), text)
    return _NUMPY_INCLUDE.sub(sub(np_include), text)


def fix_prefix(prefix: Path, *, dry_run: bool = False) -> list[Path]:
    """Rewrite every ``prefix/share/*/cmake/*.cmake``; return the changed files."""
    py_include, np_include = local_paths()
    changed = []
    for path in sorted(prefix.glob('share/*/cmake/*.cmake')):
        try:
            text = path.read_text(encoding='utf-8')
        except (OSError, UnicodeDecodeError):
            continue
        new = rewrite_text(text, py_include, np_include)
        if new != text:
            changed.append(path)
            if not dry_run:
                path.write_text(new, encoding='utf-8')
    return changed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        'prefix', nargs='?', type=Path, default=Path(sys.prefix),
        help='ament prefix (the venv) to fix; default: sys.prefix',
    )
    parser.add_argument('-n', '--dry-run', action='store_true', help='only list files')
    parser.add_argument('-q', '--quiet', action='store_true')
    args = parser.parse_args(argv)

    py_include, np_include = local_paths()
    if not Path(py_include, 'Python.h').is_file():
        print(
            f'fix_wheel_cmake_paths: warning: {py_include}/Python.h is missing; '
            'install the Python development headers (e.g. python3-dev) or the '
            'interface build will fail to compile',
            file=sys.stderr,
        )
    changed = fix_prefix(args.prefix, dry_run=args.dry_run)
    if not args.quiet:
        verb = 'would rewrite' if args.dry_run else 'rewrote'
        print(f'fix_wheel_cmake_paths: {verb} {len(changed)} file(s) under {args.prefix}')
        print(f'  python include -> {py_include}\n  numpy include  -> {np_include}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
