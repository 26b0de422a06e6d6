# URDF: baxter_description/urdf/baxter.urdf of example-robot-data 6.0.0 (test/helpers/corpus.py finds it)
# Baxter left arm, 7 joints torso -> left_gripper; s0, s1, e1 position the tool
base_reaction_planner:
  ros__parameters:
    robot:
      base_link: torso
      tip_link: left_gripper
      tool_xyz: [0.0, 0.0, 0.0]
      gravity: [0.0, 0.0, 0.0]
      redundant_joints: [left_e0, left_w0, left_w1, left_w2]
    start_positions: [-0.335, -1.22, -0.182, 1.758, -0.989, -0.723, -0.35]
    goal: [0.7836, 0.8424, 0.4511]
    duration: 2.0
    max_acceleration: 0.28
    task: position
