"""The global method: the integral cost over a rest-to-rest spline of the redundant joints, within the limits."""
