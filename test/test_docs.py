"""The README documents what the code does: every parameter, method, cost case and make target."""

import re
from pathlib import Path

from base_reaction_planner.core import config, planner
from base_reaction_planner.core.cost import COST_CASES

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
PARAMETER_SECTION = README[README.index("## Parameters"):].split("\n## ", 1)[0]


def test_every_parameter_is_in_the_readme_table_with_its_default():
    rows = {m.group(1): m.group(2).strip()
            for m in re.finditer(r"^\| `([\w.]+)` \| ([^|]*) \|", PARAMETER_SECTION, re.M)}
    for spec in config.PARAMETERS:
        assert spec.name in rows, f"parameter {spec.name} is not in the README's parameter table"
        if isinstance(spec.default, (str, bool, int, float)) and not isinstance(spec.default, list):
            shown = rows[spec.name]
            expected = str(spec.default).lower() if isinstance(spec.default, bool) else (
                f"{spec.default:g}" if isinstance(spec.default, float) else str(spec.default))
            assert shown == expected, f"README says {spec.name} defaults to {shown}, the code {expected}"


def test_no_undeclared_parameter_is_documented():
    documented = set(re.findall(r"^\| `([\w.]+)` \|", PARAMETER_SECTION, re.M))
    assert documented
    assert documented <= {spec.name for spec in config.PARAMETERS}


def test_every_method_and_cost_case_is_described():
    for method in planner.METHODS:
        assert f"| `{method}`" in README, method
    assert f"`{planner.DEFAULT_METHOD}` (default)" in README
    for case in COST_CASES:
        assert f"`{case}`" in README


def test_readme_commands_exist():
    makefile = (ROOT / "Makefile").read_text()
    for target in re.findall(r"^make (\w+)", README, re.M):
        assert re.search(rf"^{target}:", makefile, re.M), f"make {target} is in the README but not the Makefile"
    assert "make test" in (ROOT / ".ci" / "run").read_text()
