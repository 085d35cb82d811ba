"""The ``drake-vs`` command line: a thin front end over the library (docs/command-line.md)."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import TYPE_CHECKING

# Only light modules here: ``--help`` and ``--version`` answer without loading pydrake,
# numba, scipy, Dask or matplotlib; each command imports what it needs.
from drake_vs.errors import ConfigError, RenderError, raised_while_interrupted
from drake_vs.methods import METHODS
from drake_vs.presentation.experiments import EXPERIMENTS
from drake_vs.tasks import TASKS

if TYPE_CHECKING:
    from drake_vs.config import Scenario
    from drake_vs.simulate import RunResult
    from drake_vs.studies.benchmark import Study


def _version() -> str:
    try:
        return f"drake-vs {version('drake-vs')}"
    except PackageNotFoundError:  # run from a source tree that is not installed
        return "drake-vs (not installed)"


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``drake-vs: error: …`` and exit status 2."""

    def error(self, message: str) -> None:
        self.exit(2, f"drake-vs: error: {message}\n")


def parser() -> argparse.ArgumentParser:
    """The ``drake-vs`` argument parser (its help texts are docs/command-line.md)."""
    parser = _Parser(prog="drake-vs", description=__doc__)
    parser.add_argument("--version", action="version", version=_version())
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run_parser = commands.add_parser("run", help="run one law on one task, print the metrics")
    run_parser.add_argument("--method", required=True, help=f"one of: {', '.join(METHODS)}, "
                            "an installed law (drake-vs laws), or package.module:Name")
    run_parser.add_argument("--task", required=True, help=f"one of: {', '.join(TASKS)}")
    run_parser.add_argument("--amount", required=True, type=float,
                            help="the task's amount, degrees or metres (docs/tasks.md)")
    run_parser.add_argument("--estimator", default=None,
                            help="pose estimator: auto (the law's default: drake-vs laws), "
                            "true, fiore, homography, none, an installed estimator, or "
                            "package.module:Name")
    run_parser.add_argument("--config", type=Path, help="a YAML file of Scenario fields")
    run_parser.add_argument("--set", dest="overrides", action="append", default=[],
                            metavar="YAML", help="YAML text of Scenario fields, e.g. "
                            "'{gain: 2.0}'; applied after --config, in order")
    run_parser.add_argument("--json", action="store_true", help="print one JSON object")

    diagrams = commands.add_parser("diagrams", help="render each method's diagram to SVG")
    diagrams.add_argument("--out", type=Path, default=Path("diagrams"),
                          help="folder for <method>.svg (default: ./diagrams)")
    diagrams.add_argument("--check", action="store_true",
                          help="write nothing; exit 1 if any SVG is missing or out of date")

    reproduce = commands.add_parser(
        "reproduce", help="every law on every task: the table, the paper's figures, REPORT.md")
    experiment = commands.add_parser("experiment", help="one of the paper's figures")
    experiment.add_argument("name", help="one of: " + ", ".join(EXPERIMENTS))
    for sub in (reproduce, experiment):
        sub.add_argument("--config", type=Path, help="a YAML file of Study fields")
        sub.add_argument("--set", dest="overrides", action="append", default=[],
                         metavar="YAML", help="YAML text of Study fields, after --config")
        sub.add_argument("--out", type=Path, default=Path("results"),
                         help="results folder (default: ./results)")
        sub.add_argument("--workers", type=int, default=None,
                         help="worker processes (default: the study's, 0 = one per core)")

    plot = commands.add_parser("plot", help="the plots of one run, as PNG and SVG")
    replay = commands.add_parser("replay", help="a 3-D replay of runs as one HTML file")
    for sub, method_help in ((plot, "the law"), (replay, "the law(s): repeat, or a comma "
                                                        "list, to show several side by side")):
        sub.add_argument("--method", required=True, action="append", help=method_help)
        sub.add_argument("--task", required=True, help=f"one of: {', '.join(TASKS)}")
        sub.add_argument("--amount", required=True, type=float, help="the task's amount")
        sub.add_argument("--config", type=Path, help="a YAML file of Scenario fields")
        sub.add_argument("--set", dest="overrides", action="append", default=[],
                         metavar="YAML", help="YAML text of Scenario fields")
    plot.add_argument("--view-times", type=_times, default=None, metavar="T1,T2,...",
                      help="for a rendered camera: the times (s) of its views, comma "
                      "separated (default: four, from the start to the end)")
    plot.add_argument("--out", type=Path, default=Path("plots"),
                      help="folder for the figures (default: ./plots)")
    replay.add_argument("--html", type=Path, required=True, help="the HTML file to write")

    study = commands.add_parser(
        "study", help="convergence-domain, robustness and rendered-camera studies on Dask")
    study.add_argument("--config", type=Path, help="a YAML file of StudyFile fields "
                       "(domain:, robustness:, rendered:, dask:)")
    study.add_argument("--set", dest="overrides", action="append", default=[],
                       metavar="YAML", help="YAML text of StudyFile fields, after --config")
    study.add_argument("--scheduler", default=None,
                       help="a Dask scheduler address; default: a LocalCluster here")
    study.add_argument("--workers", type=int, default=None,
                       help="LocalCluster worker processes (0 = one per core)")
    study.add_argument("--out", type=Path, default=Path("results"),
                       help="results folder (default: ./results)")

    commands.add_parser("laws", help="every law, built-in and installed, with its inputs "
                        "and estimators; and every estimator")

    showcase = commands.add_parser(
        "showcase", help="both laws on every task, as a table, and the diagrams"
    )
    showcase.add_argument("--out", type=Path, default=Path("diagrams"),
                          help="folder for the diagram SVGs (default: ./diagrams)")
    return parser


