"""The planning methods (registered in :mod:`.registry`): the integral-cost optimum, the report's per-step
schemes and the baselines."""
