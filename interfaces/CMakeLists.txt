cmake_minimum_required(VERSION 3.8)
project(base_reaction_planner_interfaces)

if(CMAKE_COMPILER_IS_GNUCXX OR CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wall -Wextra -Wpedantic)
endif()

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(trajectory_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ExecutionResult.msg"
  "srv/PlanPointToPoint.srv"
  "srv/ExecuteLastPlan.srv"
  "action/PlanPointToPoint.action"
  DEPENDENCIES geometry_msgs trajectory_msgs action_msgs
)

ament_export_dependencies(rosidl_default_runtime)

ament_package()
