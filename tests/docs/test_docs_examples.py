"""The code examples of the docs run, and say what the docs claim.

In each page of docs/, ``pycon`` blocks (``>>>`` prompts and the output they must print) are
checked by doctest, and ``python`` blocks must run; a page's blocks share one namespace, in
the order they appear, so that a page can build on its earlier examples.
"""

import contextlib
import doctest
import io
import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
BLOCK = re.compile(r"^```(python|pycon)[^\n]*\n(.*?)^```", re.S | re.M)
PAGES = sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts
               and "_generated" not in p.parts)


def blocks(page: Path) -> list[tuple[str, str]]:
    return BLOCK.findall(page.read_text(encoding="utf-8"))


def run_page(page: Path) -> None:
    namespace: dict = {"__name__": f"docs.{page.stem}"}
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    parser = doctest.DocTestParser()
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


PAGES_WITH_CODE = [p for p in PAGES if blocks(p)]


@pytest.mark.parametrize("page", PAGES_WITH_CODE, ids=lambda p: str(p.relative_to(DOCS)))
def test_page_examples(page: Path):
    run_page(page)


def test_a_wrong_claim_fails(tmp_path: Path):
    """The checker catches an example whose output differs from what the page says."""
    page = tmp_path / "wrong.md"
    page.write_text("```pycon\n>>> 1 + 1\n3\n```\n", encoding="utf-8")
    with pytest.raises(AssertionError, match="Expected"):
        run_page(page)


def test_the_docs_have_examples():
    assert len(PAGES_WITH_CODE) >= 5, [str(p) for p in PAGES_WITH_CODE]
