"""Reproduce the paper's Fig. 2: optical-axis rotation, 0–180° (docs/tasks.md).

Run:  python experiments/fig2_optical_axis_rotation.py
      [--out results] [--config STUDY.yaml] [--workers N]

Every law of the study is swept (the paper's laws in its panel, all laws in a second one);
runs already in the results folder's cache are not run again. `drake-vs reproduce` runs
every figure and writes the table and the report too.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["experiment", "fig2_optical_axis_rotation", *sys.argv[1:]]))
