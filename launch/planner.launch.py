"""Start the base-reaction planner node with the NASA 4-DOF arm's parameters.

    ros2 launch base_reaction_planner planner.launch.py

Remember the network rule when you launch it: export
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (and a ROS_DOMAIN_ID) first.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch_ros.actions import Node


def generate_launch_description():
    params = os.path.join(
        get_package_share_directory('base_reaction_planner'), 'config', 'nasa_4dof.yaml')
    return LaunchDescription([
        Node(
            package='base_reaction_planner',
            executable='planner_node',
            # The node name under which config/nasa_4dof.yaml keys its parameters.
            name='base_reaction_planner',
            output='screen',
            parameters=[params],
        ),
    ])
