# URDF: talos_data/robots/talos_left_arm.urdf of example-robot-data 6.0.0 (test/helpers/corpus.py finds it)
# Talos left arm, 6 joints arm_left_1_link -> arm_left_7_link (gripper_left_joint past the tip, held at 0)
base_reaction_planner:
  ros__parameters:
    robot:
      base_link: arm_left_1_link
      tip_link: arm_left_7_link
      tool_xyz: [0.0, 0.0, 0.0]
      gravity: [0.0, 0.0, 0.0]
      redundant_joints: [arm_left_5_joint, arm_left_6_joint, arm_left_7_joint]
    start_positions: [1.602, 1.021, -1.679, -0.284, 0.687, -0.383]
    goal: [0.1782, 0.3656, 0.1524]
    duration: 2.0
    max_acceleration: 0.28
    task: position
