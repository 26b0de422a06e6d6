"""Timing along a fixed joint path: phase-plane coefficients, the convex timing programs, their solver."""
