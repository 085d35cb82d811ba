"""The code examples of the docs run, and say what the docs claim.

In each page of docs/, ``pycon`` blocks (``>>>`` prompts and the output they must print) are
checked by doctest, and ``python`` blocks must run; a page's blocks share one namespace, in
the order they appear, so that a page can build on its earlier examples. They run as the
docs build runs the tutorial's pages to make their figures (docs/_ext/tutorial_figures.py).
"""

import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
sys.path.insert(0, str(DOCS / "_ext"))

from tutorial_figures import blocks, figure_path, run_page, shown_figures  # noqa: E402

PAGES = sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts
               and "_generated" not in p.parts)
PAGES_WITH_CODE = [p for p in PAGES if blocks(p)]


@pytest.mark.parametrize("page", PAGES_WITH_CODE, ids=lambda p: str(p.relative_to(DOCS)))
def test_page_examples(page: Path):
    figures = run_page(page)
    if page.parent.name == "tutorial":  # the build saves its figures, which the page shows
        made = [figure_path(page, number).name for number in range(1, len(figures) + 1)]
        assert shown_figures(page) == made


def test_a_wrong_claim_fails(tmp_path: Path):
    """The checker catches an example whose output differs from what the page says."""
    page = tmp_path / "wrong.md"
    page.write_text("```pycon\n>>> 1 + 1\n3\n```\n", encoding="utf-8")
    with pytest.raises(AssertionError, match="Expected"):
        run_page(page)


def test_the_docs_have_examples():
    assert len(PAGES_WITH_CODE) >= 5, [str(p) for p in PAGES_WITH_CODE]
