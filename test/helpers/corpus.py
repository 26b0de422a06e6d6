"""Arms we did not write: URDFs of example-robot-data, each with a params file (a helper, not a test).

The URDFs come with the pinned ``example-robot-data`` distribution (files only, no Python module: its loaders
are another package), found by path from the installed distribution. The params files in test/data/corpus
choose a chain (root and tip links), the redundant joints, a start and a 0.15 m line, in zero gravity; the
starts were searched for cond(J_n) ≤ 5 at the start and along the ``fixed`` motion, so the lines are
representative, not near a singularity. No URDF has acceleration limits (URDF cannot hold them).

Also here: the 7-joint DH chain of the tests with a 2 rad/s speed limit on every joint (no acceleration or
effort limits), the arm on which ``global`` used to answer SINGULAR_PATH under the optimal timing.
"""

from __future__ import annotations

import dataclasses
import functools
from importlib.metadata import distribution
from pathlib import Path

from base_reaction_planner import parameters
from base_reaction_planner.core.problem import PlanningProblem
from helpers.paths import ROOT
from helpers.planning_fixtures import seven_problem, with_joint

DATA = ROOT / "test" / "data" / "corpus"
ROBOTS = "cmeel.prefix/share/example-robot-data/robots"
"""Where example-robot-data puts its robots, relative to site-packages."""

URDFS = {
    "ur10": "ur_description/urdf/ur10_robot.urdf",
    "baxter_left": "baxter_description/urdf/baxter.urdf",
    "talos_left": "talos_data/robots/talos_left_arm.urdf",
    "tiago_arm": "tiago_description/robots/tiago.urdf",
    "so100": "so_arm_description/urdf/so100.urdf",
}
"""arm → its URDF under example-robot-data's robots/ (the params file is test/data/corpus/<arm>.yaml)."""
ARMS = tuple(URDFS)
SEVEN_JOINT_ARMS = ("baxter_left", "tiago_arm")
"""The arms of 7 joints: the pose task leaves them one redundant joint."""
SEVEN_SPEED_LIMIT = 2.0  # [rad/s | m/s] on every joint of the 7-joint DH chain


def urdf_path(arm: str) -> Path:
    """The installed URDF file of ``arm``."""
    path = Path(distribution("example-robot-data").locate_file(f"{ROBOTS}/{URDFS[arm]}"))
    if not path.is_file():
        raise FileNotFoundError(f"example-robot-data has no {URDFS[arm]} at {path}")
    return path


def params_path(arm: str) -> Path:
    return DATA / f"{arm}.yaml"


@functools.cache
def urdf_text(arm: str) -> str:
    return urdf_path(arm).read_text()


@functools.cache
def configuration(arm: str) -> parameters.Configuration:
    """The arm's params file with its URDF as ``robot_description``, as the node and the command line load it."""
    return parameters.Configuration.from_file(params_path(arm), overrides={"robot_description": urdf_text(arm)})


def problem(arm: str, **settings) -> PlanningProblem:
    """The arm's default request (``seven_dof``: the 7-joint DH chain at 2 rad/s), with settings overridden."""
    if arm == "seven_dof":
        base = seven_problem()
        chain = base.chain
        for name in chain.joint_names:
            chain = with_joint(chain, name, velocity=SEVEN_SPEED_LIMIT)
        return dataclasses.replace(base, chain=chain, settings=dataclasses.replace(base.settings, **settings))
    base = configuration(arm).problem()
    return dataclasses.replace(base, settings=dataclasses.replace(base.settings, **settings))


def pinocchio_case(arm: str) -> tuple[str, str, str, str, tuple[float, float, float]]:
    """(URDF text, root, tip, base frame, tool point) for :class:`helpers.pinocchio_oracle.PinocchioArm`.

    SO-100 names its jaw joint like its tip link (``gripper``), which Pinocchio's model reduction cannot tell
    apart: the jaw joint (off the chain, held at zero) is renamed in Pinocchio's copy of the text.
    """
    p = configuration(arm).params
    xml = urdf_text(arm)
    if arm == "so100":
        xml = xml.replace('<joint name="gripper" type="revolute">', '<joint name="gripper_jaw" type="revolute">', 1)
    return (xml, p["robot.base_link"], p["robot.tip_link"], p["robot.base_frame"] or p["robot.base_link"],
            tuple(p["robot.tool_xyz"]))
