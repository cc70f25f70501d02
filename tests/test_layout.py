"""The package's shape, read from its source: one-way imports, small files and functions,
and a command line that starts without the numerical libraries."""

from __future__ import annotations

import ast
import functools
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import actuopt
from helpers import cli_env

PACKAGE_DIR = Path(actuopt.__file__).resolve().parent
# The layers, top first: a module may import its own package and the layers below its
# own, never one above or beside it. "|" separates peers (neither imports the other).
# The configuration sits above the model and the motors because it validates against
# the motor catalogue; the report reads folders (and the answers' sentences), never the
# engine.
LAYERS = ("cli > studies > report > figures > answers > optimize > sweep > engine > "
          "problem > landing > check > output > result > ocp > config > model | motor > "
          "errors | version")
# The top level holds these modules only; ``actuopt`` itself names the public API lazily.
TOP_LEVEL = {"actuopt", "actuopt.errors", "actuopt.version"}
MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 80
# What `actuopt --help` and `actuopt presets` must not load: each takes from tens of
# milliseconds (plotly, pandas) to most of a second (casadi, sympy) to import.
HEAVY = ("casadi", "numpy", "scipy", "pandas", "matplotlib", "sympy", "dask", "plotly")


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE_DIR.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


SOURCES = {_module_name(p): p for p in sorted(PACKAGE_DIR.rglob("*.py"))}


def _is_package(module: str) -> bool:
    return SOURCES[module].name == "__init__.py"


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING"
            or isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _import_nodes(node: ast.AST):
    """Every import statement under ``node``, at any depth (inside functions too), but
    not in the body of an ``if TYPE_CHECKING:`` (which never runs)."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, (ast.Import, ast.ImportFrom)):
            yield child
        if isinstance(child, ast.If) and _is_type_checking(child.test):
            for branch in child.orelse:
                yield from _import_nodes(ast.Module(body=[branch], type_ignores=[]))
            continue
        yield from _import_nodes(child)


def _absolute(module: str, node: ast.ImportFrom) -> str:
    """The module a ``from ... import`` names, relative imports resolved."""
    if not node.level:
        return node.module
    package = module if _is_package(module) else module.rpartition(".")[0]
    base = package.split(".")
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imported(module: str, node: ast.Import | ast.ImportFrom) -> list[str]:
    """The package's modules that one import statement of ``module`` loads itself."""
    if isinstance(node, ast.Import):
        named = [alias.name for alias in node.names]
    else:
        base = _absolute(module, node)
        # `from actuopt.x import y` imports the module actuopt.x.y when there is one.
        named = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in SOURCES else base
                 for alias in node.names]
    found = []
    for name in named:
        parts = name.split(".")
        # Importing actuopt.pkg.mod runs actuopt.pkg (its __init__) first, unless the
        # importer lives inside actuopt.pkg: then that package is loaded already.
        for end in range(1, len(parts) + 1):
            target = ".".join(parts[:end])
            inside = module == target or module.startswith(target + ".")
            if target in SOURCES and not inside:
                found.append(target)
    return found


@functools.lru_cache(maxsize=1)
def import_graph() -> dict[str, dict[str, int]]:
    """module -> {imported module: line of the first such import}."""
    graph = {}
    for module, path in SOURCES.items():
        edges = graph.setdefault(module, {})
        for node in _import_nodes(ast.parse(path.read_text(), str(path))):
            for target in _imported(module, node):
                edges.setdefault(target, node.lineno)
    return graph


