"""Many runs: the run store and its executors (a process pool, Dask), and the studies
(the benchmark, convergence domains, robustness, the arm) with their sampling and statistics."""
