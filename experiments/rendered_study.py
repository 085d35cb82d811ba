"""The default rendered-camera study: every law from two starts of each task, seen by the
analytic camera and by the rendered one (Drake's VTK renderer and a dot tracker), both at
30 frames per second, on Dask (drake_vs/studies/rendered.py lists the cameras and starts).

Run:  python experiments/rendered_study.py [--out results] [--scheduler ADDRESS]
      [--workers N] [--set YAML]

Writes results/rendered/runs.csv, REPORT.md and figures/rendered.{png,svg}.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    # Small batches: a rendered run takes seconds, not tens of milliseconds.
    sys.exit(main(["study", "--set", "{rendered: {}, dask: {batch_size: 2}}", *sys.argv[1:]]))
