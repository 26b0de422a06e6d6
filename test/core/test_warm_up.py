"""``core.warm_up`` loads every compiled kernel before a request needs it (the node runs it when it starts).

Checked in a fresh process (in this one earlier tests have loaded the kernels already): before, no kernel
has a compiled signature; after one warm_up, every kernel of every method has one (global's frames for
complex arguments too: its complex-step derivatives), a second warm_up returns at once, every method's
plan of the space arm then needs no kernel variant it did not load, and with the kernels switched off it
does nothing.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from base_reaction_planner.core.model import compiled
from helpers.paths import ROOT

SCRIPT = """
from base_reaction_planner.core.methods import compiled_pinv
from base_reaction_planner.core.methods.stepwise import compiled_search
from base_reaction_planner.core.model import compiled, compiled_resolver
from base_reaction_planner.core.warm_up import warm_up

def kernels():
    return [*compiled._compiled(), *compiled_resolver._compiled(), compiled_pinv._compiled(),
            *compiled_search._compiled()]

print("before", sum(len(k.signatures) for k in kernels()))
print("seconds", warm_up())
print("loaded", min(len(k.signatures) for k in kernels()))
print("complex", any("complex" in str(s) for s in compiled._compiled()[1].signatures))
print("again", warm_up())
# a request on another arm (the shipped space arm) needs no kernel variant that warm_up did not load
import dataclasses
from pathlib import Path
from base_reaction_planner import parameters
from base_reaction_planner.core import planner
from base_reaction_planner.core.problem import PlanningProblem
config = Path("config")
p = parameters.read_params_file(config / "space_arm_7dof.yaml",
                                overrides={"robot_description": (config / "space_arm_7dof.urdf").read_text()})
problem = PlanningProblem(parameters.build_chain(p), p["start_positions"], p["goal"], p["duration"],
                          p["max_acceleration"], tuple(p["robot.redundant_joints"]),
                          dataclasses.replace(parameters.build_settings(p), global_max_intervals=16))
loaded = [len(k.signatures) for k in kernels()]
for method in ("fixed", "pinv", "local", "report", "global") if compiled.enabled() else ():
    try:
        planner.plan(problem, method, "force")
    except Exception:
        pass
print("new", sum(len(k.signatures) for k in kernels()) - sum(loaded))
"""


def _run(**env) -> dict[str, str]:
    out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, cwd=ROOT, timeout=600,
                         env=dict(os.environ, PYTHONPATH=str(ROOT), **env))
    assert out.returncode == 0, out.stderr
    return dict(line.split(" ", 1) for line in out.stdout.strip().splitlines())


@pytest.mark.skipif(not compiled.enabled(), reason="Numba is not installed: there is nothing to load")
def test_warm_up_loads_every_kernel_once():
    result = _run()
    assert result["before"] == "0"
    assert float(result["seconds"]) > 0.0
    assert int(result["loaded"]) >= 1 and result["complex"] == "True"
    assert result["again"] == "0.0"
    assert result["new"] == "0"  # nothing left for the first request to load


def test_warm_up_does_nothing_with_the_kernels_off():
    result = _run(**{compiled.ENV: "0"})
    assert result["seconds"] == "0.0" and result["loaded"] == "0"
