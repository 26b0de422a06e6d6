"""The planning methods by name: the registry :func:`base_reaction_planner.core.planner.plan` dispatches on.

A new method is a function ``(problem, objective) -> Plan`` and one
:class:`~.base.Method` entry here (CONTRIBUTING.md says what else it needs).
"""

from __future__ import annotations

from base_reaction_planner.core.errors import InvalidRequest
from base_reaction_planner.core.methods.base import Method
from base_reaction_planner.core.methods.fixed import plan_fixed
from base_reaction_planner.core.methods.integral.refinement import plan_global
from base_reaction_planner.core.methods.pinv import plan_pinv
from base_reaction_planner.core.methods.stepwise.scheme import plan_local, plan_report
from base_reaction_planner.core.settings import REQUEST_DEFAULTS

REGISTRY: dict[str, Method] = {m.name: m for m in (
    Method("global", "the least integral cost ∫B dt over the whole motion, within every joint limit (default)",
           plan_global, falls_back=True),
    Method("local", "the report's step-by-step optimisation with continuous velocities, the redundant joints' "
           "limits and a braking phase", plan_local),
    Method("report", "the report's step-by-step scheme as printed: B at each step end; joint velocities jump "
           "(not executable)", plan_report),
    Method("fixed", "the redundant joints held still (the baseline)", plan_fixed, cost_free=True),
    Method("pinv", "least-norm joint velocities q̇ = J⁺v", plan_pinv, cost_free=True),
)}
METHODS: tuple[str, ...] = tuple(REGISTRY)
"""The method names a request may give."""
DEFAULT_METHOD = REQUEST_DEFAULTS.method


def method(name: str) -> Method:
    """The registered method ``name``, or :class:`InvalidRequest` naming the known ones."""
    try:
        return REGISTRY[name]
    except (KeyError, TypeError):
        raise InvalidRequest(f"unknown method {name!r}; known methods: {', '.join(METHODS)}") from None
