"""Optical-axis rotation sweep (the paper's Fig. 2 task) for the laws built so far.

Run:  python experiments/optical_axis_rotation.py [--step 5]

Prints, per amount, the time to convergence and the maximum feature excursion of each law.
Under a pure optical-axis rotation PBVS and the shortest-path law give the same trajectory
(SPEC §7, finding 1), so their columns agree; the figure itself comes with the benchmark.
"""

import argparse

import numpy as np

from drake_vs import run_task
from drake_vs.methods import METHODS
from drake_vs.tasks import TASKS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=5.0, help="amount step, degrees")
    args = parser.parse_args()
    amounts = np.arange(0.0, 180.0 + args.step / 2, args.step)
    spec = TASKS["optical-axis-rotation"]
    print(f"optical-axis-rotation, {spec.description}")
    print(f"{'amount deg':>10s} " + " ".join(f"{m + ' t_conv s':>24s} {'excursion px':>12s}"
                                          for m in METHODS))
    for amount in amounts:
        cells = []
        for method in METHODS:
            metrics = run_task(method, "optical-axis-rotation", float(amount)).metrics
            t_conv = metrics.time_to_convergence_s
            cells.append(f"{'never' if t_conv is None else f'{t_conv:.4f}':>24s} "
                         f"{metrics.max_feature_excursion_px:12.1f}")
        print(f"{amount:10g} " + " ".join(cells))


if __name__ == "__main__":
    main()
