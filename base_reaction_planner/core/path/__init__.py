"""The end-effector path: the straight line of §5 and the timing laws that move along it."""
