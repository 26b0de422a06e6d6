"""The planner's parameters: one declarative table, the ROS 2 params-file reader, and what they build.

ROS-free, shared by the node and the command line, so both read the same
params file the same way: :mod:`.schema` (names, kinds, defaults taken
from the core's settings, descriptions, bounds), :mod:`.params_file`
(reading and checking values), :mod:`.cli_values` (values as the ROS 2
command-line tools deliver them, back in their kind), :mod:`.robot_model` (the arm: URDF or DH
table) and :mod:`.configuration` (a checked parameter set with its arm,
which builds planning problems).
"""

from base_reaction_planner.parameters.cli_values import is_null, retype
from base_reaction_planner.parameters.configuration import Configuration, build_settings
from base_reaction_planner.parameters.params_file import check_value, read_params_file
from base_reaction_planner.parameters.robot_model import DH_BASE_FRAME, build_chain, model_summary
from base_reaction_planner.parameters.schema import (
                                                     DH_TABLE_PARAMETERS,
                                                     MODEL_PARAMETERS,
                                                     NODE_NAME,
                                                     PARAMETERS,
                                                     PUBLISH_MODES,
                                                     SPECS,
                                                     URDF_PARAMETERS,
                                                     ConfigError,
                                                     ParameterSpec,
                                                     defaults,
)

__all__ = ["is_null", "retype", "Configuration", "build_settings", "check_value", "read_params_file", "DH_BASE_FRAME", "build_chain",
           "model_summary", "DH_TABLE_PARAMETERS", "MODEL_PARAMETERS", "NODE_NAME", "PARAMETERS", "PUBLISH_MODES",
           "SPECS", "URDF_PARAMETERS", "ConfigError", "ParameterSpec", "defaults"]
