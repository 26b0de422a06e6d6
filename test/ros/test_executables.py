"""The package's executables where ``ros2 run`` and ``ros2 launch`` look for them.

ros2cli's ``ros2 run <package> <executable>`` (ros2pkg ``get_executable_paths``)
and launch_ros' ``Node(package=..., executable=...)`` (``ExecutableInPackage``)
search ``<prefix>/lib/<package>/`` of the package's ament prefix, not PATH;
pip puts console scripts in ``<venv>/bin``, and the Makefile links them into
``<venv>/lib/base_reaction_planner/``. ros2cli and launch_ros themselves are not
installable from PyPI, so these tests repeat their two lookups (walk the
directory for executable files; ``shutil.which`` in it) and run what they
find; by hand, with the real tools, see docs.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import threading
import time

import pytest

from helpers.paths import ROOT
from helpers.ros_rig import PARAMS_FILE, compile_kernels, unique_namespace, wait_for

PACKAGE = 'base_reaction_planner'
EXECUTABLES = ('planner_node', 'base-reaction-plan', 'load_parameters')


@pytest.fixture(scope='module')
def libexec():
    from ament_index_python.packages import get_package_prefix

    return os.path.join(get_package_prefix(PACKAGE), 'lib', PACKAGE)


def _ros2_pkg_executables(libexec: str) -> list[str]:
    """What ``ros2 pkg executables`` lists (ros2pkg.api.get_executable_paths): executable files under lib/<pkg>."""
    found = []
    for directory, subdirectories, files in os.walk(libexec):
        subdirectories[:] = sorted(d for d in subdirectories if not d.startswith('.'))
        found += [name for name in sorted(files) if os.access(os.path.join(directory, name), os.X_OK)]
    return found


def test_every_console_script_is_where_ros2_run_and_launch_look(libexec):
    assert os.path.isdir(libexec), f'{libexec} missing (launch_ros: "libexec directory ... does not exist")'
    assert sorted(_ros2_pkg_executables(libexec)) == sorted(EXECUTABLES)
    for name in EXECUTABLES:
        path = shutil.which(name, path=libexec)  # launch_ros' ExecutableInPackage
        assert path is not None, name
        assert os.access(path, os.X_OK) and os.path.isfile(path), path
        assert os.path.samefile(path, shutil.which(name, path=os.path.dirname(os.path.realpath(path)))), name


def test_the_links_are_relative_and_make_keeps_them(libexec):
    venv = ROOT / '.venv'
    if not os.path.samefile(os.path.dirname(os.path.dirname(libexec)), venv):
        pytest.skip('not the Makefile venv')
    for name in EXECUTABLES:
        link = os.path.join(libexec, name)
        assert os.readlink(link) == f'../../bin/{name}', name
    # make: nothing to do (the rule runs only when a link is missing; make -q exits 1 if it would run)
    done = subprocess.run(['make', '--no-print-directory', '-q', 'venv'], cwd=ROOT, env=dict(os.environ),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr


def test_ros2_run_s_planner_node_starts_and_stops(libexec):
    """``ros2 run base_reaction_planner planner_node --ros-args --params-file ...`` runs this file with these
    arguments (ros2run ``run_executable``): it serves, and SIGINT ends it cleanly."""
    compile_kernels()
    executable = shutil.which('planner_node', path=libexec)
    env = dict(os.environ, PYTHONUNBUFFERED='1')
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST' and 1 <= int(env['ROS_DOMAIN_ID']) <= 101
    child = subprocess.Popen([executable, '--ros-args', '--params-file', str(PARAMS_FILE),
                              '-r', f'__ns:={unique_namespace("brp_run")}'],
                             env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = []
    reader = threading.Thread(target=lambda: lines.extend(child.stdout), daemon=True)
    reader.start()
    try:
        wait_for(lambda: any('ready: service' in line for line in lines) or child.poll() is not None,
                 timeout=60.0, interval=0.05, what='planner_node to be ready')
        assert child.poll() is None, ''.join(lines)
        child.send_signal(signal.SIGINT)
        started = time.monotonic()
        assert child.wait(timeout=30) == 0, ''.join(lines)
        print(f'planner_node exited {time.monotonic() - started:.3f} s after SIGINT')
        reader.join(timeout=10)
        assert 'Traceback' not in ''.join(lines), ''.join(lines)
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate(timeout=10)
