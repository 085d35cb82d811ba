"""Reproduce the paper's Fig. 7: image trajectories of general motion for PBVS, Deguchi and the
shortest-path law.

Run:  python experiments/fig7_general_motion_trajectories.py
      [--out results] [--config STUDY.yaml] [--workers N]

Every law of the study is swept (the paper's laws in its panel, all laws in a second one);
runs already in the results folder's cache are not run again. `drake-vs reproduce` runs
every figure and writes the table and the report too.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["experiment", "fig7_general_motion_trajectories", *sys.argv[1:]]))
