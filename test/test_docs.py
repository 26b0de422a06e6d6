"""The README documents what the code does: every parameter, method, cost case and make target."""

import importlib.util
import re

from base_reaction_planner import parameters
from base_reaction_planner.core import planner
from base_reaction_planner.core.cost import COST_CASES
from helpers.paths import ROOT

README = (ROOT / "README.md").read_text()
PARAMETER_SECTION = README[README.index("## Parameters"):].split("\n## ", 1)[0]


def test_every_parameter_is_in_the_readme_table_with_its_default():
    rows = {m.group(1): m.group(2).strip()
            for m in re.finditer(r"^\| `([\w.]+)` \| ([^|]*) \|", PARAMETER_SECTION, re.M)}
    for spec in parameters.PARAMETERS:
        assert spec.name in rows, f"parameter {spec.name} is not in the README's parameter table"
        if isinstance(spec.default, (str, bool, int, float)) and not isinstance(spec.default, list):
            shown = rows[spec.name]
            expected = str(spec.default).lower() if isinstance(spec.default, bool) else (
                f"{spec.default:g}" if isinstance(spec.default, float) else str(spec.default))
            assert shown == expected, f"README says {spec.name} defaults to {shown}, the code {expected}"


def test_no_undeclared_parameter_is_documented():
    documented = set(re.findall(r"^\| `([\w.]+)` \|", PARAMETER_SECTION, re.M))
    assert documented
    assert documented <= {spec.name for spec in parameters.PARAMETERS}


def test_every_method_and_cost_case_is_described():
    for method in planner.METHODS:
        assert f"| `{method}`" in README, method
    assert f"`{planner.DEFAULT_METHOD}` (default)" in README
    for case in COST_CASES:
        assert f"`{case}`" in README


def _tool(name: str):
    """A script of tools/ as a module (tools/ is not a package)."""
    spec = importlib.util.spec_from_file_location(f"tools_{name}", ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_parameter_page_is_generated_from_the_parameter_table():
    """docs/parameters.md is tools/parameters_doc.py's output: it cannot drift from the table."""
    committed = (ROOT / "docs" / "parameters.md").read_text()
    assert committed == _tool("parameters_doc").render(), "docs/parameters.md is stale: run tools/parameters_doc.py"


def test_the_parameter_page_lists_every_parameter_with_its_default_and_every_joint_limit_field():
    from base_reaction_planner.core.model import joint_limits

    page, limits = (ROOT / "docs" / "parameters.md").read_text().split("## Joint limits")
    rows = {m.group(1): m.group(2) for m in re.finditer(r"^\| `([\w.]+)` \| [^|]* \| ([^|]*) \|", page, re.M)}
    for spec in parameters.PARAMETERS:
        assert spec.name in rows, spec.name
        if isinstance(spec.default, bool):
            assert rows[spec.name].strip() == str(spec.default).lower(), spec.name
        elif isinstance(spec.default, (int, float)):
            assert float(rows[spec.name]) == spec.default, spec.name
    fields = set(re.findall(r"^\| `(\w+)` \| (?:bool|float) \|", limits, re.M))
    assert fields == set(joint_limits.FIELDS)


def test_readme_commands_exist():
    makefile = (ROOT / "Makefile").read_text()
    for target in re.findall(r"^make (\w+)", README, re.M):
        assert re.search(rf"^{target}:", makefile, re.M), f"make {target} is in the README but not the Makefile"
    assert "make test" in (ROOT / ".ci" / "run").read_text()


# --- what the repository cites is in the repository ------------------------------------------

SCANNED_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".srv", ".txt", ".cfg", ".xml", ".toml"}
SKIPPED_DIRS = {".venv", "build", "install", "log", "out", ".git", "__pycache__", ".pytest_cache", ".ruff_cache",
                ".hypothesis", "mutants"}
CITED_PATH = re.compile(
    r"(?<![\w/.-])((?:docs|config|test|benchmarks|tools|launch|interfaces|base_reaction_planner|core|resource)"
    r"/[\w./-]*\w)")


def _repository_texts():
    for path in sorted(ROOT.rglob("*")):
        if path.is_file() and (path.suffix in SCANNED_SUFFIXES or path.name in ("Makefile", "run")) \
                and not SKIPPED_DIRS & set(path.relative_to(ROOT).parts):
            yield path, path.read_text(errors="replace")


def test_every_cited_repository_path_exists():
    """Docs, code comments and docstrings, configs and figure footnotes cite files that a clone has."""
    missing = []
    for path, text in _repository_texts():
        for match in CITED_PATH.finditer(text):
            cited = match.group(1).rstrip(".")
            if "*" in text[match.end():match.end() + 2]:  # a glob pattern, not a path
                continue
            if not ((ROOT / cited).exists() or (ROOT / "base_reaction_planner" / cited).exists()):
                missing.append(f"{path.relative_to(ROOT)} cites {cited}")
    assert not missing, missing


def test_nothing_cites_the_design_folder_outside_the_repository():
    banned = re.compile(r"shared/(?:design|seed)|errata\.md")
    offenders = [str(path.relative_to(ROOT)) for path, text in _repository_texts()
                 if path.name != "test_docs.py" and banned.search(text)]
    assert not offenders, offenders


def test_the_figure_footnote_cites_the_reference_arm_doc():
    from base_reaction_planner.cli.figures import DEFAULT_FOOTNOTE

    cited = CITED_PATH.findall(DEFAULT_FOOTNOTE)
    assert cited == ["docs/reference-arm.md"], cited
    assert (ROOT / cited[0]).is_file()
