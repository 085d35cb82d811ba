"""Reproduce the paper's Fig. 5: feature-plane rotation, 0–80°.

Run:  python experiments/fig5_feature_plane_rotation.py
      [--out results] [--config STUDY.yaml] [--workers N]

Every law of the study is swept (the paper's laws in its panel, all laws in a second one);
runs already in the results folder's cache are not run again. `drake-vs reproduce` runs
every figure and writes the table and the report too.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["experiment", "fig5_feature_plane_rotation", *sys.argv[1:]]))
