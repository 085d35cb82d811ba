"""The package's layers: every import points downward, no import cycle, small modules.

Layers, bottom to top: the one-run core (the package root's modules and ``control/``,
``estimation/``, ``arm/``), ``studies/`` (many runs), ``presentation/`` (figures, reports,
replay, diagram rendering), and the entry points ``api``/``cli`` (with the package's own
``__init__``, which re-exports ``run_task``). Imports are read from the source with ``ast``,
function-level ones included, so a cycle hidden in a function still counts.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "drake_vs"
LAYERS = {"core": 0, "studies": 1, "presentation": 2, "entry": 3}
MAX_LINES = 300


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def layer(module: str) -> int:
    parts = module.split(".")
    if module == "drake_vs" or parts[1] in ("api", "cli"):
        return LAYERS["entry"]
    if parts[1] in ("studies", "presentation"):
        return LAYERS[parts[1]]
    return LAYERS["core"]


def imported_modules(module: str) -> set[str]:
    """The package's modules that ``module`` imports (``from a import b`` counts b when it is
    a module, else a)."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                candidate = f"{node.module}.{alias.name}"
                found.add(candidate if candidate in MODULES else node.module)
    return {name for name in found if name in MODULES and name != module}


GRAPH = {module: imported_modules(module) for module in MODULES}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A cycle of the graph as a list of nodes (first = last), or None."""
    colour = dict.fromkeys(graph, 0)  # 0 new, 1 on the path, 2 done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        colour[node] = 1
        path.append(node)
        for child in sorted(graph[node]):
            if colour[child] == 1:
                return [*path[path.index(child):], child]
            if colour[child] == 0 and (cycle := visit(child)) is not None:
                return cycle
        colour[node] = 2
        path.pop()
        return None

    for node in sorted(graph):
        if colour[node] == 0 and (cycle := visit(node)) is not None:
            return cycle
    return None


def test_the_cycle_finder_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_the_import_graph_has_no_cycle():
    # The package's __init__ re-exports from api, which every submodule's import passes
    # through at run time; as an edge it is the top layer's, and nothing below imports it.
    assert find_cycle(GRAPH) is None


def test_every_import_points_downward():
    upward = sorted(f"{module} imports {target}" for module, targets in GRAPH.items()
                    for target in targets if layer(target) > layer(module))
    assert upward == []


def test_the_layers_are_what_the_readme_says():
    assert layer("drake_vs.simulation.simulate") == LAYERS["core"]
    assert layer("drake_vs.control.pbvs") == LAYERS["core"]
    assert "drake_vs.studies.benchmark" in MODULES
    assert layer("drake_vs.studies.benchmark") == LAYERS["studies"]
    assert layer("drake_vs.presentation.figures") == LAYERS["presentation"]
    assert layer("drake_vs.cli") == LAYERS["entry"]
    assert "drake_vs.studies.benchmark" in GRAPH["drake_vs.presentation.reproduce"]


@pytest.mark.parametrize("module", sorted(MODULES))
def test_modules_are_small(module):
    lines = MODULES[module].read_text(encoding="utf-8").count("\n")
    assert lines <= MAX_LINES, f"{module} has {lines} lines"
