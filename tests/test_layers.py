"""The package's rooms (docs/architecture.md#rooms): every import one that the page's table
allows, no import cycle, a small root, small modules.

The table of rooms is read from docs/architecture.md itself (docs/_ext/rooms_table.py), so
the page and the code cannot disagree. Imports are read from the source with ``ast``,
function-level ones and those under ``TYPE_CHECKING`` included, so a cycle hidden in a
function still counts.
"""

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "drake_vs"
sys.path.insert(0, str(ROOT / "docs" / "_ext"))
from rooms_table import Room, read_rooms, rooms_dot  # noqa: E402

MAX_LINES = 300
MAX_ROOT_MODULES = 8
ROOMS = read_rooms()


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def rooms_of(module: str, rooms: list[Room] = ROOMS) -> list[str]:
    """The rooms whose modules hold ``module`` (a folder's, or one at the root)."""
    relative = module.removeprefix("drake_vs").lstrip(".").split(".")
    found = []
    for room in rooms:
        for entry in room.modules:
            in_folder = entry.endswith("/") and relative[0] == entry[:-1]
            if in_folder or relative == [entry] or (module, entry) == ("drake_vs", "__init__"):
                found.append(room.name)
    return found


def room(module: str) -> str:
    return rooms_of(module)[0]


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


def allowed_imports(rooms: list[Room]) -> dict[str, set[str]]:
    names = {r.name for r in rooms}
    return {r.name: (names - {r.name}) if "*" in r.may_import else set(r.may_import)
            for r in rooms}


def forbidden_imports(graph: dict[str, set[str]], rooms: list[Room]) -> list[str]:
    """Each import from one room into another that the table does not allow."""
    allowed = allowed_imports(rooms)
    return sorted(f"{module} ({rooms_of(module, rooms)[0]}) imports {target} "
                  f"({rooms_of(target, rooms)[0]})"
                  for module, targets in graph.items() for target in targets
                  if rooms_of(module, rooms)[0] != rooms_of(target, rooms)[0]
                  and rooms_of(target, rooms)[0] not in allowed[rooms_of(module, rooms)[0]])


def test_every_module_is_in_exactly_one_room():
    assert {module: rooms_of(module) for module in MODULES
            if len(rooms_of(module)) != 1} == {}


def test_the_table_names_known_rooms_and_allows_no_cycle():
    names = [r.name for r in ROOMS]
    assert len(set(names)) == len(names)
    for r in ROOMS:
        assert set(r.may_import) - {"*"} <= set(names), r.name
    assert find_cycle(allowed_imports(ROOMS)) is None


def test_every_import_is_one_the_table_allows():
    assert forbidden_imports(GRAPH, ROOMS) == []


def test_an_import_the_table_forbids_is_found():
    """The checker on a planted graph: config importing loop breaks the table."""
    planted = {module: set(targets) for module, targets in GRAPH.items()}
    planted["drake_vs.config.scenario"].add("drake_vs.loop.plugins")
    assert forbidden_imports(planted, ROOMS) == [
        "drake_vs.config.scenario (config) imports drake_vs.loop.plugins (loop)"]


def test_the_picture_draws_every_room_and_only_allowed_arrows():
    dot = rooms_dot(ROOMS)
    allowed = allowed_imports(ROOMS)
    arrows = [line.split('"')[1::2] for line in dot.splitlines() if "->" in line]
    assert {r.name for r in ROOMS} <= set(dot.split('"')[1::2])
    for target, source in arrows:  # drawn lower -> upper, the arrow head at the lower
        assert target in allowed[source]


def test_the_root_holds_few_modules():
    root = sorted(path.name for path in PACKAGE.glob("*.py"))
    assert len(root) <= MAX_ROOT_MODULES, root


def test_the_layers_are_what_the_readme_says():
    assert room("drake_vs.simulation.simulate") == "simulation"
    assert room("drake_vs.control.pbvs") == "control"
    assert room("drake_vs.studies.benchmark") == "studies"
    assert room("drake_vs.presentation.figures") == "presentation"
    assert room("drake_vs.cli") == room("drake_vs") == room("drake_vs.api") == "entry"
    assert room("drake_vs.geometry") == "foundation"


STUDY_RUNNERS = {"execute", "run_arm_study", "run_domain_study", "run_robustness_study",
                 "run_specs", "run_study", "run_studies"}


def calls_in(module: str) -> set[str]:
    """The names that ``module`` calls, as ``name(...)`` or ``something.name(...)``."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    return {node.func.id if isinstance(node.func, ast.Name) else node.func.attr
            for node in ast.walk(tree) if isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name | ast.Attribute)}


def test_presentation_runs_no_study():
    """Studies run in studies/ (drake_vs.studies.kinds); presentation/ draws what they gave
    (a per-run plot may still run its one run)."""
    assert {module: calls_in(module) & STUDY_RUNNERS for module in MODULES
            if room(module) == "presentation" and calls_in(module) & STUDY_RUNNERS} == {}
    assert "execute" in calls_in("drake_vs.studies.kinds")  # the check can find a call


@pytest.mark.parametrize("module", sorted(MODULES))
def test_modules_are_small(module):
    lines = MODULES[module].read_text(encoding="utf-8").count("\n")
    assert lines <= MAX_LINES, f"{module} has {lines} lines"
