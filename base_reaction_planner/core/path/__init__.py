"""The end-effector path's geometry: the straight line of §5, and the line with the tool's turn (pose task).
The speed laws that move along it are :mod:`..timing`."""
