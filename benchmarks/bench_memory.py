"""Memory per run: a process's growth over many consecutive runs.

Run:  python benchmarks/bench_memory.py [--runs 1000] [--law shortest-path] [--arm]

pydrake never frees a diagram of Python systems (about 650 kB each); ``run`` builds a loop
once per loop configuration and runs every start through it, so a process's memory must
stay flat however many runs it makes. This runs ``--runs`` consecutive ``run_task`` calls
over a cycle of starts (after a warm-up that builds the loop and fills the allocator) and
reports the growth of the resident set per run. Target: under 50 kB per run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from drake_vs import run_task

ARM_SCENE = "experiments/arm_scene.yaml"


def resident_kb() -> int:
    """This process's resident set size, kB (Linux)."""
    with open("/proc/self/status", encoding="ascii") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS in /proc/self/status")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--warmup", type=int, default=50)
    parser.add_argument("--law", default="shortest-path")
    parser.add_argument("--arm", action="store_true",
                        help="the camera on the PUMA 560, in the arm study's scene")
    args = parser.parse_args()
    overrides: dict = {"estimator": "true-pose"} if args.law in ("pbvs", "shortest-path") else {}
    amounts = np.linspace(5.0, 60.0, 12)
    if args.arm:
        from drake_vs.config.scenario import load_scenario

        scene = load_scenario(filename=ARM_SCENE)
        overrides |= {"arm": {}, "target": {"points_O": scene.target.points_O},
                      "X_OD": {"translation": scene.goal_pose().translation().tolist()}}

    def one(i: int) -> None:
        run_task(args.law, "general-motion", float(amounts[i % len(amounts)]), **overrides)

    for i in range(args.warmup):
        one(i)
    start_kb, start = resident_kb(), time.perf_counter()
    checkpoints = []
    for i in range(args.runs):
        one(i)
        if (i + 1) % max(args.runs // 4, 1) == 0:
            checkpoints.append((i + 1, resident_kb()))
    end_kb = resident_kb()
    per_run = (end_kb - start_kb) / args.runs
    print(f"{args.law}{' on the arm' if args.arm else ''}: {args.runs} runs after "
          f"{args.warmup} warm-up runs, {1e3 * (time.perf_counter() - start) / args.runs:.1f}"
          f" ms per run")
    print("  resident set: " + ", ".join(f"{kb / 1024:.1f} MB after {n}"
                                         for n, kb in [(0, start_kb), *checkpoints]))
    print(f"  growth: {per_run:.2f} kB per run (target < 50): "
          + ("met" if per_run < 50 else "NOT met"))


if __name__ == "__main__":
    main()
