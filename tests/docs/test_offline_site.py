"""The documentation works without a network: its formulas are typeset by the MathJax that
the build bundles (sphinx-mathjax-offline), and no built page loads anything from the web.

The pages checked are the site ``./test.sh`` builds when ``DRAKE_VS_BUILT_DOCS`` names it (the
script runs this file again after its strict build), or ``docs/_build/html`` when it is newer
than every page's source; otherwise a small site built here from two pages with the
documentation's own configuration and math extensions.
"""

import os
import re
import runpy
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
BUILT = DOCS / "_build" / "html"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# The pages that the small site holds: a law's equations, and the metrics'.
PAGES = ("laws/pbvs.md", "metrics.md")
# The configuration's extensions that the small site keeps: those that make the math.
MATH_EXTENSIONS = ("myst_parser", "sphinx.ext.mathjax", "sphinx-mathjax-offline")


def _current(site: Path) -> bool:
    """Whether ``site`` was built after every page's source and the configuration changed."""
    index = site / "index.html"
    if not index.exists():
        return False
    sources = [DOCS / "conf.py", *DOCS.rglob("*.md")]
    newest = max(path.stat().st_mtime for path in sources
                 if "_build" not in path.parts and "_generated" not in path.parts)
    return index.stat().st_mtime > newest


def _small_site(folder: Path) -> Path:
    """Two pages built with the documentation's configuration, its math extensions only."""
    source = folder / "source"
    for page in PAGES:
        (source / page).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(DOCS / page, source / page)
    config = runpy.run_path(str(DOCS / "conf.py"))
    kept = [name for name in config["extensions"] if name in MATH_EXTENSIONS]
    assert kept == list(MATH_EXTENSIONS)  # the documentation's own: MathJax bundled
    (source / "index.md").write_text("# Pages\n\n```{toctree}\n" + "\n".join(
        page.removesuffix(".md") for page in PAGES) + "\n```\n", encoding="utf-8")
    settings = {name: config[name] for name in (
        "source_suffix", "myst_enable_extensions", "myst_heading_anchors", "html_theme")}
    settings |= {"extensions": kept, "suppress_warnings": ["myst.xref_missing"]}
    (source / "conf.py").write_text("".join(f"{k} = {v!r}\n" for k, v in settings.items()),
                                    encoding="utf-8")
    site = folder / "html"
    subprocess.run([sys.executable, "-m", "sphinx", "-q", "-b", "html", str(source), str(site)],
                   check=True, capture_output=True, timeout=600)
    return site


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    named = os.environ.get("DRAKE_VS_BUILT_DOCS")
    if named:
        return Path(named).resolve()
    return BUILT if _current(BUILT) else _small_site(tmp_path_factory.mktemp("docs"))


# A script, stylesheet, image or frame from another host: what a page would fetch.
REMOTE = re.compile(r"<(?:script|link|img|iframe)\b[^>]*\b(?:src|href)="
                    r"[\"']((?:https?:)?//[^\"']+)", re.IGNORECASE)
# TeX as a reader would see it untypeset: a math delimiter or a command with an argument.
RAW_TEX = re.compile(r"\\[(\[]|\\[A-Za-z]+\{")


def visible_tex(html: str) -> list[str]:
    """The raw TeX in a page's text (its scripts, which hold MathJax's settings, left out)."""
    return RAW_TEX.findall(re.sub(r"<script\b.*?</script>", "", html, flags=re.DOTALL))


def test_no_built_page_loads_anything_from_the_network(site):
    pages = sorted(site.rglob("*.html"))
    assert len(pages) >= len(PAGES)
    fetched = {page.relative_to(site).as_posix(): REMOTE.findall(page.read_text(
        encoding="utf-8")) for page in pages}
    assert {page: urls for page, urls in fetched.items() if urls} == {}
    # The MathJax that the pages load is the bundled one.
    law = (site / "laws" / "pbvs.html").read_text(encoding="utf-8")
    assert re.search(r"<script[^>]*src=\"[./]*_static/mathjax/tex-chtml\.js", law)
    assert (site / "_static" / "mathjax" / "tex-chtml.js").stat().st_size > 100_000


def test_the_remote_pattern_finds_a_remote_script():
    page = ('<script src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js"></script>'
            '<link rel="stylesheet" href="//fonts.example.org/a.css"><script src="_static/a.js">')
    assert REMOTE.findall(page) == ["https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js",
                                    "//fonts.example.org/a.css"]


@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed (./test.sh installs it)")
def test_a_law_page_has_its_formulas_typeset_offline(site, tmp_path):
    page = site / "laws" / "pbvs.html"
    source = page.read_text(encoding="utf-8")
    formulas = source.count('class="math notranslate')
    assert formulas >= 3 and visible_tex(source)  # TeX, before MathJax runs
    shown = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--host-resolver-rules=MAP * ~NOTFOUND",  # no host resolves: nothing from the web
         f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=20000",
         "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=600, check=False).stdout
    typeset = shown.count("<mjx-container")
    assert typeset >= formulas, (typeset, formulas)
    assert visible_tex(shown) == []  # no formula left as raw TeX
