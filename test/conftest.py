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

import pytest

from helpers.ros_environment import MAX_DOMAIN, MIN_DOMAIN, set_ros_environment  # noqa: E402

set_ros_environment()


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
    assert MIN_DOMAIN <= domain <= MAX_DOMAIN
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
