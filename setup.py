"""ament_python setup for base_reaction_planner.

Works both with colcon on a normal ROS 2 Jazzy install and with
``pip install -e .`` into the project's venv (see the Makefile).
"""

import os
from glob import glob

from setuptools import find_packages, setup

package_name = 'base_reaction_planner'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        (os.path.join('share', package_name, 'config'), sorted(glob('config/*.yaml') + glob('config/*.urdf'))),
        (os.path.join('share', package_name, 'launch'), sorted(glob('launch/*.launch.py'))),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='base_reaction_planner maintainers',
    maintainer_email='maintainer@example.com',
    description=(
        'Point-to-point planner for redundant manipulators on spacecraft and '
        'stations that keeps the reaction force and moment on the (held) base small.'
    ),
    license='Apache-2.0',
    extras_require={'test': ['pytest', 'hypothesis', 'pin']},
    entry_points={
        'console_scripts': [
            'planner_node = base_reaction_planner.ros.node:main',
            'base-reaction-plan = base_reaction_planner.cli.main:main',
            'load_parameters = base_reaction_planner.ros.load_parameters:main',
        ],
    },
)
