"""The paper's claim on a redundant arm with dynamics: every law from five starts of each
task with the camera on the PUMA 560 and on the Franka Emika Panda, kinematic and with
dynamics, without and with a joint-limit task in the null space, on Dask
(drake_vs/studies/redundant_arm.py lists the arms).

Run:  python experiments/arm_redundancy_study.py [--out results] [--scheduler ADDRESS]
      [--workers N] [--set YAML]

Writes results/redundancy/runs.csv, REPORT.md and figures/redundancy.{png,svg}.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["study", "--set", "{redundancy: {}}", *sys.argv[1:]]))
