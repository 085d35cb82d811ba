"""Sphinx extension of drake_vs's documentation: what the docs show that is computed from
the code, written into docs/_generated/ at each build so that it cannot go stale.

- ``yaml-reference.md``: every field of Scenario and of the study files
  (drake_vs.presentation.config_reference);
- ``systems.md``: the systems of the servo loops and their ports
  (drake_vs.presentation.system_ports);
- ``rooms.svg``: the package's rooms and the imports each may make, drawn from the table in
  docs/architecture.md (rooms_table);
- ``benchmark/``: the default benchmark without its arm study, as ``drake-vs reproduce
  --set '{arm: null}'`` writes it (its runs cached in ``benchmark/cache`` between builds),
  whose figures the benchmark page shows;
- ``laws/<method>.svg`` and ``laws/<method>-runs.md``: each law on every task at a
  representative amount (drake_vs.presentation.law_gallery);
- the figures of the getting-started, tasks, conventions and study pages (page_figures).
"""

import os
import time
from pathlib import Path

GENERATED = Path(__file__).resolve().parents[1] / "_generated"


def _write(path: Path, text: str) -> None:
    """Write only when the text changes, so that Sphinx rebuilds only what changed."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        temporary = path.with_name(f".{path.name}.{os.getpid()}")  # two builds may race
        temporary.write_text(text, encoding="utf-8")
        temporary.replace(path)


def write_yaml_reference() -> None:
    from drake_vs.config.scenario import Scenario
    from drake_vs.presentation.config_reference import reference_markdown
    from drake_vs.studies.benchmark import Study
    from drake_vs.studies.study_file import StudyFile

    _write(GENERATED / "yaml-reference.md", reference_markdown([Scenario, Study, StudyFile]))


def write_systems_table() -> None:
    from drake_vs.presentation.system_ports import ports_table

    _write(GENERATED / "systems.md", ports_table())


def write_rooms_figure() -> None:
    import subprocess

    from rooms_table import read_rooms, rooms_dot

    from drake_vs.presentation.diagram_svg import graphviz_program

    drawn = subprocess.run([graphviz_program(), "-Tsvg"], input=rooms_dot(read_rooms()),
                           capture_output=True, text=True, check=True)
    _write(GENERATED / "rooms.svg", drawn.stdout)


def write_law_galleries() -> None:
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drake_vs.loop.methods import METHODS
    from drake_vs.presentation.law_gallery import gallery_figure, gallery_runs, gallery_table

    for method in METHODS:
        results = gallery_runs(method)
        figure = gallery_figure(results)
        svg = io.StringIO()
        matplotlib.rcParams["svg.hashsalt"] = method  # the same figure, the same bytes
        figure.savefig(svg, format="svg", metadata={"Date": None})
        plt.close(figure)
        _write(GENERATED / "laws" / f"{method}.svg", svg.getvalue())
        _write(GENERATED / "laws" / f"{method}-runs.md", gallery_table(results))


def generate(app) -> None:
    from page_figures import write_page_figures

    start = time.perf_counter()
    write_yaml_reference()
    write_systems_table()
    write_rooms_figure()
    write_law_galleries()
    write_page_figures()  # the benchmark's too
    print(f"drake_vs_docs: generated docs/_generated in {time.perf_counter() - start:.1f} s")


def setup(app):
    app.connect("builder-inited", generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
