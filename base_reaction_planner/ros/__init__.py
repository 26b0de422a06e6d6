"""The ROS 2 adapter: the planner node, its message conversions and its parameter declarations."""
