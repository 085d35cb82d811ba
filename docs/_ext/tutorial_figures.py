"""Sphinx extension: the tutorial's figures, made at each build by the tutorial's own code.

``run_page`` runs a page's ```python and ```pycon blocks in order, in one namespace, from
the repository's top folder: python blocks must run, pycon blocks must print what they show
(doctest, ELLIPSIS and NORMALIZE_WHITESPACE). tests/docs/test_docs_examples.py checks every
page of docs/ with it. At the build, each page of docs/tutorial/ is run so, and each
matplotlib figure that its code leaves open is saved as
docs/_generated/tutorial/<page>-<n>.png (n from 1, in the order the code made them), which
the page shows: a figure cannot disagree with the code beside it. A page runs again only
when its text, a file beside it, the package or this file changed.
"""

from __future__ import annotations

import contextlib
import doctest
import io
import logging
import re
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TUTORIAL = ROOT / "docs" / "tutorial"
OUT = ROOT / "docs" / "_generated" / "tutorial"
BLOCK = re.compile(r"^```(python|pycon)[^\n]*\n(.*?)^```", re.S | re.M)
DPI = 120


def blocks(page: Path) -> list[tuple[str, str]]:
    """The page's (kind, code) blocks, kind "python" or "pycon", in order."""
    return BLOCK.findall(page.read_text(encoding="utf-8"))


def _pyplot():
    """matplotlib.pyplot if some code imported it, else None."""
    return sys.modules.get("matplotlib.pyplot")


def run_page(page: Path) -> list:
    """Run the page's blocks; the matplotlib figures they left open, in the order made
    (closed to pyplot, still drawable).

    Raises:
        AssertionError: a pycon block printed something other than what it shows.
    """
    namespace: dict = {"__name__": f"docs.{page.stem}"}
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    parser = doctest.DocTestParser()
    if _pyplot() is not None:
        _pyplot().close("all")
    with contextlib.chdir(ROOT):
        for number, (kind, code) in enumerate(blocks(page), start=1):
            where = f"{page.name} block {number}"
            if kind == "python":
                with contextlib.redirect_stdout(io.StringIO()):
                    exec(compile(code, where, "exec"), namespace)
                continue
            test = parser.get_doctest(code, namespace, where, str(page), 0)
            output = io.StringIO()
            result = runner.run(test, out=output.write, clear_globs=False)
            assert result.failed == 0, output.getvalue()
            namespace.update(test.globs)  # a DocTest runs on a copy of the namespace
    pyplot = _pyplot()
    if pyplot is None:
        return []
    figures = [pyplot.figure(number) for number in pyplot.get_fignums()]
    pyplot.close("all")
    return figures


def figure_path(page: Path, number: int) -> Path:
    """Where the build saves the page's figure ``number`` (from 1)."""
    return OUT / f"{page.stem}-{number}.png"


def shown_figures(page: Path) -> list[str]:
    """The names of the generated figures that the page shows, in order."""
    return re.findall(r"_generated/tutorial/([\w.-]+\.png)", page.read_text(encoding="utf-8"))


def _key(page: Path) -> str:
    """A hash of what the page's figures depend on: its text, the files beside it, the
    package's files and this file (page_figures.files_digest)."""
    from page_figures import files_digest

    return files_digest([page, Path(__file__), *sorted(TUTORIAL.glob("*.py"))])


def make_figures(page: Path) -> list[Path]:
    """Run the page and save its figures (unless they are up to date); their paths."""
    stamp = OUT / f"{page.stem}.key"
    key = _key(page)
    old = sorted(OUT.glob(f"{page.stem}-*.png"))
    if stamp.exists() and stamp.read_text() == key and old:
        return old
    import matplotlib

    matplotlib.use("Agg")
    figures = run_page(page)
    OUT.mkdir(parents=True, exist_ok=True)
    for path in old:
        path.unlink()
    paths = [figure_path(page, number) for number in range(1, len(figures) + 1)]
    for figure, path in zip(figures, paths, strict=True):
        figure.savefig(path, dpi=DPI)
    stamp.write_text(key)
    return paths


@contextlib.contextmanager
def _quiet_dask():
    """Keep a page's Dask cluster out of the build's output: the root logger's handlers at
    WARNING (a theme's package, accessible-pygments, gives the root logger a handler for
    INFO records), and no warning that another cluster on this machine holds port 8787."""
    handlers = [(handler, handler.level) for handler in logging.getLogger().handlers]
    for handler, level in handlers:
        handler.setLevel(max(level, logging.WARNING))
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Port 8787 is already in use")
            yield
    finally:
        for handler, level in handlers:
            handler.setLevel(level)


def generate(app) -> None:
    from sphinx.util import logging as sphinx_logging

    logger = sphinx_logging.getLogger(__name__)
    start = time.perf_counter()
    for page in sorted(TUTORIAL.glob("*.md")):
        if not blocks(page):
            continue
        try:
            with _quiet_dask():
                made = [path.name for path in make_figures(page)]
        except Exception as error:  # the page's code failed: the strict build fails
            logger.warning(f"tutorial_figures: {page.relative_to(ROOT)}: "
                           f"{type(error).__name__}: {error}")
            continue
        missing = sorted(set(shown_figures(page)) - set(made))
        if missing:
            logger.warning(f"tutorial_figures: {page.relative_to(ROOT)} shows "
                           f"{', '.join(missing)}, which its code does not make "
                           f"(it makes {len(made)} figures)")
    print(f"tutorial_figures: made the tutorial's figures in "
          f"{time.perf_counter() - start:.1f} s")


def setup(app):
    app.connect("builder-inited", generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
