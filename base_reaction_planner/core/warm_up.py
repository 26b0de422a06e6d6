"""Load the compiled kernels before a request needs them.

A process's first use of the Numba kernels loads them from the on-disk cache (compiles them on the first
run after an installation): 1–3 s that would otherwise fall on the first request. :func:`warm_up` plans a
short motion of the report's arm once with every method, coarsely, which compiles or loads every kernel
for every type it is called with (they do not depend on the arm). The node runs it in a background thread
when it starts.
"""

from __future__ import annotations

import threading
import time

from base_reaction_planner.core import planner
from base_reaction_planner.core.errors import PlanningError
from base_reaction_planner.core.methods.registry import METHODS
from base_reaction_planner.core.model import compiled
from base_reaction_planner.core.model import reference_arm as ref
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.settings import HookeJeevesOptions, PlannerSettings

_lock = threading.Lock()
_warm = False


def warm_up() -> float:
    """Plan the report's example once with every method (steps of 0.5 s, one refinement level, a small
    Hooke–Jeeves budget); the seconds it took. Once per process (later calls return 0 at once), and 0 when
    the kernels are off (no Numba, or switched off)."""
    global _warm
    if not compiled.enabled():
        return 0.0
    with _lock:
        if _warm:
            return 0.0
        seconds = _plan_every_method()
        _warm = True
        return seconds


def _plan_every_method() -> float:
    started = time.perf_counter()
    settings = PlannerSettings(time_step=0.5, global_max_intervals=8, hooke_jeeves=HookeJeevesOptions(max_evaluations=40))
    problem = PlanningProblem(ref.nasa_4dof(), ref.START_POSITIONS, ref.GOAL_POINT, ref.DURATION, ref.MAX_ACCELERATION,
                              settings=settings)
    for method in METHODS:
        try:
            planner.plan(problem, method, "force")
        except PlanningError:  # a coarse plan may miss a limit: the kernels ran all the same
            pass
    return time.perf_counter() - started
