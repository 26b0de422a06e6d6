"""The ROS-free planning core: numpy and scipy only."""
