"""The one table of law names and colours, and the figure files: every law in it, each law
told apart, the same colour in figures and replay, no second table in another module, and the
same figure written as the same bytes."""

import ast
from pathlib import Path

import matplotlib.colors
import matplotlib.pyplot as plt
import numpy as np

from drake_vs.loop.methods import METHODS
from drake_vs.presentation import figures, style
from drake_vs.presentation.style import LAWS, law_colour, law_marker, law_name, law_rgb


def test_every_law_has_one_distinct_name_colour_and_marker():
    assert set(LAWS) == set(METHODS)
    for field in ("name", "colour", "marker"):
        values = [getattr(s, field) for s in LAWS.values()]
        assert len(set(values)) == len(values), field
    for method, law in LAWS.items():
        assert (law_name(method), law_colour(method), law_marker(method)) == (
            law.name, law.colour, law.marker)
        np.testing.assert_allclose(law_rgb(method), matplotlib.colors.to_rgb(law.colour),
                                   atol=1e-12)
    # The colours are matplotlib's Tableau palette, as the figures always drew them.
    assert law_colour("pbvs") == matplotlib.colors.to_hex("tab:blue")
    assert law_colour("partitioned") == matplotlib.colors.to_hex("tab:gray")


def test_a_law_outside_the_table():
    method = "my_package.laws:Spiral"
    assert law_name(method) == method
    # A colour and a marker of its own: none a built-in law has, the same at every call.
    assert law_colour(method) not in {law.colour for law in LAWS.values()}
    assert law_marker(method) not in {law.marker for law in LAWS.values()}
    assert (law_colour(method), law_marker(method)) == (law_colour("my_package.laws:Spiral"),
                                                        law_marker("my_package.laws:Spiral"))
    np.testing.assert_allclose(law_rgb(method), matplotlib.colors.to_rgb(law_colour(method)))
    # Different laws spread over the free colours.
    assert len({law_colour(f"package.laws:Law{i}") for i in range(40)}) >= 6


def _string_constants(tree: ast.AST) -> set[str]:
    return {node.value for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str)}


def _per_law_styles(tree: ast.AST) -> list[int]:
    """Lines of dict literals keyed by method strings whose values are strings or tuples
    (a colour, a label, a (colour, marker) pair): a second table of styles."""
    return [node.lineno for node in ast.walk(tree) if isinstance(node, ast.Dict)
            and any(isinstance(k, ast.Constant) and k.value in METHODS for k in node.keys)
            and all(isinstance(v, ast.Tuple) or (isinstance(v, ast.Constant)
                    and isinstance(v.value, str)) for v in node.values)]


def test_no_other_module_keeps_law_names_or_colours():
    # A name that is also the method string ("partitioned") may stand for the method.
    own = ({law.name for method, law in LAWS.items() if law.name != method}
           | {law.colour for law in LAWS.values()})
    folder = Path(style.__file__).parent
    for path in sorted(folder.glob("*.py")):
        if path.name == "style.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        constants = _string_constants(tree)
        assert not constants & own, path.name
        assert not {c for c in constants if c.startswith("tab:")}, path.name
        assert not _per_law_styles(tree), path.name


def test_figure_lines_are_named_and_coloured_from_the_table(tmp_path, monkeypatch):
    rows = [{"task": "optical-axis-rotation", "method": method, "amount": amount,
             "time_to_convergence_s": 1.0 + amount / 90, "max_feature_excursion_px": 400.0}
            for method in ("pbvs", "deguchi", "my.law:X") for amount in (0.0, 90.0)]
    shown = []

    def keep(figure, stem, **kwargs):
        shown.append([(line.get_label(), line.get_color(), line.get_marker())
                      for line in figure.axes[0].get_lines()
                      if not line.get_label().startswith("_")])
        return style.save_figure(figure, stem, **kwargs)

    monkeypatch.setattr(figures, "save_figure", keep)
    figures.task_figure(rows, "optical-axis-rotation", ["pbvs", "deguchi", "my.law:X"],
                        tmp_path / "fig2")
    assert shown == [[("PBVS", "#1f77b4", "o"), ("Deguchi", "#2ca02c", "^"),
                      ("my.law:X", law_colour("my.law:X"), law_marker("my.law:X"))]]


def test_save_figure_writes_the_same_bytes_atomically(tmp_path):
    def draw():
        figure, axis = plt.subplots()
        axis.plot([0, 1], [1, 0], color=law_colour("ibvs"), label=law_name("ibvs"))
        axis.legend()
        return figure

    figure = draw()
    first = style.save_figure(figure, tmp_path / "a" / "plot")
    assert figure.number not in plt.get_fignums()  # closed
    second = style.save_figure(draw(), tmp_path / "b" / "plot")
    assert [p.name for p in first] == ["plot.png", "plot.svg"]
    for one, other in zip(first, second, strict=True):
        assert one.read_bytes() == other.read_bytes()
    assert law_colour("ibvs") in first[1].read_text()
    assert not [p for p in tmp_path.rglob("*") if p.name.startswith(".")]


def test_a_count_of_one_is_singular():
    assert [style.counted(n, "law") for n in (0, 1, 2)] == ["0 laws", "1 law", "2 laws"]
    assert style.counted(1, "starting pose") == "1 starting pose"
