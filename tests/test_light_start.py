"""``drake-vs --help``, each command's ``--help`` and ``--version`` answer without loading the
heavy libraries (docs/command-line.md); a command loads what it needs."""

import argparse
import importlib.metadata
import json
import os
import subprocess
import sys

import pytest

from drake_vs.cli import parser

HEAVY = ("pydrake", "numba", "scipy", "dask", "distributed", "matplotlib")

# Runs the command line in a fresh interpreter, then prints which heavy modules it loaded.
PROBE = """
import json, sys
from drake_vs.cli import main
try:
    status = main(json.loads(sys.argv[1]))
except SystemExit as exit:
    status = exit.code
loaded = sorted({name.split(".")[0] for name in sys.modules} & set(json.loads(sys.argv[2])))
print(json.dumps({"status": status, "loaded": loaded}), file=sys.stderr)
"""


def probe(*argv: str) -> tuple[dict, str]:
    """(the exit status and heavy modules loaded, stdout) of ``drake-vs argv…``."""
    result = subprocess.run([sys.executable, "-c", PROBE, json.dumps(argv), json.dumps(HEAVY)],
                            capture_output=True, text=True, timeout=600, check=False,
                            env={**os.environ, "COLUMNS": "1000"})  # help lines unwrapped
    return json.loads(result.stderr.strip().splitlines()[-1]), result.stdout


def commands() -> list[str]:
    """Every subcommand's name, as the parser knows them."""
    (subparsers,) = [action for action in parser()._actions
                     if isinstance(action, argparse._SubParsersAction)]
    return list(subparsers.choices)


def test_every_command_is_probed():
    assert set(commands()) >= {"run", "diagrams", "reproduce", "experiment", "plot", "replay",
                               "study", "laws", "showcase"}


@pytest.mark.parametrize("argv", [["--help"], ["--version"]]
                         + [[command, "--help"] for command in commands()],
                         ids=" ".join)
def test_help_and_version_load_no_heavy_library(argv):
    outcome, stdout = probe(*argv)
    assert outcome == {"status": 0, "loaded": []}
    if argv == ["--version"]:
        python = ".".join(str(part) for part in sys.version_info[:3])
        assert stdout.strip() == (f"drake-vs {importlib.metadata.version('drake-vs')} "
                                  f"(drake {importlib.metadata.version('drake')}, "
                                  f"Python {python})")
    else:
        assert "usage: drake-vs" in stdout


def test_the_help_still_names_the_laws_tasks_and_experiments():
    from drake_vs.config.tasks import TASKS
    from drake_vs.loop.methods import METHODS

    _, run_help = probe("run", "--help")
    _, experiment_help = probe("experiment", "--help")
    assert all(name in run_help for name in [*METHODS, *TASKS])
    assert "fig2_optical_axis_rotation" in experiment_help


def test_a_command_loads_what_it_needs():
    outcome, stdout = probe("run", "--method", "pbvs", "--task", "optical-axis-rotation",
                            "--amount", "10", "--json")
    assert outcome["status"] == 0
    assert json.loads(stdout)["termination"] == "converged"
    assert "pydrake" in outcome["loaded"]
