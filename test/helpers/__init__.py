"""Shared test helpers (not tests): arms, oracles, fixtures, the ROS test rig. Imported as ``helpers.*``
(``test/`` is on pytest's ``pythonpath``)."""
