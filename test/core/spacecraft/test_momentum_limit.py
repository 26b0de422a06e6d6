"""max_base_angular_momentum: a limit on the arm's |L| about the base origin that every plan keeps.

The optimised speed laws keep it inside their optimisation (|L| = |l(s)| ṡ, so |l|² β ≤ L² is linear in the
phase-plane variable, like a joint speed limit); every other plan is checked against it and refused with the
peak and the shortest duration that meets it.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from base_reaction_planner.core import planner
from base_reaction_planner.core.errors import InfeasibleTiming
from helpers.space_arm import problem

LIMIT = 60.0  # N m s: below fixed's cycloid peak (78.6) and above global's (53.8)


def test_a_plan_above_the_limit_is_refused_with_the_peak_and_a_duration_that_works():
    with pytest.raises(InfeasibleTiming, match=r"peak \|L\| 78\.\d+ N m s .* above max_base_angular_momentum 60") as err:
        planner.plan(problem(max_base_angular_momentum=LIMIT), "fixed", "force")
    shortest = float(str(err.value).split("takes ")[1].split(" s")[0])
    assert shortest > 2.0  # longer than the request: a real fix
    slower = planner.plan(problem(max_base_angular_momentum=LIMIT, timing="time_optimal"), "fixed", "force")
    assert slower.time[-1] == pytest.approx(shortest, rel=1e-5)  # the message's 6 digits
    assert slower.summary.peak_angular_momentum <= LIMIT * (1 + 1e-3)


def test_global_plans_below_it_where_its_optimum_is():
    plan = planner.plan(problem(max_base_angular_momentum=LIMIT), "global", "force")
    assert plan.summary.peak_angular_momentum <= LIMIT


@pytest.mark.parametrize("timing", ["optimal", "min_peak"])
def test_the_optimised_laws_keep_it_inside(timing):
    free = planner.plan(dataclasses.replace(problem(timing=timing), duration=2.4), "fixed", "force")
    assert free.summary.peak_angular_momentum > LIMIT  # it binds
    kept = planner.plan(dataclasses.replace(problem(timing=timing, max_base_angular_momentum=LIMIT), duration=2.4),
                        "fixed", "force")
    assert kept.summary.peak_angular_momentum == pytest.approx(LIMIT, rel=2e-3)
    peaks = np.linalg.norm(kept.angular_momentum, axis=1)
    assert np.max(peaks) <= LIMIT * (1 + 1e-3)


def test_an_infeasible_duration_names_the_limit():
    with pytest.raises(InfeasibleTiming, match="the max_base_angular_momentum 60 N m s"):
        planner.plan(problem(timing="optimal", max_base_angular_momentum=LIMIT), "fixed", "force")


def test_the_baseline_ignores_it():
    """The service's baseline is the fixed cycloid plan without base limits: it is always made."""
    result = planner.plan_with_baseline(problem(max_base_angular_momentum=LIMIT), "global", "force")
    assert result.baseline is not None and result.baseline.summary.peak_angular_momentum > LIMIT
