"""The README's Python examples run and say what the README claims (the docs' examples are
tests/docs/test_docs_examples.py)."""

import contextlib
import io
import re
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)


def test_readme_examples_run():
    blocks = python_blocks()
    assert len(blocks) == 2
    namespaces = []
    for block in blocks:
        namespaces.append({})
        with contextlib.redirect_stdout(io.StringIO()):
            exec(compile(block, str(README), "exec"), namespaces[-1])
    assert namespaces[0]["result"].metrics.termination == "converged"
    # The own-diagram example ends at the goal, as its comment says.
    np.testing.assert_allclose(namespaces[1]["X_WC"].translation(), [0, 0, -1.5], atol=1e-3)
