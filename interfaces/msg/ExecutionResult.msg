# What became of a planned trajectory handed to the arm's controller (the
# planner's `controller.*` parameters): published on the node's
# `~/execution_result` topic after every execution attempt, returned by the
# `execute_last_plan` service and in the `plan_point_to_point` action's result.

# Codes. Positive: the trajectory went to the controller; negative: it did not,
# or the controller did not complete it; 0: no execution was asked for.
int32 NOT_REQUESTED=0
# Action interface: the controller reported success (controller_error_code 0).
int32 SUCCEEDED=1
# Topic interface: published once on <controller>/joint_trajectory. No result
# comes back on that interface: watch joint_states.
int32 SENT=2
# Action interface: the goal was accepted and was still running when the call
# returned (it outlived `controller.result_timeout`); its result follows on
# `~/execution_result`.
int32 ACCEPTED=3
# Not sent: the plan is not executable (the `report` method's velocity jumps;
# `message` says why).
int32 NOT_EXECUTABLE=-1
# Not sent: the plan's start differs from the latest joint_states by more than
# `controller.start_tolerance`, or no joint_states message names the arm's joints.
int32 START_MISMATCH=-2
# Not sent: `controller.name` is empty, or no controller answered on its
# topic or action within `controller.connect_timeout`.
int32 NO_CONTROLLER=-3
# Action interface: the controller rejected the goal.
int32 REJECTED=-4
# Action interface: the controller aborted the goal or reported an error
# (controller_error_code, controller_error_string), or no result came.
int32 FAILED=-5
# Action interface: the goal was cancelled (the planner node shutting down).
int32 CANCELLED=-6
# execute_last_plan: the node has planned nothing successfully yet.
int32 NO_PLAN=-7

# One of the constants above.
int32 code
# What happened, in words (includes the controller's error string).
string message
# The controller as resolved, e.g. /canadarm_joint_trajectory_controller; empty if none.
string controller
# "action" (control_msgs/action/FollowJointTrajectory) or "topic"
# (trajectory_msgs/JointTrajectory on <controller>/joint_trajectory); empty if nothing was sent.
string interface
# The FollowJointTrajectory result's error_code (0 SUCCESSFUL, -1 INVALID_GOAL,
# -2 INVALID_JOINTS, -3 OLD_HEADER_TIMESTAMP, -4 PATH_TOLERANCE_VIOLATED,
# -5 GOAL_TOLERANCE_VIOLATED) when the action answered; 0 otherwise.
int32 controller_error_code
# The FollowJointTrajectory result's error_string, if any.
string controller_error_string
