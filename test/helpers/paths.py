"""Where things are: the repository root and the files the tests read."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
"""The repository root."""
CONFIG = ROOT / "config"
"""The shipped params files and URDFs."""
TEST_ARM_URDF = ROOT / "test" / "data" / "test_arm.urdf"
"""A URDF written for the tests: fixed joints to merge, a prismatic joint, rotated frames, branches."""
