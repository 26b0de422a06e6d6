"""The planning methods: the integral-cost optimum, the report's per-step schemes and the baselines."""
