"""Running the command line in-process and reading what it prints."""

from __future__ import annotations

from base_reaction_planner.cli import main as cli


def run_cli(capsys, *args):
    code = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(err: str):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("base-reaction-plan: error: ")
    assert "Traceback" not in err
    return lines[0]


def table_rows(out: str) -> list[list[str]]:
    """The data rows of the summary table (split on runs of two or more spaces)."""
    import re

    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("method"))
    rows = []
    for line in lines[start + 2:]:
        if not line.strip():
            break
        rows.append(re.split(r"\s{2,}", line.strip()))
    return rows
