"""Whether two runs' tables (``runs.csv``, ``arm_runs.csv`` of ``drake-vs reproduce``) agree.

Run:  python benchmarks/compare_tables.py BEFORE.csv AFTER.csv [--rtol 1e-9] [--atol 1e-12]

Rows are matched by their position and their configuration columns; every number must agree
within ``|a − b| <= atol + rtol·max(|a|, |b|)`` (the absolute floor is for quantities that are
zero up to round-off, such as the path deviation of a pure translation), every other cell
exactly. The run's key (which names the code's version), its wall time and the measured
speed are left out. Prints the largest relative difference per column and exits 1 on any
disagreement.
"""

import argparse
import csv
import math
import sys

IGNORED = {"key", "wall_time_s"}


def number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--atol", type=float, default=1e-12)
    args = parser.parse_args()
    with open(args.before, newline="") as a, open(args.after, newline="") as b:
        before, after = list(csv.DictReader(a)), list(csv.DictReader(b))
    if len(before) != len(after):
        sys.exit(f"the tables differ in length: {len(before)} and {len(after)} rows")
    worst: dict[str, float] = {}
    problems = []
    for index, (old, new) in enumerate(zip(before, after, strict=True)):
        for column in old:
            if column in IGNORED:
                continue
            x, y = old[column], new.get(column)
            a, b = number(x), number(y) if y is not None else None
            if a is not None and b is not None and not (math.isnan(a) and math.isnan(b)):
                scale = max(abs(a), abs(b))
                relative = abs(a - b) / scale if scale > 0.0 else 0.0
                worst[column] = max(worst.get(column, 0.0), relative)
                if abs(a - b) > args.atol + args.rtol * scale:
                    problems.append(f"row {index + 2} {column}: {x} → {y}")
            elif x != y:
                problems.append(f"row {index + 2} {column}: {x!r} → {y!r}")
    print(f"{len(before)} rows; largest relative difference per numeric column:")
    for column, value in sorted(worst.items(), key=lambda item: -item[1]):
        print(f"  {column}: {value:.3g}")
    if problems:
        print(f"{len(problems)} cells disagree:")
        print("\n".join(f"  {line}" for line in problems[:40]))
        sys.exit(1)
    print(f"every cell agrees (rtol {args.rtol:g}, atol {args.atol:g})")


if __name__ == "__main__":
    main()
