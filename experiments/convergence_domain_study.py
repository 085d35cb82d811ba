"""The default convergence-domain study: 1,500 random starting poses × every law (10,500 runs)
on Dask, with the finite image plane (drake_vs/studies/sampling.py documents the distribution).

Run:  python experiments/convergence_domain_study.py [--out results] [--scheduler ADDRESS]
      [--workers N] [--set YAML]

Writes results/domain/runs.csv, REPORT.md (success rates with 95 % intervals, distributions
of time to convergence and path length ratio, failure reasons) and figures/ (success maps
over rotation angle × distance). Runs already in results/domain/cache are not run again.
"""

import sys

from drake_vs.cli import main

if __name__ == "__main__":
    sys.exit(main(["study", "--set", "{domain: {}}", *sys.argv[1:]]))
