"""Property-based test of the planning service over DDS (hypothesis; seeded, database-free, bounded).

One planner node (config/nasa_4dof.yaml, burst publishing) answers random
requests — every field random, malformed or not, zero or not (zero: the
parameter). For every response:

* it comes, and it is never INTERNAL_ERROR;
* a malformed field (NaN, inf, a negative time, a wrong number of start
  positions, an unknown cost or method) is INVALID_REQUEST, whatever else is
  wrong (the first step of the error precedence);
* a failure has a message and no trajectory;
* a success passes the independent checks of :mod:`plan_oracle` on the
  trajectory's q, q̇, q̈ and the base_wrench messages (Pinocchio RNEA, finite
  differences, the end effector on the line, at rest at both ends except
  ``report``, within the limits), starts at the requested start state and
  lasts the requested duration.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from base_reaction_planner import parameters
from base_reaction_planner.core.model.kinematics import forward_kinematics
from helpers.plan_oracle import Motion, Oracle
from helpers.ros_rig import PARAMS_FILE, RosRig, trajectory_arrays, wrench_arrays

PARAMS = parameters.read_params_file(PARAMS_FILE)
CHAIN = parameters.build_chain(PARAMS)
ORACLE = Oracle("nasa_4dof", CHAIN)
Q0 = np.array(PARAMS["start_positions"])
START_POINT = forward_kinematics(CHAIN, Q0)
SHOULDER = np.array(PARAMS["robot.base_xyz"])
STEP_OF_MESSAGE = re.compile(r"largest step ([0-9.eE+-]+) rad/s\^2")


@pytest.fixture(scope="module")
def planner():
    """The node in this process (test/core/test_fuzz.py plans with warnings as errors, on the same code)."""
    with RosRig() as rig:
        yield rig.start_planner({"wrench_publish_mode": "burst"})


def _unit(draw):
    azimuth, height = draw(st.floats(0.0, 2.0 * np.pi)), draw(st.floats(-1.0, 1.0))
    return np.array([np.sqrt(1 - height**2) * np.cos(azimuth), np.sqrt(1 - height**2) * np.sin(azimuth), height])


BAD_NUMBERS = st.sampled_from([math.nan, math.inf, -math.inf, -1.0])


@st.composite
def requests(draw):
    """Request fields; about one in four has one malformed field, one in ten a zero (parameter) one."""
    start = draw(st.one_of(
        st.just([]),
        st.lists(st.floats(-0.3, 0.3), min_size=4, max_size=4).map(lambda d: (Q0 + np.array(d)).tolist())))
    u = _unit(draw)
    kind = draw(st.sampled_from(["near", "near", "near", "near", "at_start", "micro", "outside", "boundary",
                                 "shoulder", "zero"]))
    start_point = forward_kinematics(CHAIN, np.array(start)) if start else START_POINT
    goal = {
        "near": lambda: start_point + draw(st.floats(0.02, 0.6)) * u,
        "at_start": lambda: start_point.copy(),
        "micro": lambda: start_point + draw(st.floats(1e-9, 5e-6)) * u,
        "outside": lambda: SHOULDER + draw(st.floats(2.01, 6.0)) * u,
        "boundary": lambda: SHOULDER + draw(st.floats(1.995, 2.005)) * u,
        "shoulder": lambda: 2.0 * SHOULDER - start_point + draw(st.floats(0.0, 0.02)) * u,
        "zero": lambda: np.zeros(3),
    }[kind]()
    method = draw(st.sampled_from(["fixed", "pinv", "local", "fixed", "pinv", "local", "global", "", "report"]))
    duration = draw(st.floats(0.3, 3.0))
    time_step = draw(st.floats(0.5, 1.5) if method == "report" else st.floats(0.05, 0.5))  # report: few steps
    if method in ("", "global"):
        cost = draw(st.sampled_from(["force", "moment"]))  # combined global: three optimisations per request
    else:
        cost = draw(st.sampled_from(["force", "moment", "combined", ""]))
    distance = np.linalg.norm((np.array(PARAMS["goal"]) if kind == "zero" else goal) - start_point)
    need = 4.0 * np.pi * distance / (2.2018 * duration**2)
    max_acceleration = draw(st.one_of(st.floats(0.5, 50.0), st.floats(0.5, 20.0).map(lambda x: x * need + 1e-6)))
    fields = dict(start_positions=start, goal=tuple(float(x) for x in goal), duration=duration,
                  max_acceleration=max_acceleration, time_step=time_step, cost=cost, method=method)
    zero = draw(st.sampled_from([None] * 9 + ["duration", "max_acceleration", "time_step"]))
    if zero:
        fields[zero] = 0.0
    flaw = draw(st.sampled_from([None] * 12 + ["duration", "max_acceleration", "time_step", "goal", "start",
                                               "count", "cost", "method"]))
    if flaw in ("duration", "max_acceleration", "time_step"):
        fields[flaw] = draw(BAD_NUMBERS)
    elif flaw == "goal":
        fields["goal"] = (fields["goal"][0], draw(BAD_NUMBERS), fields["goal"][2])
    elif flaw == "start":
        fields["start_positions"] = [0.0, draw(BAD_NUMBERS), -1.1, 2.16]
    elif flaw == "count":
        fields["start_positions"] = Q0.tolist()[:draw(st.sampled_from([1, 3]))]
    elif flaw == "cost":
        fields["cost"] = "torque"
    elif flaw == "method":
        fields["method"] = "bogus"
    return fields


def malformed(fields) -> bool:
    numbers = [fields["duration"], fields["max_acceleration"], fields["time_step"], *fields["goal"],
               *fields["start_positions"]]
    return (not all(math.isfinite(x) for x in numbers)
            or min(fields["duration"], fields["max_acceleration"], fields["time_step"]) < 0.0
            or len(fields["start_positions"]) not in (0, 4)
            or fields["cost"] not in ("", "force", "moment", "combined")
            or fields["method"] not in ("", "fixed", "pinv", "local", "global", "report"))


def check_success(response, fields):
    t, q, qd, qdd = trajectory_arrays(response.trajectory)
    stamps, force, moment = wrench_arrays(response.base_wrench)
    np.testing.assert_allclose(stamps, t, rtol=0, atol=1e-9)
    start = np.array(fields["start_positions"]) if fields["start_positions"] else Q0
    goal = np.array(fields["goal"]) if any(fields["goal"]) else np.array(PARAMS["goal"])
    duration = fields["duration"] or PARAMS["duration"]
    assert np.array_equal(q[0], start), "the first point is not the start state"
    assert abs(t[-1] - duration) <= 1e-9
    method = fields["method"] or PARAMS["method"]
    time_step = fields["time_step"] or PARAMS["time_step"]
    found = STEP_OF_MESSAGE.search(response.message)
    jumps = tuple(np.arange(1, int(duration / time_step) + 1) * time_step) + (duration,) \
        if method == "report" else ()
    motion = Motion(t, q, qd, qdd, force, moment, start, goal, at_rest=method != "report", jump_times=jumps,
                    acceleration_step=float(found.group(1)) if found else 0.0)
    failures = ORACLE.check(motion)
    assert not failures, (failures, response.message)
    if method != "report":
        assert response.executable, response.message


@settings(derandomize=True, database=None, deadline=None, max_examples=120, print_blob=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(fields=requests())
def test_every_request_is_answered_and_every_answer_holds(planner, fields):
    from base_reaction_planner_interfaces.srv import PlanPointToPoint

    response = planner.call(**fields)
    codes = PlanPointToPoint.Response
    event(f"{fields['method'] or 'default'}: {'success' if response.success else response.error_code}")
    assert response.error_code != codes.INTERNAL_ERROR, response.message
    if malformed(fields):
        assert response.error_code == codes.INVALID_REQUEST, (response.error_code, response.message)
    if response.success:
        assert response.error_code == codes.SUCCESS
        check_success(response, fields)
    else:
        assert response.message.strip()
        assert len(response.trajectory.points) == 0 and len(response.base_wrench) == 0
        assert not response.executable
