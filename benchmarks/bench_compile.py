"""What the compiled kernels cost a new process: the first run of every law with an empty
numba cache (everything compiled), then again with that cache (everything loaded).

Run:  python benchmarks/bench_compile.py

Each measurement is a fresh Python process with ``NUMBA_CACHE_DIR`` set to a temporary
folder, so the package's own cache in ``__pycache__`` is neither used nor touched.
"""

import os
import subprocess
import sys
import tempfile

FIRST_RUNS = """
import time
start = time.perf_counter()
from drake_vs import run_task
imported = time.perf_counter()
for law in ["pbvs", "shortest-path", "hybrid", "deguchi", "ibvs", "2.5d", "partitioned"]:
    run_task(law, "general-motion", 30.0)
print(f"{imported - start:.1f} {time.perf_counter() - imported:.1f}")
"""


def main() -> None:
    with tempfile.TemporaryDirectory() as cache:
        environment = {**os.environ, "NUMBA_CACHE_DIR": cache}
        print("| numba cache | import s | first run of each of the 7 laws, s |")
        print("|---|---|---|")
        for label in ("empty (compiles)", "filled (loads)"):
            output = subprocess.run([sys.executable, "-c", FIRST_RUNS], env=environment,
                                    capture_output=True, text=True, check=True).stdout
            imported, runs = output.split()
            print(f"| {label} | {imported} | {runs} |")


if __name__ == "__main__":
    main()
