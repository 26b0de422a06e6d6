<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>base_reaction_planner</name>
  <version>0.1.0</version>
  <description>
    Point-to-point trajectory planner for redundant manipulators mounted on
    spacecraft and space stations: it uses the arm's kinematic redundancy to
    keep the force and moment the arm exerts on its base (held fixed: the
    spacecraft structure) small, and predicts them. Offers the planner as a
    ROS 2 service (base_reaction_planner_interfaces/srv/PlanPointToPoint) and
    publishes the predicted base wrench; the planning core is ROS-free Python
    (numpy, scipy).
  </description>
  <maintainer email="maintainer@example.com">base_reaction_planner maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>base_reaction_planner_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- optional: the global method's compiled inner loop; without it the NumPy path runs -->
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <!-- the tests' independent oracles and generators -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- Pinocchio (its Python bindings): the reference rigid-body dynamics and URDF parser -->
  <test_depend>pinocchio</test_depend>
  <!-- third-party arms (UR10, Baxter, Talos, TIAGo, SO-100 URDFs) the planner is tested on: test/data/corpus -->
  <test_depend>example-robot-data</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
