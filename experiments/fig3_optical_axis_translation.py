"""Reproduce the paper's Fig. 3: optical-axis translation, −1 … +1 m.

Run:  python experiments/fig3_optical_axis_translation.py
      [--out results] [--config STUDY.yaml] [--workers N]

Every law of the study is swept (the paper's laws in its panel, all laws in a second one);
runs already in the results folder's cache are not run again. `drake-vs reproduce` runs
every figure and writes the table and the report too.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["experiment", "fig3_optical_axis_translation", *sys.argv[1:]]))
