# station_arm_7dof: the 7-joint station arm of config/station_arm_7dof.urdf
# (SSRMS / Canadarm2 size, this project's design: 1800 kg, about 18 m from the
# shoulder to the grapple point stretched out, 0.07 rad/s joints).
#
# The robot model is the URDF, passed as robot_description:
#   make run PARAMS=config/station_arm_7dof.yaml URDF=config/station_arm_7dof.urdf
#   ros2 launch base_reaction_planner planner.launch.py \
#     params_file:=.../station_arm_7dof.yaml urdf:=.../station_arm_7dof.urdf
#   base-reaction-plan --config config/station_arm_7dof.yaml --urdf config/station_arm_7dof.urdf
# With a robot_description the DH-table parameters (robot.joint_names,
# robot.dh_*, robot.masses, ...) are not used: the joints, bodies and limits
# come from the URDF, acceleration limits from joint_limits below.
base_reaction_planner:
  ros__parameters:
    robot:
      base_link: base_link                       # the chain's root link (MoveIt's kinematics.yaml key)
      tip_link: end_effector                     # the chain's tip link
      base_frame: ''                             # '': the root link, base_link
      tool_xyz: [0.0, 0.0, 0.675]                # the grapple point, 0.675 m past the end effector's frame [m]
      gravity: [0.0, 0.0, 0.0]                   # microgravity
      # Position task, 4 redundant joints, as on config/space_arm_7dof.yaml:
      # shoulder roll, shoulder pitch and elbow position the tool.
      redundant_joints: [shoulder_yaw_joint, wrist_pitch_joint, wrist_yaw_joint, wrist_roll_joint]
    # The space arm's start configuration (elbow bent 86 deg), at station size:
    # FK = [10.595, 2.637, 3.203] m.
    start_positions: [0.3, 0.1, 0.5, 1.5, 0.9, 0.2, 0.0]
    # 1.5 m from the start, along the direction of the space arm's default
    # motion [m].
    goal: [10.6636, 1.4543, 2.2827]
    duration: 30.0                               # T [s]: 3001 output samples at sample_period 0.01 s
    # The least |a|max that covers 1.5 m in 30 s with the cycloid is 0.0095
    # m/s^2; 0.012 is 26 % above it (cycloid c = 0.78, peak tool speed
    # 0.072 m/s).
    max_acceleration: 0.012
    max_angular_acceleration: 0.01               # task pose: the tool's |angular acceleration|max [rad/s^2]
    cost: combined
    method: global
    # Acceleration limits (not in URDF), in MoveIt's joint_limits.yaml layout:
    # this project's assumptions for joints of 1000 to 5000 N m driving booms
    # of hundreds of kilograms. Position, speed and effort limits are the
    # URDF's <limit>.
    joint_limits:
      shoulder_roll_joint:
        has_acceleration_limits: true
        max_acceleration: 0.02
      shoulder_yaw_joint:
        has_acceleration_limits: true
        max_acceleration: 0.02
      shoulder_pitch_joint:
        has_acceleration_limits: true
        max_acceleration: 0.02
      elbow_pitch_joint:
        has_acceleration_limits: true
        max_acceleration: 0.02
      wrist_pitch_joint:
        has_acceleration_limits: true
        max_acceleration: 0.03
      wrist_yaw_joint:
        has_acceleration_limits: true
        max_acceleration: 0.03
      wrist_roll_joint:
        has_acceleration_limits: true
        max_acceleration: 0.04
