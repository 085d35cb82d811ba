"""The default robustness study: every law from the benchmark's starting poses under pixel
noise, frame rates, latency, calibration errors and a wrong goal-distance estimate, on Dask
(drake_vs/studies/robustness.py lists the conditions).

Run:  python experiments/robustness_study.py [--out results] [--scheduler ADDRESS]
      [--workers N] [--set YAML]

Writes results/robustness/runs.csv, REPORT.md and figures/robustness.{png,svg}.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["study", "--set", "{robustness: {}}", *sys.argv[1:]]))
