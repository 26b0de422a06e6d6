"""The shipped heavy station arm (config/station_arm_7dof.urdf + .yaml): its design claims and its limits.

What these tests prove (its FK, J and base wrench against Pinocchio: test/core/model/test_urdf.py):

* The params file and URDF load as the node loads them: 7 revolute joints, 4 redundant, 0.07 rad/s joints,
  acceleration limits from joint_limits.*.
* The design is SSRMS-sized: 1700–1900 kg, every body's inertia physically realisable, about 18 m from the
  shoulder to the grapple point stretched out; the default request is a 1.5 m line in 30 s (3001 output
  samples) with |a|max a little above the cycloid's minimum, far from singularities along the way.
* ``fixed`` and ``pinv`` plan it within every limit with margin; ``local`` within every limit (its steps are
  bounded by the redundant joints' limits); ``report`` (not executable by design) reaches no limit check.
"""

from __future__ import annotations

import numpy as np
import pytest

from base_reaction_planner.core import checks
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model.urdf import parse_urdf
from base_reaction_planner.core.timing.cycloid import CycloidProfile, minimum_acceleration
from helpers.station_arm import CHAIN, PARAMS, URDF, plan, problem


def test_the_arm_loads_as_the_node_loads_it():
    assert CHAIN.dof == 7 and all(CHAIN.is_revolute) and CHAIN.base_frame == "base_link"
    assert len(PARAMS["robot.redundant_joints"]) == 4
    np.testing.assert_array_equal(CHAIN.velocity_limits, np.full(7, 0.07))
    np.testing.assert_array_equal(CHAIN.acceleration_limits, [0.02, 0.02, 0.02, 0.02, 0.03, 0.03, 0.04])
    assert np.all(np.isfinite(CHAIN.effort_limits)) and np.all(CHAIN.effort_limits >= 1000.0)


def test_masses_inertias_and_reach_are_station_sized():
    assert 1700.0 <= CHAIN.total_mass <= 1900.0
    for link in parse_urdf(URDF).links.values():
        if link.inertial.mass == 0.0:
            continue
        a, b, c = np.linalg.eigvalsh(link.inertial.inertia)
        assert a > 0 and a + b >= c * (1 - 1e-9), link.name  # a real rigid body
    stretched = kin.chain_frames(CHAIN, np.zeros(7))
    shoulder = stretched.joint_points[0, 2]  # the shoulder pitch axis
    assert 17.0 <= np.linalg.norm(stretched.ee_position[0] - shoulder) <= 19.0


def test_the_default_motion():
    start = kin.forward_kinematics(CHAIN, PARAMS["start_positions"])
    distance = float(np.linalg.norm(np.asarray(PARAMS["goal"]) - start))
    assert distance == pytest.approx(1.5, abs=1e-3)
    assert PARAMS["duration"] == 30.0 and problem().sample_times().size == 3001
    low = minimum_acceleration(distance, PARAMS["duration"])
    assert 1.1 * low <= PARAMS["max_acceleration"] <= 1.4 * low
    CycloidProfile.solve(PARAMS["duration"], distance, PARAMS["max_acceleration"], "upper")  # feasible
    jn = kin.jacobian(CHAIN, plan("fixed").positions)[:, :, list(problem().split().nonredundant)]
    assert np.max(np.linalg.cond(jn)) < 5.0


@pytest.mark.parametrize("method", ["fixed", "pinv"])
def test_fixed_and_pinv_keep_within_every_limit_with_margin(method):
    result = plan(method)
    assert result.executable
    for quantity, (fraction, joint) in checks.limit_usage(result).items():
        assert fraction < 0.7, (method, quantity, fraction, joint)


@pytest.mark.parametrize("cost", ["force", "moment"])
def test_local_keeps_within_every_limit(cost):
    result = plan("local", cost)
    assert result.executable
    use = checks.limit_usage(result)
    assert max(fraction for fraction, _ in use.values()) <= 1.0, use
    checks.check_limits(result)