def import_cycles(graph: dict[str, dict[str, int]]) -> list[list[str]]:
    """One cycle (first module repeated at the end) per strongly connected group."""
    index, low, stack, on_stack, groups = {}, {}, [], set(), []

    def connect(node):  # Tarjan's algorithm
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in graph[node]:
            if nxt not in index:
                connect(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            group = set()
            while True:
                member = stack.pop()
                on_stack.discard(member)
                group.add(member)
                if member == node:
                    break
            if len(group) > 1 or node in graph[node]:
                groups.append(group)

    for node in sorted(graph):
        if node not in index:
            connect(node)
    return [_cycle_within(graph, group) for group in groups]


def _cycle_within(graph, group: set[str]) -> list[str]:
    """The shortest path from the group's first module back to itself, inside the group."""
    start = min(group)
    paths, seen = [[start]], set()
    while paths:
        path = paths.pop(0)
        for nxt in sorted(graph[path[-1]]):
            if nxt == start:
                return path + [start]
            if nxt in group and nxt not in seen:
                seen.add(nxt)
                paths.append(path + [nxt])
    raise AssertionError(f"no cycle in {group}")


def test_imports_form_no_cycle():
    graph = import_graph()
    cycles = import_cycles(graph)
    # Each module with the line of its import of the next: actuopt.a:12 -> actuopt.b:40 -> ...
    described = ["  " + " -> ".join(f"{a}:{graph[a][b]}" for a, b in zip(c, c[1:]))
                 + f" -> {c[-1]}" for c in cycles]
    assert not cycles, "import cycles:\n" + "\n".join(described)


def test_import_graph_sees_function_level_and_relative_imports(tmp_path):
    """The graph's reading of import statements, on statements written for the purpose."""
    module = "actuopt.report.study"
    code = ast.parse("from typing import TYPE_CHECKING\n"
                     "if TYPE_CHECKING:\n    from actuopt.sweep import run_sweep\n"
                     "def f():\n    from . import content\n    from ..motor import Motor\n"
                     "    import actuopt.ocp.transcription.base\n")
    found = {t for node in _import_nodes(code) for t in _imported(module, node)}
    assert found == {"actuopt.report.content", "actuopt.motor", "actuopt.ocp", "actuopt.ocp.transcription",
                     "actuopt.ocp.transcription.base"}
    assert import_cycles({"a": {"b": 1}, "b": {"c": 1}, "c": {"a": 1}, "d": {"a": 1}}) == [
        ["a", "b", "c", "a"]]


def layer_ranks(layers: str = LAYERS) -> dict[str, int]:
    """Package name -> its layer's rank (0 at the bottom)."""
    levels = [level.split("|") for level in layers.split(">")]
    return {name.strip(): len(levels) - 1 - rank for rank, level in enumerate(levels)
            for name in level}


def _package_of(module: str) -> str:
    return module.split(".")[1] if "." in module else module


def upward_imports(graph: dict[str, dict[str, int]], ranks: dict[str, int]) -> list[str]:
    """Every import (module:line -> module) that does not point down the layers."""
    found = []
    for module, edges in sorted(graph.items()):
        if module == "actuopt":
            continue
        mine = _package_of(module)
        for target, line in sorted(edges.items()):
            theirs = _package_of(target)
            if target == "actuopt" or theirs == mine:
                continue
            if ranks[mine] <= ranks[theirs]:
                found.append(f"{module}:{line} -> {target} ({mine} is not above {theirs})")
    return found


def test_every_package_has_a_layer_and_the_top_level_is_small():
    packages = {_package_of(m) for m in SOURCES if m != "actuopt"}
    assert packages == set(layer_ranks()), "packages without a layer, or layers without a package"
    top = {m for m in SOURCES if m.count(".") <= 1 and not _is_package(m) or m == "actuopt"}
    assert top == TOP_LEVEL, f"top-level modules: {sorted(top)}"


def test_imports_point_down_the_layers():
    wrong = upward_imports(import_graph(), layer_ranks())
    assert not wrong, "imports that do not point down:\n  " + "\n  ".join(wrong)


# What the report may read: folders through output's formats, the answers' sentences, the
# figures' style, the result's declarations, the configuration and the motors' envelopes.
REPORT_READS = {"report", "answers", "figures", "output", "result", "config", "motor",
                "errors", "version"}


def test_the_report_reads_folders_and_recomputes_no_physics():
    graph = import_graph()
    reached = {f"{module} -> {target}" for module, edges in graph.items()
               if _package_of(module) == "report" for target in edges
               if target != "actuopt" and _package_of(target) not in REPORT_READS}
    assert not reached, f"the report imports the engine or the physics: {sorted(reached)}"


def test_the_layer_rule_catches_an_upward_import():
    """A deliberately upward import (the model reaching for the engine), and an import of
    a peer, are caught; one pointing down is not."""
    ranks = layer_ranks()
    graph = {"actuopt.model.leg": {"actuopt.engine.store": 3, "actuopt.motor.envelope": 4},
             "actuopt.sweep.block": {"actuopt.problem.jump": 5}}
    assert upward_imports(graph, ranks) == [
        "actuopt.model.leg:3 -> actuopt.engine.store (model is not above engine)",
        "actuopt.model.leg:4 -> actuopt.motor.envelope (model is not above motor)"]


def test_no_source_file_is_too_long():
    lengths = {str(path.relative_to(PACKAGE_DIR.parent)): len(path.read_text().splitlines())
               for path in SOURCES.values()}
    long = {name: n for name, n in lengths.items() if n > MAX_FILE_LINES}
    assert not long, f"files over {MAX_FILE_LINES} lines: {long}"


def test_no_function_is_too_long():
    long = {}
    for path in SOURCES.values():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    where = f"{path.relative_to(PACKAGE_DIR.parent)}:{node.lineno} {node.name}"
                    long[where] = lines
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines: {long}"



# The parameter vector is read through its names, never by position; only the two named
# views (model.leg.parameter, ocp.parameters.Parameters) know the positions.
NAMED_VIEWS = {"actuopt/model/leg.py", "actuopt/ocp/parameters.py"}
POSITIONAL_PARAMETERS = re.compile(
    r"\[\s*:\s*len\(\s*\w*PARAMETERS\s*\)|\w*PARAMETERS\s*\[\s*:|PARAMETERS\.index\(")


def test_the_parameter_vector_is_never_sliced_by_position():
    found = [f"{path.relative_to(PACKAGE_DIR.parent)}:{number}"
             for path in SOURCES.values()
             if str(path.relative_to(PACKAGE_DIR.parent)) not in NAMED_VIEWS
             for number, line in enumerate(path.read_text().splitlines(), 1)
             if POSITIONAL_PARAMETERS.search(line)]
    assert not found, f"positional reads of the parameter vector: {found}"
    assert POSITIONAL_PARAMETERS.search("model = p[: len(PARAMETERS)]")
    assert POSITIONAL_PARAMETERS.search("k = TASK_PARAMETERS.index('mass')")


_PROBE = """
import json, sys
import actuopt.cli
actuopt.cli.cli.main({args!r}, prog_name="actuopt", standalone_mode=False)
print(json.dumps(sorted({{m.split(".")[0] for m in sys.modules}} & set({heavy!r}))))
"""


@pytest.mark.process
@pytest.mark.parametrize("args", [["presets"], ["--help"], ["motors"]])
def test_quick_commands_load_no_numerical_library(args):
    proc = subprocess.run([sys.executable, "-c", _PROBE.format(args=args, heavy=HEAVY)],
                          capture_output=True, text=True, env=cli_env(), timeout=120)
    assert proc.returncode == 0, proc.stderr
    *output, loaded = proc.stdout.strip().splitlines()
    assert output, "the command printed nothing"
    assert json.loads(loaded) == [], f"actuopt {' '.join(args)} loads {json.loads(loaded)}"
