"""The one table of law names and colours, and the style every figure is written in.

Every figure, report and replay names and colours a law from ``LAWS``, read from each law's
``LawInfo`` (drake_vs.registry): its name as the reports print it, its colour (matplotlib's
Tableau palette, as hex, so the Meshcat replay shows the same colour as the figures) and its
line marker. A law from outside the package (one named by ``package.module:Name``, or
installed under a short name) is shown as its own ``law_info`` declares, if it has one; what
it leaves out, under its method string, in a colour and marker of its own: the ones its name
hashes to among those no built-in law uses, the same in every figure and on every machine.
"""

import dataclasses as dc
import html
import io
import re
import zlib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt

from drake_vs import registry
from drake_vs.files import write_bytes_atomically
from drake_vs.loop.methods import law_info_of


@dc.dataclass(frozen=True)
class LawStyle:
    """How a law is shown."""

    name: str  # in legends, titles and report tables
    colour: str  # "#rrggbb"
    marker: str  # matplotlib marker of its points in the sweep figures


# Each built-in law's style, as its LawInfo declares it (drake_vs.registry), for reading.
LAWS = {name: LawStyle(info.title, info.colour, info.marker)
        for name, info in ((name, registry.law_info(name)) for name in registry.BUILT_IN_LAWS)}
# For laws outside LAWS: matplotlib's Tableau colours that LAWS leaves free, then darker
# tones, and markers that LAWS does not use.
OTHER_LAW_COLOURS = ("#e377c2", "#bcbd22", "#17becf", "#000000", "#393b79", "#637939",
                     "#8c6d31", "#843c39", "#7b4173")
OTHER_LAW_MARKERS = ("*", "h", "p", "X", "d", "<", ">")


def _other(method: str, choices: tuple[str, ...]) -> str:
    return choices[zlib.crc32(method.encode()) % len(choices)]

# matplotlib settings for every figure written: SVG element ids from a fixed salt, so the
# same figure is the same bytes on every run.
FIGURE_RC = {"svg.hashsalt": "drake-vs"}


def law_name(method: str) -> str:
    """The law's name as reports print it: its declared title (drake_vs.loop.methods.law_info_of),
    else its method string."""
    info = law_info_of(method)
    return info.title if info is not None else method


def figure_text(text: str) -> str:
    """``text`` as a figure prints it literally: each ``$`` escaped, so that matplotlib shows
    a dollar sign rather than reading mathtext (which can fail to parse)."""
    return str(text).replace("$", r"\$")


def law_label(method: str) -> str:
    """The law's name as a figure prints it (``figure_text`` of ``law_name``)."""
    return figure_text(law_name(method))


# Characters Markdown reads as markup (CommonMark escapes any ASCII punctuation).
_MARKDOWN_MARKUP = re.compile(r"([\\`*_\[\]|#!~])")


def markdown_text(text: str) -> str:
    """``text`` shown literally in a Markdown line or table cell: ``& < >`` as HTML entities
    (no raw HTML reaches the page), Markdown's markup characters backslash-escaped, line
    breaks as spaces."""
    escaped = html.escape(" ".join(str(text).splitlines()), quote=False)
    return _MARKDOWN_MARKUP.sub(r"\\\1", escaped)


def law_cell(method: str) -> str:
    """The law's name in a Markdown report (``markdown_text`` of ``law_name``)."""
    return markdown_text(law_name(method))


def law_colour(method: str) -> str:
    """The law's colour, "#rrggbb"."""
    info = law_info_of(method)
    return info.colour if info is not None and info.colour else _other(method,
                                                                      OTHER_LAW_COLOURS)


def law_marker(method: str) -> str:
    """The law's marker in the sweep figures."""
    info = law_info_of(method)
    return info.marker if info is not None and info.marker else _other(method,
                                                                      OTHER_LAW_MARKERS)


def law_rgb(method: str) -> tuple[float, float, float]:
    """The law's colour as (red, green, blue) in [0, 1], for Meshcat's ``Rgba``."""
    return hex_rgb(law_colour(method))


def hex_rgb(colour: str) -> tuple[float, float, float]:
    """"#rrggbb" as (red, green, blue) in [0, 1]."""
    return tuple(int(colour[i:i + 2], 16) / 255 for i in (1, 3, 5))


def save_figure(figure, stem: Path, *, dpi: int = 120) -> list[Path]:
    """Write ``stem``.png and ``stem``.svg atomically, close the figure; the two paths."""
    paths = []
    with matplotlib.rc_context(FIGURE_RC):
        # Lay out and measure once for both files: the tight bounding box, padded as
        # bbox_inches="tight" pads it, and the layout then frozen (each would redraw).
        figure.set_dpi(dpi)
        figure.canvas.draw()
        bbox = figure.get_tightbbox(figure.canvas.get_renderer()).padded(
            matplotlib.rcParams["savefig.pad_inches"])
        figure.set_layout_engine("none")
        for suffix in (".png", ".svg"):
            buffer = io.BytesIO()
            figure.savefig(buffer, format=suffix[1:], dpi=dpi, bbox_inches=bbox,
                           metadata={"Date": None} if suffix == ".svg" else None)
            path = Path(stem).with_suffix(suffix)
            write_bytes_atomically(path, buffer.getvalue())
            paths.append(path)
    plt.close(figure)
    return paths


def counted(number: int, noun: str) -> str:
    """"1 law", "3 laws": a count and its noun (a regular plural)."""
    return f"{number} {noun}" + ("" if number == 1 else "s")


def conditions_and_figures(what: str, conditions: list, figures: list[Path]) -> list[str]:
    """A condition study's report's last lines: each condition's Scenario fields (under the
    heading ``what``, e.g. "Cameras"), then links to its PNG figures."""
    lines = ["", f"{what} (Scenario fields over the set-up):", ""]
    lines += [f"- {markdown_text(c.label)}: {markdown_text(c.overrides or '{}')}"
              for c in conditions]
    return lines + ["", "## Figures", ""] + [f"- [{p.name}](figures/{p.name})"
                                            for p in figures if p.suffix == ".png"] + [""]
