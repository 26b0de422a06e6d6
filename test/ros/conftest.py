"""Fixtures of the ROS-side tests."""

import pytest

from helpers.ros_rig import RosRig


@pytest.fixture(scope='module')
def srv():
    """The service type (imported lazily: the interfaces package is built into the venv by the Makefile)."""
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    return PlanPointToPoint


@pytest.fixture(scope='module')
def rig():
    """One RosRig per test module: a server context for the planners it starts, a client node to call them."""
    with RosRig() as r:
        yield r
