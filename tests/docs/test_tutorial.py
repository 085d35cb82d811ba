"""The tutorial (docs/tutorial/): every step is in its table of contents, in order, with
runnable code and a figure, and leads to the next; the build saves the figures that a
page's code makes (docs/_ext/tutorial_figures.py)."""

import re
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
sys.path.insert(0, str(DOCS / "_ext"))

import tutorial_figures  # noqa: E402

TUTORIAL = DOCS / "tutorial"


def toctree(page: Path) -> list[str]:
    """The entries of the page's toctrees, in order."""
    entries = []
    for body in re.findall(r"^```\{toctree\}\n(.*?)^```", page.read_text(encoding="utf-8"),
                           re.S | re.M):
        entries += [line.strip() for line in body.splitlines()
                    if line.strip() and not line.startswith(":")]
    return entries


STEPS = toctree(TUTORIAL / "index.md")


def test_the_tutorial_is_in_the_table_of_contents():
    assert "tutorial/index" in toctree(DOCS / "index.md")
    pages = sorted(p.stem for p in TUTORIAL.glob("*.md") if p.stem != "index")
    assert sorted(STEPS) == pages
    assert len(STEPS) >= 6


@pytest.mark.parametrize("step", STEPS)
def test_each_step_runs_shows_its_figure_and_leads_on(step: str):
    page = TUTORIAL / f"{step}.md"
    text = page.read_text(encoding="utf-8")
    assert tutorial_figures.blocks(page), f"{step} has no python or pycon block"
    shown = tutorial_figures.shown_figures(page)
    assert shown and shown[0] == f"{step}-1.png", shown
    assert re.search(r"^\*\*Goal:\*\*", text, re.M) and "**What to notice.**" in text
    following = STEPS[STEPS.index(step) + 1:]
    next_step = re.search(r"^\*\*Next:\*\* \[[^]]+\]\(([\w-]+)\.md\)", text, re.M)
    assert (next_step and next_step.group(1)) == (following[0] if following else None)


@pytest.fixture
def folders(tmp_path, monkeypatch):
    """The extension writing into a folder of the test's own."""
    monkeypatch.setattr(tutorial_figures, "OUT", tmp_path / "out")
    monkeypatch.setattr(tutorial_figures, "TUTORIAL", tmp_path)
    return tmp_path


def test_the_figures_that_a_page_leaves_open_are_saved_in_order(folders: Path):
    page = folders / "step.md"
    runs = folders / "runs.txt"
    page.write_text(f"""```python
import matplotlib.pyplot as plt

with open({str(runs)!r}, "a") as runs:
    runs.write("ran\\n")
first = plt.figure(figsize=(2, 1))
closed = plt.figure()
plt.close(closed)  # closed by the code: not shown
second = plt.figure(figsize=(3, 1))
```
""", encoding="utf-8")
    paths = tutorial_figures.make_figures(page)
    assert [p.name for p in paths] == ["step-1.png", "step-2.png"]
    from matplotlib.image import imread
    assert [imread(p).shape[1] for p in paths] == [2 * tutorial_figures.DPI,
                                                   3 * tutorial_figures.DPI]
    assert tutorial_figures.make_figures(page) == paths  # up to date: not run again
    assert runs.read_text() == "ran\n"
    page.write_text(page.read_text().replace("second = plt.figure(figsize=(3, 1))\n", ""))
    assert [p.name for p in tutorial_figures.make_figures(page)] == ["step-1.png"]
    assert runs.read_text() == "ran\nran\n"
    assert not (folders / "out" / "step-2.png").exists()


def test_a_page_whose_output_differs_makes_no_figures(folders: Path):
    page = folders / "wrong.md"
    page.write_text("```pycon\n>>> import matplotlib.pyplot as plt\n>>> _ = plt.figure()\n"
                    ">>> 1 + 1\n3\n```\n", encoding="utf-8")
    with pytest.raises(AssertionError, match="Expected"):
        tutorial_figures.make_figures(page)
    assert not (folders / "out").exists()
