"""Every docs page that the code, the README, the experiments, the examples or the tests cite
exists, with the section it names; every module of the package is in the API reference."""

import pkgutil
import re
from pathlib import Path

from mdit_py_plugins.anchors.index import slugify  # MyST's own

import drake_vs

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
CITED = re.compile(r"\bdocs/([\w./-]+?\.md)(#[\w-]+)?")
HEADING = re.compile(r"^#{1,6} (.+)$", re.M)


def slug(heading: str) -> str:
    """A heading's anchor, as MyST makes it (its text without Markdown's backticks)."""
    return slugify(heading.strip().replace("`", ""))


def headings(page: Path) -> set[str]:
    return {slug(h) for h in HEADING.findall(page.read_text(encoding="utf-8"))}


def cited_pages() -> dict[str, set[str]]:
    """Cited page → the files that cite it (with the anchor, where one is given)."""
    folders = ("drake_vs", "experiments", "benchmarks", "tests", "examples")
    files = [ROOT / "README.md"] + [p for f in folders for p in (ROOT / f).rglob("*.py")]
    files += sorted((ROOT / "examples").rglob("README.md"))
    cited: dict[str, set[str]] = {}
    for path in files:
        for page, anchor in CITED.findall(path.read_text(encoding="utf-8")):
            cited.setdefault(page + anchor, set()).add(str(path.relative_to(ROOT)))
    return cited


def test_every_cited_page_and_section_exists():
    cited = cited_pages()
    assert len(cited) >= 10  # the package cites its docs
    missing = {}
    for target, where in cited.items():
        page, _, anchor = target.partition("#")
        path = DOCS / page
        if not path.is_file() or (anchor and anchor not in headings(path)):
            missing[target] = sorted(where)
    assert missing == {}


def api_modules() -> set[str]:
    text = "".join(p.read_text(encoding="utf-8") for p in (DOCS / "api").glob("*.md"))
    return set(re.findall(r"\.\. automodule:: ([\w.]+)", text))


def test_every_module_is_in_the_api_reference():
    modules = {"drake_vs"} | {m.name for m in pkgutil.walk_packages(drake_vs.__path__,
                                                                     "drake_vs.")
                              if not m.name.endswith(".__main__")}  # runs the command
    assert api_modules() == modules
