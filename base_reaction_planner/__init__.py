"""Base-reaction-minimising point-to-point planner for redundant space manipulators."""
