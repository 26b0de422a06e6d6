# URDF: tiago_description/robots/tiago.urdf of example-robot-data 6.0.0 (test/helpers/corpus.py finds it)
# TIAGo arm, 7 joints torso_lift_link -> arm_tool_link (torso_lift_joint above the root; hand joints below the tip, held at 0)
base_reaction_planner:
  ros__parameters:
    robot:
      base_link: torso_lift_link
      tip_link: arm_tool_link
      tool_xyz: [0.0, 0.0, 0.0]
      gravity: [0.0, 0.0, 0.0]
      redundant_joints: [arm_3_joint, arm_5_joint, arm_6_joint, arm_7_joint]
    start_positions: [1.753, -0.17, 0.445, 1.503, -1.25, 0.606, -1.172]
    goal: [0.4458, -0.12, -0.623]
    duration: 2.0
    max_acceleration: 0.28
    task: position
