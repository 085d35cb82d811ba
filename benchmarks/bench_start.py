"""How fast the command line answers ``--help`` and ``--version``, cold and warm, beside what
loading the simulating code costs (what every ``--help`` paid before the light start).

Run:  python benchmarks/bench_start.py [--repeats 7]

Each measurement is a fresh process. Cold: its own empty bytecode cache
(``PYTHONPYCACHEPREFIX`` in a new temporary folder), so every module is compiled from source;
warm: a cache that earlier runs filled. The rows alternate within each repeat, so a drift in
the machine's speed touches them alike; the table gives medians, seconds.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DRAKE_VS = str(Path(sys.executable).with_name("drake-vs"))
COMMANDS = {
    "drake-vs --help": [DRAKE_VS, "--help"],
    "drake-vs --version": [DRAKE_VS, "--version"],
    "drake-vs run --help": [DRAKE_VS, "run", "--help"],
    "import drake_vs.simulation.simulate (the simulating code)": [
        sys.executable, "-c", "import drake_vs.simulation.simulate"],
}


def seconds(command: list[str], cache: str) -> float:
    environment = {**os.environ, "PYTHONPYCACHEPREFIX": cache}
    environment.pop("PYTHONDONTWRITEBYTECODE", None)  # set on some machines: cache nothing
    start = time.perf_counter()
    subprocess.run(command, env=environment, stdout=subprocess.DEVNULL, check=True)
    return time.perf_counter() - start


def main() -> None:
    arguments = argparse.ArgumentParser(description=__doc__)
    arguments.add_argument("--repeats", type=int, default=7)
    repeats = arguments.parse_args().repeats
    cold = {name: [] for name in COMMANDS}
    warm = {name: [] for name in COMMANDS}
    with tempfile.TemporaryDirectory() as warm_cache:
        for command in COMMANDS.values():  # fill the warm cache
            seconds(command, warm_cache)
        for _ in range(repeats):
            for name, command in COMMANDS.items():
                with tempfile.TemporaryDirectory() as empty:
                    cold[name].append(seconds(command, empty))
                warm[name].append(seconds(command, warm_cache))
    print(f"| command | cold, s | warm, s |   ({repeats} paired repeats, medians)")
    print("|---|---|---|")
    for name in COMMANDS:
        print(f"| {name} | {statistics.median(cold[name]):.2f} | "
              f"{statistics.median(warm[name]):.2f} |")


if __name__ == "__main__":
    main()