def _scenario(args: argparse.Namespace, method: str | None = None) -> Scenario:
    from drake_vs.config import Scenario, load_scenario, scenario_with

    scenario = load_scenario(filename=args.config) if args.config else Scenario()
    for text in args.overrides:
        scenario = load_scenario(data=text, defaults=scenario)
    estimator = getattr(args, "estimator", None)
    chosen = {"estimator": estimator} if estimator is not None else {}
    scenario = scenario_with(scenario, method=method or args.method, task=args.task,
                             amount=args.amount, **chosen)
    scenario.validate()
    return scenario


def _methods(args: argparse.Namespace) -> list[str]:
    return [name for entry in args.method for name in entry.split(",") if name]


def _times(text: str) -> list[float]:
    """Comma-separated finite times, s, for ``--view-times``."""
    try:
        times = [float(part) for part in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma list of times: {text!r}") from None
    if not all(math.isfinite(time) and time >= 0 for time in times):
        raise argparse.ArgumentTypeError(f"times must be finite and >= 0: {text!r}")
    return times


def _command_plot(args: argparse.Namespace) -> int:
    from drake_vs.presentation.plots import write_plots
    from drake_vs.simulate import run

    methods = _methods(args)
    if len(methods) != 1:
        raise ConfigError("plot takes one --method")
    scenario = _scenario(args, methods[0])
    if args.out.exists() and not args.out.is_dir():
        raise ConfigError(f"--out {args.out} is not a folder")
    args.out.mkdir(parents=True, exist_ok=True)  # fail before simulating
    result = run(scenario=scenario)
    for path in write_plots(result, args.out, view_times=args.view_times):
        print(path)
    return 0


def _command_replay(args: argparse.Namespace) -> int:
    from drake_vs.files import check_output_path
    from drake_vs.presentation.replay import write_replay
    from drake_vs.simulate import run

    methods = _methods(args)
    if not methods:
        raise ConfigError("replay needs at least one law (--method)")
    scenarios = [_scenario(args, method) for method in methods]
    check_output_path(args.html)  # fail before simulating
    path = write_replay(args.html, [run(scenario=s) for s in scenarios])
    print(path)
    return 0


def _format_value(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _print_result(result: RunResult) -> None:
    summary = result.summary()
    width = max(len(key) for key in summary)
    for key, value in summary.items():
        print(f"{key:{width}s} {_format_value(value)}")


def _command_run(args: argparse.Namespace) -> int:
    from drake_vs.simulate import run

    result = run(scenario=_scenario(args))
    if args.json:
        print(json.dumps(result.summary(), allow_nan=False))
    else:
        _print_result(result)
    return 0


def _command_diagrams(args: argparse.Namespace) -> int:
    from drake_vs.presentation.render import stale_method_diagrams, write_method_diagrams

    if args.check:
        stale = stale_method_diagrams(args.out)
        for method in stale:
            print(f"{args.out / (method + '.svg')} is missing or out of date "
                  "(run: drake-vs diagrams)")
        return 1 if stale else 0
    written = write_method_diagrams(args.out)
    for path in written:
        print(path)
    if not written:
        print(f"{args.out}: every diagram is current")
    return 0


def _command_laws(args: argparse.Namespace) -> int:
    from drake_vs.presentation.law_list import laws_text

    print(laws_text())
    return 0


def _command_showcase(args: argparse.Namespace) -> int:
    from drake_vs.config import scenario_with
    from drake_vs.presentation.law_gallery import SHOWCASE_AMOUNTS
    from drake_vs.presentation.render import write_method_diagrams
    from drake_vs.simulate import run

    columns = ("time_to_convergence_s", "max_feature_excursion_px", "max_camera_excursion_m",
               "max_camera_rotation_deg", "max_path_deviation_m", "termination")
    print(f"{'task':26s} {'amount':>7s} {'method':14s} " + " ".join(f"{c:>24s}" for c in columns))
    for task, amount in SHOWCASE_AMOUNTS.items():
        for method in METHODS:
            result = run(scenario=scenario_with(method=method, task=task, amount=amount))
            summary = result.summary()
            cells = " ".join(f"{_format_value(summary[c]):>24s}" for c in columns)
            print(f"{task:26s} {amount:7g} {method:14s} {cells}")
    for path in write_method_diagrams(args.out):
        print(f"diagram: {path}")
    return 0


def _study(args: argparse.Namespace) -> Study:
    from drake_vs.studies.benchmark import load_study

    study = load_study(filename=args.config, data=args.overrides)
    if args.workers is not None:
        study.workers = args.workers
    study.validate()
    return study


def _command_reproduce(args: argparse.Namespace) -> int:
    from drake_vs.presentation.reproduce import reproduce

    outputs = reproduce(_study(args), args.out)
    print(f"table:  {outputs.table} ({len(outputs.results.rows)} runs, "
          f"{outputs.results.ran} simulated now)")
    print(f"report: {outputs.report}")
    for path in outputs.figures:
        print(f"figure: {path}")
    return 0


def _command_experiment(args: argparse.Namespace) -> int:
    if args.name not in EXPERIMENTS:
        raise ConfigError(f"unknown experiment {args.name!r}; choose one of: "
                          + ", ".join(EXPERIMENTS))
    from drake_vs.presentation.reproduce import experiment

    for path in experiment(_study(args), args.name, args.out):
        print(f"figure: {path}")
    return 0


def _command_study(args: argparse.Namespace) -> int:
    from drake_vs.presentation.study_reports import run_studies
    from drake_vs.studies.study_file import load_study_file

    study = load_study_file(filename=args.config, data=args.overrides)
    if args.scheduler is not None:
        study.dask.scheduler = args.scheduler
    if args.workers is not None:
        study.dask.workers = args.workers
    for path in run_studies(study, args.out):
        print(path)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (2 for bad input, 130 for Ctrl-C)."""
    try:
        args = parser().parse_args(argv)
        command = {"run": _command_run, "diagrams": _command_diagrams,
                   "showcase": _command_showcase, "reproduce": _command_reproduce,
                   "experiment": _command_experiment, "study": _command_study,
                   "plot": _command_plot, "replay": _command_replay,
                   "laws": _command_laws}[args.command]
        try:
            return command(args)
        except Exception as error:
            if raised_while_interrupted(error):  # e.g. a clean-up that failed after Ctrl-C
                raise KeyboardInterrupt from None
            if isinstance(error, BrokenPipeError):  # the reader has gone (drake-vs laws | head)
                os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
                return 1
            if isinstance(error, ConfigError | RenderError | OSError):
                print(f"drake-vs: error: {error}", file=sys.stderr)
                return 2
            raise
    except KeyboardInterrupt:  # every file is written atomically: nothing is half-written
        import signal

        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C while this ends
        print("drake-vs: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
