"""The example package's law and estimator (examples/drake_vs_example, docs/own-law.md) and a
helper that runs ``drake-vs`` in this process, for the tests in tests/plugins/."""

import json

try:
    import drake_vs_example  # noqa: F401  (the tests need it installed)
except ImportError as error:
    raise ImportError("the example package is not installed: pip install -e "
                      "examples/drake_vs_example (test.sh does)") from error

from drake_vs import cli

# The example law by its entry-point name and by its path, and the example estimator.
LAW = "double-gain-pbvs"
LAW_PATH = "drake_vs_example.laws:DoubleGainPbvs"
ESTIMATOR = "example-fiore"
ESTIMATOR_PATH = "drake_vs_example.estimators:ExampleFiore"


def drake_vs(capsys, *argv: str) -> tuple[int, str, str]:
    """``drake-vs argv…`` run by ``drake_vs.cli.main``: (exit status, stdout, stderr)."""
    capsys.readouterr()
    status = cli.main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def run_json(capsys, *argv: str) -> dict:
    """The metrics of ``drake-vs run argv… --json``; it must succeed."""
    status, out, err = drake_vs(capsys, "run", *argv, "--json")
    assert status == 0, err
    return json.loads(out)
