"""Test-wide ROS 2 environment and fixtures.

The network rule: every process that starts rclpy runs with
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` (DDS discovery on loopback only),
and each test run picks its own ``ROS_DOMAIN_ID`` so that two runs on one
machine do not see each other. Both are set here at import time of this
conftest, i.e. before pytest imports any test module and so before any
``import rclpy``; child processes started by tests inherit them.
"""

from __future__ import annotations

import os
import sys

import pytest

# Valid ROS 2 domain ids on Linux are 0..101 (0 is everyone's default: avoid).
_MIN_DOMAIN, _MAX_DOMAIN = 1, 101


def pick_domain_id(pid: int | None = None) -> int:
    """A per-run domain id in 1..101 derived from the process id."""
    pid = os.getpid() if pid is None else pid
    return _MIN_DOMAIN + pid % (_MAX_DOMAIN - _MIN_DOMAIN + 1)


def _set_ros_environment() -> None:
    if 'rclpy' in sys.modules:  # too late for the process-wide rmw settings
        raise RuntimeError('rclpy was imported before test/conftest.py set the ROS env')
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.pop('ROS_STATIC_PEERS', None)
    os.environ.pop('ROS_LOCALHOST_ONLY', None)  # deprecated; would only warn
    os.environ['ROS_DOMAIN_ID'] = str(pick_domain_id())
    # One BLAS thread, as the package itself sets (before numpy is imported by any test module)
    for variable in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS'):
        os.environ.setdefault(variable, '1')
    # ament_index (get_package_share_directory) needs the venv, an ament
    # prefix, on AMENT_PREFIX_PATH; the Makefile sets it, a bare pytest may not.
    if not os.environ.get('AMENT_PREFIX_PATH'):
        os.environ['AMENT_PREFIX_PATH'] = sys.prefix


_set_ros_environment()


def pytest_report_header(config):
    return (
        f"ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']} "
        f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}"
    )


@pytest.fixture(scope='session', autouse=True)
def ros_environment():
    """Check, for every test, that the loopback-only ROS environment is in force."""
    assert os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') == 'LOCALHOST'
    domain = int(os.environ['ROS_DOMAIN_ID'])
    assert _MIN_DOMAIN <= domain <= _MAX_DOMAIN
    return {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'ROS_DOMAIN_ID': domain}


@pytest.fixture
def ros_context():
    """A fresh, initialised rclpy Context, shut down after the test.

    Create nodes and executors with ``context=ros_context``. rclpy is imported
    lazily here, so tests that do not use ROS do not need it.
    """
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        if context.ok():
            rclpy.shutdown(context=context)


@pytest.fixture
def ros_context_factory():
    """Make more initialised Contexts (e.g. one per simulated process); all shut down after."""
    import rclpy
    from rclpy.context import Context

    contexts = []

    def make():
        context = Context()
        rclpy.init(context=context)
        contexts.append(context)
        return context

    yield make
    for context in reversed(contexts):
        if context.ok():
            rclpy.shutdown(context=context)
