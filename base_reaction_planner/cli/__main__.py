"""``python -m base_reaction_planner.cli``: the same as ``base-reaction-plan``."""

import sys

from base_reaction_planner.cli.main import main

sys.exit(main())
