"""The table of laws (docs/laws/index.md) names, for each law, the estimators that serve it:
the ones its ``law_info`` declares (drake_vs.registry)."""

import re
from pathlib import Path

from drake_vs import registry

PAGE = Path(__file__).resolve().parents[2] / "docs" / "laws" / "index.md"


def table_rows() -> dict[str, list[str]]:
    """Each row of the table of laws: its ``--method`` name → the cells of its row."""
    rows = {}
    for line in PAGE.read_text(encoding="utf-8").splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if len(cells) == 7 and cells[0] != "law" and (
                name := re.fullmatch(r"`([^`]+)`", cells[1])):
            rows[name[1]] = cells
    return rows


def test_the_table_names_every_law_and_the_estimators_that_serve_it():
    rows = table_rows()
    assert list(rows) == list(registry.BUILT_IN_LAWS)
    for method, cells in rows.items():
        written = re.findall(r"`([^`]+)`", cells[4])
        assert tuple(written) == registry.law_info(method).estimators, method
