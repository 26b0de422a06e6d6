# URDF: so_arm_description/urdf/so100.urdf of example-robot-data 6.0.0 (test/helpers/corpus.py finds it)
# SO-100, 5 joints base -> gripper (jaw joint past the tip, held at 0)
base_reaction_planner:
  ros__parameters:
    robot:
      base_link: base
      tip_link: gripper
      tool_xyz: [0.0, 0.0, 0.0]
      gravity: [0.0, 0.0, 0.0]
      redundant_joints: [wrist_flex, wrist_roll]
    start_positions: [0.366, 1.145, -1.189, 0.335, -1.407]
    goal: [-0.089, -0.166, 0.2207]
    duration: 2.0
    max_acceleration: 0.28
    task: position
