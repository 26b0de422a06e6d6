"""The docs say what the code does: the README's example runs as printed, its service answer and figure caption
are what the core plans, every method and parameter is documented, links resolve, cited paths exist, and the
error order is written once and matches the service definition."""

import contextlib
import importlib.util
import io
import re
from pathlib import Path

import pytest

from base_reaction_planner import core, parameters
from base_reaction_planner.core.cost import COST_CASES
from helpers.paths import CONFIG, ROOT

README = (ROOT / "README.md").read_text()
DOCS = ROOT / "docs"
MARKDOWN = sorted([ROOT / "README.md", ROOT / "CONTRIBUTING.md", ROOT / "CHANGELOG.md", *DOCS.glob("*.md")])
SRV = (ROOT / "interfaces" / "srv" / "PlanPointToPoint.srv").read_text()
FAILURE_CODES = ("INVALID_REQUEST", "INVALID_START_STATE", "GOAL_UNREACHABLE", "INFEASIBLE_TIMING", "SINGULAR_PATH",
                 "UNRESOLVED_MOTION", "JOINT_LIMITS")


def _section(text: str, title: str) -> str:
    """The body of the ``## title`` section of a Markdown text."""
    return text.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]


def _blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", text, re.M | re.S)


def _tool(name: str):
    """A script of tools/ as a module (tools/ is not a package)."""
    spec = importlib.util.spec_from_file_location(f"tools_{name}", ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# --- the README's first page -------------------------------------------------------------------

def test_the_readme_python_example_runs_and_prints_what_the_readme_says():
    section = _section(README, "From Python")
    (code,), (printed,) = _blocks(section, "python"), _blocks(section, "text")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    assert out.getvalue() == printed


def test_the_readme_python_example_uses_only_names_the_core_exports():
    (code,) = _blocks(_section(README, "From Python"), "python")
    imports = re.findall(r"^from ([\w.]+) import (.+)$", code, re.M)
    assert imports and not re.search(r"^import ", code, re.M)
    for module, names in imports:
        assert module == "base_reaction_planner.core", module
        assert {n.strip() for n in names.split(",")} <= set(core.__all__), names
    assert len(code.strip().splitlines()) <= 8


def test_the_readme_service_answer_is_what_the_core_plans_for_that_request():
    """The quoted answer's figures are the plan (and baseline) of the request shown, with the node's params file."""
    section = _section(README, "One service call")
    (command,) = _blocks(section, "sh")
    (answer,) = _blocks(section, "yaml")
    request = command[command.index('"{') + 1:command.rindex('}"') + 1]
    start = [float(v) for v in re.search(r"start_positions: \[([^\]]*)\]", request).group(1).split(",")]
    goal = [float(re.search(rf"\b{axis}: ([-\d.]+)", request).group(1)) for axis in "xyz"]
    field = {k: re.search(rf"\b{k}: ([\w.]+)", request).group(1)
             for k in ("duration", "max_acceleration", "cost", "method")}
    configuration = parameters.Configuration.from_file(CONFIG / "nasa_4dof.yaml")
    problem = configuration.problem(start, goal, duration=float(field["duration"]),
                                    max_acceleration=float(field["max_acceleration"]))
    result = core.plan_with_baseline(problem, field["method"], field["cost"])
    quoted = {k: float(v) for k, v in re.findall(r"^(\w+): ([-\d.e]+)", answer, re.M)}
    expected = {"peak_force": result.plan.summary.peak_force, "cost_integral": result.plan.summary.cost_integral,
                "baseline_peak_force": result.baseline.summary.peak_force,
                "baseline_cost_integral": result.baseline.summary.cost_integral}
    for name, value in expected.items():
        assert f"{quoted[name]:.6g}" == f"{value:.6g}", (name, quoted[name], value)
    assert f"{len(result.plan.time)} points over {result.plan.time[-1]:g} s" in answer


def test_the_figure_caption_is_what_the_figure_s_plans_give():
    """The caption's numbers: fixed's and global's ∫|F0|² dt and peaks on the space arm (force case)."""
    figure = _tool("readme_figure")
    config = parameters.Configuration.from_file(figure.PARAMS, overrides={"robot_description": figure.URDF.read_text()})
    fixed, best = (core.plan(config.problem(), method, "force").summary for method in ("fixed", "global"))
    caption = README[README.index("![|F0|"):].split("\n## ", 1)[0]
    assert f"({best.cost_integral:.0f} against {fixed.cost_integral:.0f} N² s)" in caption
    assert f"lowers the peak from {fixed.peak_force:.0f} to {best.peak_force:.0f} N" in caption
    assert (ROOT / figure.OUT.relative_to(ROOT)).is_file() and str(figure.OUT.relative_to(ROOT)) in caption


def test_every_method_has_its_line_in_the_readme():
    lines = re.findall(r"^- `(\w+)`( \(default\))?:", _section(README, "Methods"), re.M)
    assert [name for name, _ in lines] == list(core.METHODS)
    assert [name for name, default in lines if default] == [core.DEFAULT_METHOD]


def test_every_method_cost_case_and_speed_law_is_described():
    methods = (DOCS / "methods.md").read_text()
    for method in core.METHODS:
        assert re.search(rf"^\| `{method}`( \(default\))? \|", methods, re.M), method
    for case in COST_CASES:
        assert re.search(rf"^\| `{case}` \|", methods, re.M), case
    timing = (DOCS / "timing.md").read_text()
    for law in core.TIMING_LAWS:
        assert re.search(rf"^\| `{law}`( \(default\))? \|", timing, re.M), law


def test_make_commands_in_the_docs_exist():
    makefile = (ROOT / "Makefile").read_text()
    for path in MARKDOWN:
        for target in re.findall(r"(?:^|`)make (\w+)", path.read_text(), re.M):
            assert re.search(rf"^{target}:", makefile, re.M), f"{path.name}: make {target} is not in the Makefile"
    assert "make test" in (ROOT / ".ci" / "run").read_text()


# --- generated pages ---------------------------------------------------------------------------

def test_the_parameter_page_is_generated_from_the_parameter_table():
    """docs/parameters.md is tools/parameters_doc.py's output: it cannot drift from the table."""
    committed = (DOCS / "parameters.md").read_text()
    assert committed == _tool("parameters_doc").render(), "docs/parameters.md is stale: run tools/parameters_doc.py"


def test_the_parameter_page_lists_every_parameter_with_its_default_and_every_joint_limit_field():
    from base_reaction_planner.core.model import joint_limits

    page, limits = (DOCS / "parameters.md").read_text().split("## Joint limits")
    rows = {m.group(1): m.group(2) for m in re.finditer(r"^\| `([\w.]+)` \| [^|]* \| ([^|]*) \|", page, re.M)}
    for spec in parameters.PARAMETERS:
        assert spec.name in rows, spec.name
        if isinstance(spec.default, bool):
            assert rows[spec.name].strip() == str(spec.default).lower(), spec.name
        elif isinstance(spec.default, (int, float)):
            assert float(rows[spec.name]) == spec.default, spec.name
    fields = set(re.findall(r"^\| `(\w+)` \| (?:bool|float) \|", limits, re.M))
    assert fields == set(joint_limits.FIELDS)


# --- the error codes: written once, as the service defines them --------------------------------

def _srv_constants() -> dict[str, int]:
    return {name: int(value) for name, value in re.findall(r"^int32 (\w+)=(-?\d+)$", SRV, re.M)}


def test_the_interface_page_lists_every_error_code_with_its_value():
    page = (DOCS / "interface.md").read_text()
    table = dict(re.findall(r"^\| `([A-Z_]+)` \| (-?\d+) \|", page, re.M))
    assert {k: int(v) for k, v in table.items()} == _srv_constants()


def test_the_error_order_is_the_service_definition_s():
    precedence = SRV[SRV.index("# Precedence"):].split("\n\n", 1)[0]
    srv_order = list(dict.fromkeys(c for c in re.findall(r"[A-Z_]{6,}", precedence) if c in FAILURE_CODES))
    page = (DOCS / "interface.md").read_text()
    listed = re.findall(r"^(\d)\. `([A-Z_]+)`$", _section(page, "Error codes and their order"), re.M)
    assert [int(n) for n, _ in listed] == list(range(1, len(FAILURE_CODES) + 1))
    assert [code for _, code in listed] == srv_order == list(FAILURE_CODES)


def test_the_error_order_is_written_out_once():
    """Only docs/interface.md lists all seven failure codes in order; every other page links to it."""
    for path in MARKDOWN:
        if path.name == "interface.md":
            continue
        text = path.read_text()
        for start in (m.start() for m in re.finditer("INVALID_REQUEST", text)):
            window = text[start:start + 1000]
            positions = [window.find(code) for code in FAILURE_CODES]
            assert not (min(positions) >= 0 and positions == sorted(positions)), \
                f"{path.name} writes out the error order: link to docs/interface.md instead"


# --- links, cited paths, what the docs must not say --------------------------------------------

def _slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    return {_slug(h) for h in re.findall(r"^#+ (.+)$", re.sub(r"^```.*?^```", "", path.read_text(), flags=re.M | re.S),
                                         re.M)}


LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


@pytest.mark.parametrize("path", MARKDOWN, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_and_anchor_resolves(path):
    broken = []
    for target in LINK.findall(path.read_text()):
        if re.match(r"[a-z]+:", target):
            continue
        file, _, anchor = target.partition("#")
        linked = (path.parent / file).resolve() if file else path
        if not linked.exists():
            broken.append(target)
        elif anchor and (linked.suffix != ".md" or anchor not in _anchors(linked)):
            broken.append(target)
    assert not broken, broken


def test_the_readme_links_every_page_of_the_docs():
    linked = {(ROOT / target.partition("#")[0]).resolve() for target in LINK.findall(README)}
    pages = {*DOCS.glob("*.md"), ROOT / "CONTRIBUTING.md", ROOT / "CHANGELOG.md"}
    assert {p.resolve() for p in pages} <= linked, sorted(str(p) for p in pages if p.resolve() not in linked)


def test_the_docs_tell_no_project_history():
    """History belongs in CHANGELOG.md; the docs say what is."""
    history = re.compile(r"\bissue \d+|\bthis wave\b|\bthis stop\b|\bas before\b|\bthe issue's\b|\bthe lead\b", re.I)
    offenders = [f"{p.name}: {m.group(0)}" for p in MARKDOWN if p.name != "CHANGELOG.md"
                 for m in history.finditer(p.read_text())]
    assert not offenders, offenders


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
    """Docs, code comments and docstrings, configs and figure footnotes cite files that a clone has.

    A path is read from the repository root, or from base_reaction_planner/ (``core/...``)."""
    missing = []
    for path, text in _repository_texts():
        for match in CITED_PATH.finditer(text):
            cited = match.group(1).rstrip(".")
            if "*" in text[match.end():match.end() + 2] or "<" in text[match.end():match.end() + 1]:
                continue  # a glob or a placeholder, not a path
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
