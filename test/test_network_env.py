"""The network rule: DDS discovery stays on loopback everywhere we start ROS.

ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST must be in force in this test process
(set by conftest.py before rclpy is imported), in the processes it starts,
and in every make target (the Makefile exports it, not overridable) and CI.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys

import pytest

from helpers.paths import ROOT

MAKEFILE = ROOT / 'Makefile'


def test_test_process_is_localhost_only():
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert 'ROS_STATIC_PEERS' not in os.environ


def test_test_run_has_its_own_domain_id():
    domain = int(os.environ['ROS_DOMAIN_ID'])
    assert 1 <= domain <= 101  # 0 is the shared default; >101 is invalid on Linux


def test_pick_domain_id_range():
    from helpers.ros_environment import pick_domain_id

    ids = {pick_domain_id(pid) for pid in range(5000)}
    assert ids == set(range(1, 102))


def test_child_processes_inherit_it():
    code = 'import os; e = os.environ; print(e["ROS_AUTOMATIC_DISCOVERY_RANGE"], e["ROS_DOMAIN_ID"])'
    out = subprocess.run(
        [sys.executable, '-c', code],
        capture_output=True, text=True, timeout=60, check=True,
    ).stdout.split()
    assert out == ['LOCALHOST', os.environ['ROS_DOMAIN_ID']]


def test_makefile_exports_it_before_any_rule():
    text = MAKEFILE.read_text()
    head = text.split('\n.PHONY', 1)[0]
    assert re.search(r'^override ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST$', head, re.M)
    assert re.search(r'^export ROS_AUTOMATIC_DISCOVERY_RANGE$', head, re.M)
    assert re.search(r'^export ROS_DOMAIN_ID$', head, re.M)
    first_rule = re.search(r'^[\w./$()-]+:(?!=)', text, re.M)
    assert first_rule and text.index('ROS_AUTOMATIC_DISCOVERY_RANGE :=') < first_rule.start()


@pytest.mark.skipif(shutil.which('make') is None, reason='make not installed')
def test_make_targets_see_localhost_even_if_the_caller_says_otherwise():
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET')
    env.pop('ROS_DOMAIN_ID')
    for args in ([], ['ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET']):
        out = subprocess.run(
            ['make', '-s', '--no-print-directory', '-C', str(ROOT), 'ros-env', *args],
            env=env, capture_output=True, text=True, timeout=60, check=True,
        ).stdout
        values = dict(line.split('=', 1) for line in out.split())
        assert values['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
        assert 1 <= int(values['ROS_DOMAIN_ID']) <= 100


def test_ci_script_runs_make_test_with_it():
    text = (ROOT / '.ci' / 'run').read_text()
    assert 'set -euo pipefail' in text
    assert 'export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST' in text
    assert re.search(r'^make test$', text, re.M)
