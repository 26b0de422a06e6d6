# The report's example (CMU-RI-TR-88-17, §8 and appendix): NASA's 4-DOF
# traction-drive arm, standard DH, eqs. (A.1)-(A.6).
#
# The report gives the kinematics but NO link lengths, masses or inertias.
# l1 = 0.5 m, l2 = l3 = 1.0 m, the two 10 kg links with COM at (-0.5, 0, 0)
# and inertia diag(0.01, 10/12, 10/12) kg m^2, and the start configuration
# are ASSUMPTIONS of this project (docs/reference-arm.md), not the
# report's data.
#
# Read by the node (--params-file) and by base-reaction-plan (--config).
# Every key is declared by the node; an unknown key is an error.
# The same arm as a URDF: config/nasa_4dof.urdf (robot_description below).
base_reaction_planner:
  ros__parameters:
    robot_description: ''                        # '': the DH table below, not a URDF
    robot:
      base_link: ''                              # URDF only: the chain's root and tip links
      tip_link: ''
      base_frame: ''                             # '': base_link for a DH table
      joint_names: [joint_1, joint_2, joint_3, joint_4]
      joint_types: [revolute, revolute, revolute, revolute]
      # DH rows i = 1..4 (a [m], alpha [rad], d [m], theta offset [rad]).
      dh_a: [0.0, 1.0, 0.0, 1.0]                 # l2 = 1.0 (joint 2), l3 = 1.0 (joint 4)
      dh_alpha: [-1.5707963267948966, 1.5707963267948966, 1.5707963267948966, 0.0]
      dh_d: [0.0, 0.0, 0.0, 0.0]
      dh_theta: [0.0, 0.0, 0.0, 0.0]
      base_xyz: [0.5, 0.0, 0.0]                  # A0: l1 = 0.5 m along x (link 1 is part of the base)
      base_rpy: [0.0, 0.0, 0.0]
      tool_xyz: [0.0, 0.0, 0.0]                  # E = origin of frame 4
      # Bodies 1 and 3 (the traction-drive joints) are massless.
      masses: [0.0, 10.0, 0.0, 10.0]             # [kg]
      centers_of_mass: [0.0, 0.0, 0.0,  -0.5, 0.0, 0.0,  0.0, 0.0, 0.0,  -0.5, 0.0, 0.0]   # own frame [m]
      # ixx, ixy, ixz, iyy, iyz, izz about the COM [kg m^2]; 10/12 = 0.8333333333333334
      inertias: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                 0.01, 0.0, 0.0, 0.8333333333333334, 0.0, 0.8333333333333334,
                 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                 0.01, 0.0, 0.0, 0.8333333333333334, 0.0, 0.8333333333333334]
      # The report sets no joint limits: left wide (+-1e9 means "none").
      position_lower: [-1.0e+9, -1.0e+9, -1.0e+9, -1.0e+9]
      position_upper: [1.0e+9, 1.0e+9, 1.0e+9, 1.0e+9]
      velocity_limits: [1.0e+9, 1.0e+9, 1.0e+9, 1.0e+9]
      gravity: [0.0, 0.0, 0.0]                   # microgravity
      redundant_joints: [joint_1]                # q_r = q1, eq. (40)
    # §8.1: r_i = FK(start_positions) = [1.5, 0.5, 0.5] m (to ~1e-8 m)
    start_positions: [0.0, 0.37183426, -1.10714872, 2.1639961]
    goal: [1.2, -0.5, 0.2]                       # r_f [m]
    duration: 2.0                                # T [s]
    max_acceleration: 2.0                        # |a|max [m/s^2]
    task: position                               # the tool point only (pose needs 6 joints or more)
    max_angular_acceleration: 1.0                # task pose: the tool's |omega_dot|max [rad/s^2]
    time_step: 0.1                               # optimisation step, §8.3 [s]
    cost: combined                               # force | moment | combined (eqs. 33-39)
    method: global                               # global | local | report | fixed | pinv
    sample_period: 0.01                          # output grid [s]
    cycloid_root: upper                          # upper: the report's c = 0.79; lower: c = -0.24
    shape_degree: 1                              # f = [1, t], eq. (42)
    ik_tolerance: 1.0e-10                        # [m]
    max_condition: 1.0e+8
    near_singular_condition: 100.0               # cond(J_n) beyond which an unresolved plan is singular_path
    local_brake_time: 0.5                        # [s]
    step_solver: newton                          # newton | hooke_jeeves (local method)
    report_step_solver: hooke_jeeves             # hooke_jeeves (as the report) | newton
    hooke_jeeves:
      initial_step: 0.1
      tolerance: 1.0e-7
      max_evaluations: 2000
    global_intervals: 8                          # first spline refinement level
    global_max_intervals: 128
    global_tolerance: 1.0e-4                     # relative change of J that ends refinement
    global_zero_end_acceleration: false          # true: reaction also zero at both ends (converges slowly)
    timing: cycloid                              # cycloid | optimal | min_peak | time_optimal (docs/timing.md)
    timing_zero_end_acceleration: false          # optimised laws: path acceleration also zero at both ends
    max_base_force: 0.0                          # limit on |F0| every plan keeps [N]; 0: none
    max_base_moment: 0.0                         # limit on |N0| every plan keeps [N m]; 0: none
    max_base_angular_momentum: 0.0               # limit on the arm's |L| about the base origin [N m s]; 0: none
    base:                                        # the spacecraft body, for the free-floating prediction
      mass: 0.0                                  # [kg]; 0: not given (a held base, no prediction)
      center_of_mass: [0.0, 0.0, 0.0]            # [m], base frame
      inertia: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]    # ixx ixy ixz iyy iyz izz about its COM [kg m^2]
    wrench_publish_mode: realtime                # realtime | burst
    trajectory_efforts: true                     # false for a JointTrajectoryController without effort interface
    controller:                                  # executing plans (docs/interface.md#executing-a-plan)
      name: ''                                   # the JointTrajectoryController; '': execution off
      interface: action                          # action (FollowJointTrajectory) | topic (<name>/joint_trajectory)
      start_tolerance: 0.01                      # plan start vs latest joint_states, every joint [rad or m]
      connect_timeout: 2.0                       # wait for the controller's topic / action server [s]
      result_timeout: 5.0                        # action: wait past the trajectory's end for its result [s]
      goal_time_tolerance: 0.0                   # action: 0 = the controller's own [s]
      goal_position_tolerance: 0.0               # action: 0 = the controller's own [rad or m]
      goal_velocity_tolerance: 0.0               # action: 0 = the controller's own [rad/s or m/s]
    markers:                                     # ~/plan_markers for RViz
      force_scale: 0.02                          # base-force arrow length per newton [m/N]
      moment_scale: 0.02                         # base-moment arrow length per newton metre [m/(N m)]
      arrow_count: 20                            # arrows along the tool path
