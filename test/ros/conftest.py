"""Fixtures of the ROS-side tests."""

import pytest


@pytest.fixture(scope='module')
def srv():
    """The service type (imported lazily: the interfaces package is built into the venv by the Makefile)."""
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    return PlanPointToPoint
