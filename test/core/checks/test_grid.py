"""The output-grid check (core/checks/grid.py): SINGULAR_PATH where the path is near a singularity, otherwise
UNRESOLVED_MOTION, each with what changes too fast, where, and what fixes it.

A plan whose samples agree is returned as is; one sample's acceleration made inconsistent with its neighbours (the
motion changes faster than the grid shows) is refused. (The allowance for declared steps is exercised by every
``local`` plan, whose accelerations step at every step boundary.) Which error depends only on cond(J_n) at that interval
against ``near_singular_condition``, computed here from the samples.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from base_reaction_planner.core.checks import check_resolved
from base_reaction_planner.core.errors import SingularPath, UnresolvedMotion
from base_reaction_planner.core.model import kinematics as kin
from helpers.planning_fixtures import report_plan


def _spoilt(plan, k: int, joint: int, size: float):
    """The plan with q̈ of one joint at one sample off by ``size`` (the others unchanged)."""
    qdd = plan.accelerations.copy()
    qdd[k, joint] += size
    return dataclasses.replace(plan, accelerations=qdd)


def _cond(plan, k: int) -> float:
    non = list(plan.problem.split().nonredundant)
    jac = kin.jacobian(plan.problem.chain, plan.positions[k - 1:k + 2])[:, :, non]
    return float(np.max(np.linalg.cond(jac)))


def test_a_consistent_plan_passes():
    plan = report_plan("fixed", "force")
    assert check_resolved(plan) is plan


def test_a_well_conditioned_interval_that_the_grid_does_not_resolve_is_an_unresolved_motion():
    plan = report_plan("fixed", "force")
    k = 100  # t = 1 s, cond(J_n) about 2 on the report's line
    assert _cond(plan, k) < plan.problem.settings.near_singular_condition
    with pytest.raises(UnresolvedMotion) as info:
        check_resolved(_spoilt(plan, k, 2, 5.0))
    text = str(info.value)
    assert "joint_3 goes from acceleration" in text
    assert "between t = 0.99 s and 1 s" in text or "between t = 1 s and 1.01 s" in text
    assert "sample_period" in text and "well conditioned" in text and "close to a singularity" not in text
    suggested = float(re.search(r"try ([\d.e-]+) s", text).group(1))
    assert 0.0 < suggested < plan.problem.sample_spacing


def test_the_same_interval_is_a_singular_path_below_its_condition_number():
    """near_singular_condition below the interval's cond(J_n): the same failure is then the path's."""
    plan = report_plan("fixed", "force")
    k = 100
    cond = _cond(plan, k)
    strict = dataclasses.replace(plan.problem, settings=dataclasses.replace(plan.problem.settings,
                                                                            near_singular_condition=cond / 2))
    with pytest.raises(SingularPath) as info:
        check_resolved(dataclasses.replace(_spoilt(plan, k, 2, 5.0), problem=strict))
    assert "close to a singularity" in str(info.value) and "near_singular_condition" in str(info.value)
