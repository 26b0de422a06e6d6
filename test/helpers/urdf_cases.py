"""URDF arms the tests load: the shipped URDFs and the test arm, each with a chain to cut out of it."""

from helpers.paths import CONFIG, TEST_ARM_URDF

NASA = (CONFIG / "nasa_4dof.urdf").read_text()
SPACE_ARM = (CONFIG / "space_arm_7dof.urdf").read_text()
STATION_ARM = (CONFIG / "station_arm_7dof.urdf").read_text()
TEST_ARM = TEST_ARM_URDF.read_text()
# real URDFs carry point masses (a force-torque sensor: mass, zero tensor) and, on links no arm uses, tensors no
# rigid body has (a 1e-6 kg antenna on a mobile base): the cover on link1 becomes a point mass, the mast's tensor
# indefinite
POINT_MASSES = (TEST_ARM
                .replace('ixx="0.006" ixy="-0.0005" ixz="0.0003" iyy="0.008" iyz="0.0004" izz="0.005"',
                         'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"', 1)
                .replace('ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.002"',
                         'ixx="-3.5e-8" ixy="0" ixz="0" iyy="3.5e-8" iyz="0" izz="9.1e-8"', 1))
assert POINT_MASSES.count('izz="0"') == TEST_ARM.count('izz="0"') + 1 and "-3.5e-8" in POINT_MASSES

# name: (URDF text, root, tip, base frame, tool offset in the tip frame)
CASES = {
    "nasa_4dof": (NASA, "base_link", "end_effector", "base_link", (0.0, 0.0, 0.0)),
    "space_arm_7dof": (SPACE_ARM, "base_link", "end_effector", "base_link", (0.0, 0.0, 0.15)),
    "station_arm_7dof": (STATION_ARM, "base_link", "end_effector", "base_link", (0.0, 0.0, 0.675)),
    "test_arm": (TEST_ARM, "base_link", "tool0", "base_link", (0.03, -0.02, 0.08)),
    # the chain starts at the URDF's root: the fixed world_to_base joint is folded into j1's placement
    "test_arm_from_world": (TEST_ARM, "world", "tool0", "world", (0.0, 0.0, 0.05)),
    # the wrench and goal in a frame above the chain's root
    "test_arm_base_frame_world": (TEST_ARM, "base_link", "tool0", "world", (0.0, 0.0, 0.05)),
    # ... and in a frame below it, fixed to it
    "test_arm_base_frame_below_root": (TEST_ARM, "world", "tool0", "base_link", (0.0, 0.0, 0.05)),
    # root below the URDF's root, tip with the rest of the arm hanging past it (j4 held at zero)
    "test_arm_inner": (TEST_ARM, "link1", "link3", "link1", (0.1, 0.0, 0.0)),
    # a point mass on a chain body, an unphysical tensor on a base link
    "test_arm_point_masses": (POINT_MASSES, "base_link", "tool0", "base_link", (0.03, -0.02, 0.08)),
}
