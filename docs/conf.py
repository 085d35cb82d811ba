"""Sphinx configuration of drake_vs's documentation (build: see docs/index.md)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

project = "drake_vs"
author = "the drake_vs developers"
copyright = "2026, the drake_vs developers"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    # MathJax bundled into the built site (_static/mathjax), not loaded from a CDN: the
    # formulas show on a machine without a network.
    "sphinx-mathjax-offline",
    "sphinxarg.ext",
    "drake_vs_docs",
    "tutorial_figures",
]
source_suffix = {".md": "markdown"}
exclude_patterns = ["_build", "_generated"]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

html_theme = "furo"
html_title = "drake_vs"

autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
napoleon_google_docstring = True
napoleon_numpy_docstring = False

# Strict: every reference must resolve, except to the libraries this project builds on,
# whose inventories the build does not fetch.
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(pydrake|numpy|np|matplotlib|dask|distributed|scipy|psutil|tqdm)(\..*)?"),
    (r"py:.*", r"(pathlib|collections|typing|argparse|concurrent|multiprocessing|io|importlib)"
               r"\..*"),
    (r"py:.*", r"(Path|Any|Callable|Iterable|Iterator|Sequence|Mapping|NDArray|ndarray)"),
    # pydrake's types by their short names, where a module imports them for its annotations
    # only (it loads pydrake where it is used, so that the command line starts light).
    (r"py:class", r"(LeafSystem|RigidTransform|InputPort|OutputPort|DiagramBuilder)"),
]
