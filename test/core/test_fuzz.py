"""Property-based tests of the core planner (hypothesis; seeded, database-free, bounded).

Random requests — goals inside the workspace, on its boundary, outside it, at
the start, nanometres to micrometres from it, near the singular line through
the shoulder; durations, accelerations, optimisation steps, start
configurations, every method and cost — on the report's arm and on the
7-joint test chain (prismatic joint, 4 redundant joints). For every one:

* ``planner.plan`` returns a plan or raises a :class:`PlanningError` with a
  message; nothing else escapes, and no warning is emitted (warnings are
  errors here);
* every plan passes the independent checks of :mod:`plan_oracle` (Pinocchio's
  RNEA of the returned q, q̇, q̈ is the returned wrench; q, q̇, q̈ agree by
  finite differences; the end effector is on the line from start to goal;
  both ends at rest except ``report``; within the limits).

What hypothesis found is kept as ordinary tests in test_degenerate_requests.py.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import COST_CASES
from base_reaction_planner.core.errors import PlanningError
from base_reaction_planner.core.model import kinematics as kin
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.model.vectors import norm
from base_reaction_planner.core.model.workspace import reach_bound
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import PlannerSettings
from helpers.chains import seven_dof_chain
from helpers.plan_oracle import Oracle, motion_of_plan
from helpers.planning_fixtures import with_joint

FUZZ = settings(derandomize=True, database=None, deadline=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])

NASA = ref.nasa_4dof()
NASA_ORACLE = Oracle("nasa_4dof", NASA)
SEVEN = with_joint(seven_dof_chain(), "joint_4", lower=-0.3, upper=0.6)  # a finite reach bound (1.9 m)
SEVEN_ORACLE = Oracle("seven_dof", SEVEN)
SEVEN_REDUNDANT = ("joint_2", "joint_5", "joint_6", "joint_7")
PLANNING_CODES = {"invalid_request", "invalid_start_state", "goal_unreachable", "infeasible_timing",
                  "singular_path", "unresolved_motion", "joint_limits"}


def log_uniform(low: float, high: float):
    return st.floats(np.log10(low), np.log10(high)).map(lambda x: float(10.0**x))


def unit_vectors():
    def unit(azimuth, height):
        return np.array([np.sqrt(1 - height**2) * np.cos(azimuth), np.sqrt(1 - height**2) * np.sin(azimuth), height])

    return st.builds(unit, st.floats(0.0, 2.0 * np.pi), st.floats(-1.0, 1.0))


@st.composite
def goals(draw, chain, start: np.ndarray):
    """A goal of one of the kinds in the module doc, for a chain starting at ``start``."""
    start_point = kin.forward_kinematics(chain, start)
    bound = reach_bound(chain)
    kind = draw(st.sampled_from(["inside", "inside", "inside", "boundary", "outside", "at_start", "near_start",
                                 "through_shoulder"]))
    u = draw(unit_vectors())
    if kind == "inside":
        return start_point + draw(st.floats(0.01, 0.4 * bound.radius)) * u
    if kind == "boundary":
        return bound.centre + bound.radius * (1.0 + draw(st.floats(-1e-3, 1e-3))) * u
    if kind == "outside":
        return bound.centre + bound.radius * draw(st.floats(1.001, 5.0)) * u
    if kind == "at_start":
        return start_point + draw(st.sampled_from([0.0, 1e-12, 1e-10])) * u
    if kind == "near_start":
        return start_point + draw(log_uniform(1e-10, 1e-5)) * u
    return 2.0 * bound.centre - start_point + draw(st.floats(0.0, 0.05)) * u  # the line passes the first joint


@dataclass(frozen=True)
class Case:
    """One fuzzed request in plain numbers (so a counterexample prints as one line)."""

    start: tuple
    goal: tuple
    duration: float
    max_acceleration: float
    time_step: float
    root: str
    method: str
    cost: str
    seven: bool = False

    def problem(self) -> PlanningProblem:
        chain, redundant = (SEVEN, SEVEN_REDUNDANT) if self.seven else (NASA, ("joint_1",))
        settings_ = PlannerSettings(time_step=self.time_step, cycloid_root=self.root, global_max_intervals=16)
        return PlanningProblem(chain, np.array(self.start), np.array(self.goal), self.duration,
                               self.max_acceleration, redundant, settings_)


@st.composite
def cases(draw, seven: bool, methods):
    """A Case with the step count of the per-step methods bounded (for speed, not validity)."""
    chain, nominal = (SEVEN, np.full(7, 0.3)) if seven else (NASA, ref.START_POSITIONS)
    spread = draw(st.sampled_from([0.0, 0.0, 0.05, 0.5, np.pi]))
    start = nominal + np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=chain.dof,
                                             max_size=chain.dof))) * spread
    goal = draw(goals(chain, start))
    duration = draw(st.one_of(log_uniform(1e-3, 5.0), st.floats(0.5, 5.0), st.floats(0.5, 5.0)))
    method = draw(st.sampled_from(methods))
    max_steps = {"report": 4, "local": 40}.get(method, 40)
    time_step = duration / draw(st.floats(0.5, max_steps)) if method in ("report", "local") else 0.1
    distance = norm(goal - kin.forward_kinematics(chain, start))
    need = 4.0 * np.pi * distance / (2.2018 * duration**2)  # the cycloid's least |v̇|max
    max_acceleration = draw(st.one_of(log_uniform(1e-3, 1e4), st.floats(0.5, 50.0).map(lambda x: x * need + 1e-9),
                                      st.floats(1.0, 5.0).map(lambda x: x * need + 1e-9)))
    costs = ("force", "moment") if method == "global" and not seven else COST_CASES  # combined: 3 optimisations
    return Case(tuple(start.tolist()), tuple(goal.tolist()), duration, max_acceleration, max(time_step, 1e-4),
                draw(st.sampled_from(["upper", "lower"])), method, draw(st.sampled_from(costs)), seven)


def plan_and_check(case: Case):
    """Plan ``case``; a PlanningError with a message, or a plan that passes the oracle."""
    oracle = SEVEN_ORACLE if case.seven else NASA_ORACLE
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            plan = planner.plan(case.problem(), case.method, case.cost)
        except PlanningError as exc:
            event(f"{case.method}: {exc.code}")
            assert exc.code in PLANNING_CODES, exc.code
            assert str(exc).strip(), "a failure without a message"
            return None
    event(f"{case.method}: success")
    failures = oracle.check(motion_of_plan(plan))
    assert not failures, failures
    assert plan.summary.max_tracking_error <= 1e-9
    return plan


@settings(FUZZ, max_examples=200)
@given(cases(False, ("fixed", "pinv", "local", "fixed", "pinv", "local", "global")))
def test_cheap_methods_on_the_report_arm(case):
    plan_and_check(case)


@settings(FUZZ, max_examples=20)
@given(cases(False, ("report", "global")))
def test_report_and_global_on_the_report_arm(case):
    plan_and_check(case)


@settings(FUZZ, max_examples=30)
@given(cases(True, ("fixed", "pinv", "local", "global")))
def test_every_method_on_the_seven_joint_chain(case):
    plan_and_check(case)
