"""The arm: chain model (joints, bodies, limits), its builders (DH, URDF), kinematics and dynamics."""
