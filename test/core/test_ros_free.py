"""The planning core is ROS-free: importing it loads no ROS, message, YAML or plotting module,
and its sources import only the standard library, numpy and scipy (yaml lazily, inside the
params-file reader only; numba lazily, when the optional compiled kernel is first used)."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import base_reaction_planner.core as core_package

FORBIDDEN_PREFIXES = ("rclpy", "rosidl", "rcl", "geometry_msgs", "trajectory_msgs", "std_msgs", "sensor_msgs",
                      "builtin_interfaces", "base_reaction_planner_interfaces", "yaml", "matplotlib")
ROS_PREFIXES = FORBIDDEN_PREFIXES[:-2]
ALLOWED_THIRD_PARTY = {"numpy", "scipy"}
LAZY_ALLOWED = {"yaml", "numba"}  # config.read_params_file; model.compiled, optional, on first use
CORE_DIR = Path(core_package.__file__).parent
CORE_PACKAGE = core_package.__name__

_PROBE = r"""
import importlib, json, pkgutil, sys
import base_reaction_planner.core as core
names = sorted(m.name for m in pkgutil.walk_packages(core.__path__, core.__name__ + "."))
for name in names:
    importlib.import_module(name)
print(json.dumps({"imported": names, "modules": sorted(sys.modules)}))
"""


def _forbidden(name: str, prefixes) -> bool:
    return name.startswith(prefixes)


def test_importing_every_core_module_loads_no_ros_yaml_or_matplotlib():
    out = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True, timeout=120, check=True)
    report = json.loads(out.stdout.strip().splitlines()[-1])
    expected = {"base_reaction_planner.core." + ".".join(p.relative_to(CORE_DIR).with_suffix("").parts)
                for p in CORE_DIR.rglob("*.py") if p.stem != "__init__"}
    assert expected <= set(report["imported"])  # walk_packages really found every module
    bad = [m for m in report["modules"] if _forbidden(m, FORBIDDEN_PREFIXES)]
    assert bad == []
    # the package's own non-core modules (node, CLI, plotting) were not pulled in either
    assert not [m for m in report["modules"] if m.startswith("base_reaction_planner.") and ".core" not in m]


def test_the_probe_would_notice_a_forbidden_import():
    """The subprocess check is live: importing yaml there does show up."""
    probe = _PROBE.replace("print(json.dumps", "import yaml\nprint(json.dumps")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120, check=True)
    modules = json.loads(out.stdout.strip().splitlines()[-1])["modules"]
    assert any(_forbidden(m, FORBIDDEN_PREFIXES) for m in modules)


def _imports(tree: ast.Module):
    """(module, at module level?, line) for every absolute import in a module."""
    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            nested = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.Import):
                for alias in child.names:
                    yield alias.name, not in_function, child.lineno
            elif isinstance(child, ast.ImportFrom) and child.level == 0 and child.module:
                yield child.module, not in_function, child.lineno
            yield from visit(child, nested)

    yield from visit(tree, False)


def test_the_static_check_sees_lazy_and_module_level_imports():
    found = list(_imports(ast.parse("import os.path\nfrom yaml import safe_load\ndef f():\n    import rclpy\n")))
    assert found == [("os.path", True, 1), ("yaml", True, 2), ("rclpy", False, 4)]


def test_core_sources_import_only_stdlib_numpy_scipy():
    sources = sorted(CORE_DIR.rglob("*.py"))
    assert len(sources) > 20 and any(p.parent != CORE_DIR for p in sources)
    stdlib = set(sys.stdlib_module_names)
    problems = []
    for path in sources:
        tree = ast.parse(path.read_text(), filename=str(path))
        for module, module_level, line in _imports(tree):
            name = module.split(".")[0]
            where = f"{path.relative_to(CORE_DIR)}:{line} imports {module}"
            if module == CORE_PACKAGE or module.startswith(CORE_PACKAGE + "."):
                continue  # the core's own modules; the rest of the package (node, CLI) is not allowed
            if _forbidden(name, ROS_PREFIXES) or name == "matplotlib":
                problems.append(where)
            elif name in LAZY_ALLOWED:
                if module_level:
                    problems.append(where + " at module level")
            elif name not in stdlib and name not in ALLOWED_THIRD_PARTY and name != "__future__":
                problems.append(where)
    assert problems == []
