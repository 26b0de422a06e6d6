"""The command line ``base-reaction-plan``: plan, write CSV/JSON and the report's figures, print a table."""
