"""The network rule for every test process: DDS discovery on loopback only, a ROS domain of the run's own.

``set_ros_environment`` runs from conftest.py before any test module (and so
before any ``import rclpy``); child processes started by tests inherit it.
"""

import os
import sys

# Valid ROS 2 domain ids on Linux are 0..101 (0 is everyone's default: avoid).
MIN_DOMAIN, MAX_DOMAIN = 1, 101


def pick_domain_id(pid: int | None = None) -> int:
    """A per-run domain id in 1..101 derived from the process id."""
    pid = os.getpid() if pid is None else pid
    return MIN_DOMAIN + pid % (MAX_DOMAIN - MIN_DOMAIN + 1)


def set_ros_environment() -> None:
    if 'rclpy' in sys.modules:  # too late for the process-wide rmw settings
        raise RuntimeError('rclpy was imported before test/conftest.py set the ROS env')
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.pop('ROS_STATIC_PEERS', None)
    os.environ.pop('ROS_LOCALHOST_ONLY', None)  # deprecated; would only warn
    os.environ['ROS_DOMAIN_ID'] = str(pick_domain_id())
    # One BLAS thread, as the package itself sets (before numpy is imported by any test module)
    for variable in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS'):
        os.environ.setdefault(variable, '1')
    # ament_index (get_package_share_directory) needs the venv, an ament
    # prefix, on AMENT_PREFIX_PATH; the Makefile sets it, a bare pytest may not.
    if not os.environ.get('AMENT_PREFIX_PATH'):
        os.environ['AMENT_PREFIX_PATH'] = sys.prefix
