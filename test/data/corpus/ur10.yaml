# URDF: ur_description/urdf/ur10_robot.urdf of example-robot-data 6.0.0 (test/helpers/corpus.py finds it)
# UR10, 6 joints base_link -> tool0; shoulder pan/lift + elbow position the tool
base_reaction_planner:
  ros__parameters:
    robot:
      base_link: base_link
      tip_link: tool0
      tool_xyz: [0.0, 0.0, 0.0]
      gravity: [0.0, 0.0, 0.0]
      redundant_joints: [wrist_1_joint, wrist_2_joint, wrist_3_joint]
    start_positions: [1.64, 1.191, -1.875, 1.347, -1.758, 0.866]
    goal: [-0.2968, 0.432, -0.1639]
    duration: 2.0
    max_acceleration: 0.28
    task: position
