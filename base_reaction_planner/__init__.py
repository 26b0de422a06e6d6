"""Base-reaction-minimising point-to-point planner for redundant space manipulators."""

import os

# The planner's matrices are small (a few hundred rows at most): multi-threaded BLAS only adds
# overhead, and on a loaded machine its spinning threads cost tens of times the work itself (a
# 344 x 344 Cholesky: 3 ms on one thread, 200 ms on two busy cores). One thread, unless the user
# says otherwise; effective when this package is imported before numpy (the node, the CLI).
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")
