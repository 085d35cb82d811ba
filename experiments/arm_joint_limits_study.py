"""The paper's motivation, measured: every law with the camera on a PUMA 560.

Run:  python experiments/arm_joint_limits_study.py
      [--out results] [--config STUDY.yaml] [--workers N] [--set YAML]

Every law on the benchmark's task sweeps and on random starting poses, in the standard scene
scaled by 0.3 to fit the arm's reach; joint velocities by damped least squares, a run that
crosses a joint limit ends there. Writes results/arm_runs.csv and
results/figures/arm_joint_limits.{png,svg}; `drake-vs reproduce` also puts the table and the
verdict into REPORT.md. `--set '{arm: {arm: {mapping: dik}}}'` enforces the limits with
Drake's differential IK instead.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["experiment", "arm_joint_limits", *sys.argv[1:]]))
