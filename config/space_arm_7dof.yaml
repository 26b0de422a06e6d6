# space_arm_7dof: the 7-joint station arm of config/space_arm_7dof.urdf
# (SSRMS / Canadarm2 layout, this project's design: 102 kg, about 4 m reach).
#
# The robot model is the URDF, passed as robot_description:
#   make run PARAMS=config/space_arm_7dof.yaml URDF=config/space_arm_7dof.urdf
#   ros2 launch base_reaction_planner planner.launch.py \
#     params_file:=.../space_arm_7dof.yaml urdf:=.../space_arm_7dof.urdf
#   base-reaction-plan --config config/space_arm_7dof.yaml --urdf config/space_arm_7dof.urdf
# With a robot_description the DH-table parameters (robot.joint_names,
# robot.dh_*, robot.masses, ...) are not used: the joints, bodies and limits
# come from the URDF, acceleration limits from joint_limits below.
base_reaction_planner:
  ros__parameters:
    robot:
      base_link: base_link                       # the chain's root link (MoveIt's kinematics.yaml key)
      tip_link: end_effector                     # the chain's tip link
      base_frame: ''                             # '': the root link, base_link
      tool_xyz: [0.0, 0.0, 0.15]                 # the grapple point, 0.15 m past the end effector's frame [m]
      gravity: [0.0, 0.0, 0.0]                   # microgravity
      # Position task, 4 redundant joints. The other three (shoulder roll,
      # shoulder pitch, elbow) position the tool like an elbow arm:
      # cond(J_n) stays below 2.9 along the default motion. A pose task
      # (task: pose) keeps the first one, the shoulder yaw, as the station
      # arms do; the other six set the tool's pose (cond(J_n) about 7).
      redundant_joints: [shoulder_yaw_joint, wrist_pitch_joint, wrist_yaw_joint, wrist_roll_joint]
    # Elbow bent 86 deg, shoulder pitched forward, wrist pitched back: far from
    # the singularities (straight elbow, tool on the shoulder roll axis).
    # FK = [2.354, 0.586, 0.712] m.
    start_positions: [0.3, 0.1, 0.5, 1.5, 0.9, 0.2, 0.0]
    goal: [2.4, -0.2, 0.1]                       # 0.997 m from the start [m]
    duration: 2.0                                # T [s]
    # The least |a|max that covers 0.997 m in 2 s with the cycloid is 1.42
    # m/s^2; 1.8 is 27 % above it (the report's example: 2.0 against 1.55),
    # cycloid c = 0.78.
    max_acceleration: 1.8
    # Task pose: the tool's |angular acceleration|max. A 0.5 rad turn in place
    # at 2 rad/s^2 takes the wrist pitch past its 2 rad/s^2 limit; 1.0 does not.
    max_angular_acceleration: 1.0
    cost: combined
    method: global
    # Acceleration limits (not in URDF), in MoveIt's joint_limits.yaml layout.
    # Position, speed and effort limits are the URDF's <limit>; a
    # has_*_limits / max_* pair here would override them. The default motion
    # needs at most 0.65 rad/s^2 with `fixed` or `pinv`.
    joint_limits:
      shoulder_roll_joint:
        has_acceleration_limits: true
        max_acceleration: 1.5
      shoulder_yaw_joint:
        has_acceleration_limits: true
        max_acceleration: 1.5
      shoulder_pitch_joint:
        has_acceleration_limits: true
        max_acceleration: 1.5
      elbow_pitch_joint:
        has_acceleration_limits: true
        max_acceleration: 1.5
      wrist_pitch_joint:
        has_acceleration_limits: true
        max_acceleration: 2.0
      wrist_yaw_joint:
        has_acceleration_limits: true
        max_acceleration: 2.0
      wrist_roll_joint:
        has_acceleration_limits: true
        max_acceleration: 3.0
