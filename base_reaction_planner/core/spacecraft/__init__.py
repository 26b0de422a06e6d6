"""The spacecraft's view of a plan: the momentum its attitude control must absorb while the base is held
(:mod:`.momentum`), and what the base and the tool would do if the base floated free (:mod:`.free_floating`)."""
