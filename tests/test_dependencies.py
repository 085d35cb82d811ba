"""Every third-party module that the package and the experiments import is a runtime
dependency in pyproject.toml (``[project].dependencies``; the extras do not count), so that a
plain ``pip install .`` runs every command and every experiment."""

import ast
import importlib.metadata as metadata
import re
import sys
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
# What a plain install must run: the package, and the experiments/ scripts.
RUNTIME_SOURCES = ("drake_vs", "experiments")


def canonical(name: str) -> str:
    """A distribution's name as PEP 503 compares them."""
    return re.sub(r"[-_.]+", "-", name).lower()


def imported_modules(folders=RUNTIME_SOURCES) -> dict[str, list[str]]:
    """Top-level third-party module → the files that import it: every ``import`` and
    ``from … import`` in every module, those inside functions included (a module beside
    them, such as a docs extension's own helper, is not third-party)."""
    found: dict[str, list[str]] = {}
    paths = [path for folder in folders for path in sorted((ROOT / folder).rglob("*.py"))]
    own = {"__future__", "drake_vs", *(path.stem for path in paths)}
    for path in paths:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names and top not in own:
                    found.setdefault(top, []).append(str(path.relative_to(ROOT)))
    return found


def declared_requirements(extra: str | None = None) -> list[str]:
    """``[project].dependencies``, and with ``extra`` that extra's too."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras = project["optional-dependencies"][extra] if extra else []
    return [*project["dependencies"], *extras]


def provided_distributions(requirements: list[str]) -> set[str]:
    """The distributions that ``requirements`` install by name: each one, and those its
    requested extras add (``dask[distributed]`` brings ``distributed``)."""
    provided = set()
    for text in requirements:
        requirement = Requirement(text)
        provided.add(canonical(requirement.name))
        for line in metadata.requires(requirement.name) or []:
            needed = Requirement(line)
            if needed.marker is not None and any(
                    needed.marker.evaluate({"extra": extra}) for extra in requirement.extras):
                provided.add(canonical(needed.name))
    return provided


def missing_dependencies(requirements: list[str], folders=RUNTIME_SOURCES) -> list[str]:
    """One line for each module imported in ``folders`` that ``requirements`` do not
    install."""
    provided = provided_distributions(requirements)
    owners = metadata.packages_distributions()
    missing = []
    for module, files in sorted(imported_modules(folders).items()):
        distributions = {canonical(name) for name in owners.get(module, [])}
        if not distributions & provided:
            who = ", ".join(sorted(distributions)) or "no installed distribution"
            missing.append(f"{module} ({who}), imported by {files[0]}")
    return missing


def test_every_imported_module_is_a_runtime_dependency():
    assert missing_dependencies(declared_requirements()) == []


def test_the_documentation_builds_with_the_docs_extra():
    """``pip install -e ".[docs]"`` and the Sphinx build: docs/conf.py and docs/_ext."""
    assert missing_dependencies(declared_requirements("docs"), folders=("docs",)) == []


def test_the_scan_finds_imports_inside_functions():
    # pydrake, numba and scipy are imported at module level; tqdm and matplotlib also (or
    # only) inside functions, where the light start needs them.
    modules = imported_modules()
    assert {"pydrake", "numpy", "numba", "scipy", "matplotlib", "tqdm", "dask",
            "distributed"} <= set(modules)


@pytest.mark.parametrize("requirement", declared_requirements())
def test_the_check_fails_when_a_dependency_is_removed(requirement):
    """Each declared dependency that the package imports is named when it is dropped."""
    name = canonical(Requirement(requirement).name)
    owners = metadata.packages_distributions()
    modules = [module for module in imported_modules()
               if name in {canonical(d) for d in owners.get(module, [])}]
    if not modules:  # a program the package runs (graphviz-pure), or a helper of another
        assert name in {"graphviz-pure"}, f"{requirement} is declared but never imported"
        return
    without = [r for r in declared_requirements() if r != requirement]
    missing = missing_dependencies(without)
    assert [line for line in missing if line.startswith(f"{modules[0]} (")], missing
