"""Start the base-reaction planner node, by default with the NASA 4-DOF arm's parameters.

    ros2 launch base_reaction_planner planner.launch.py
    ros2 launch base_reaction_planner planner.launch.py \\
        params_file:=$(ros2 pkg prefix base_reaction_planner)/share/base_reaction_planner/config/space_arm_7dof.yaml \\
        urdf:=$(ros2 pkg prefix base_reaction_planner)/share/base_reaction_planner/config/space_arm_7dof.urdf

    ros2 launch base_reaction_planner planner.launch.py rviz:=true

Arguments: ``params_file`` (a ROS 2 params file keyed by the node name
``base_reaction_planner``), ``urdf`` (a URDF file whose text becomes the
``robot_description`` parameter; empty: the params file's robot model),
``rviz`` (true: also RViz with config/planner.rviz, the plan markers and the
base wrench, and, with a ``urdf``, robot_state_publisher for its robot model).

Remember the network rule when you launch it: export
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (and a ROS_DOMAIN_ID) first.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from launch import LaunchDescription


def _planner(context):
    parameters = [LaunchConfiguration('params_file').perform(context)]
    urdf = LaunchConfiguration('urdf').perform(context)
    description = None
    if urdf:
        with open(urdf, encoding='utf-8') as handle:
            description = handle.read()
        parameters.append({'robot_description': description})
    rviz = []
    if LaunchConfiguration('rviz').perform(context).lower() in ('true', '1', 'yes'):
        config = os.path.join(get_package_share_directory('base_reaction_planner'), 'config', 'planner.rviz')
        rviz.append(Node(package='rviz2', executable='rviz2', name='rviz2', arguments=['-d', config],
                         output='screen'))
        if description is not None:  # the robot model: /robot_description and the links' TF
            rviz.append(Node(package='robot_state_publisher', executable='robot_state_publisher',
                             parameters=[{'robot_description': description}], output='screen'))
    return rviz + [
        Node(
            package='base_reaction_planner',
            executable='planner_node',
            # The node name under which the params files key their parameters.
            name='base_reaction_planner',
            output='screen',
            parameters=parameters,
        ),
    ]


def generate_launch_description():
    config = os.path.join(get_package_share_directory('base_reaction_planner'), 'config')
    return LaunchDescription([
        DeclareLaunchArgument('params_file', default_value=os.path.join(config, 'nasa_4dof.yaml'),
                              description='ROS 2 params file of the planner node'),
        DeclareLaunchArgument('urdf', default_value='',
                              description='URDF file loaded into robot_description (empty: the params file\'s '
                                          'robot model)'),
        DeclareLaunchArgument('rviz', default_value='false',
                              description='true: also start RViz (config/planner.rviz) and, with a urdf, '
                                          'robot_state_publisher'),
        OpaqueFunction(function=_planner),
    ])
