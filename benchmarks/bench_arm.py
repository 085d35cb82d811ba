"""Speed of the arm loop: one run on the PUMA 560 against the free camera, and the
arm study's wall time.

Run:  python benchmarks/bench_arm.py [--repeats 5] [--study] [--workers 2]

Per law and task (in the arm study's scene, scaled by 0.3), the median wall time of
``run_task`` with the free camera, with the arm under damped least squares and under Drake's
differential IK, their ratio, the integrator's steps and derivative evaluations, and µs per
derivative evaluation. ``--study`` also times the default arm study from an empty cache
(every law on the five sweeps and 300 random poses).
"""

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from drake_vs import run_task
from drake_vs.config.scenario import Scenario
from drake_vs.studies.arm import ArmStudy, run_arm_study, scaled_scene
from drake_vs.studies.benchmark import Study

CASES = [
    ("pbvs", "optical-axis-rotation", 120.0),
    ("shortest-path", "general-motion", 60.0),
    ("ibvs", "feature-plane-rotation", 40.0),
    ("partitioned", "y-axis-rotation", 30.0),
    ("2.5d", "optical-axis-translation", -0.3),
]


def median_run(repeats: int, method: str, task: str, amount: float, **overrides):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = run_task(method, task, amount, **overrides)
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def micro_benchmark(calls: int = 2000) -> None:
    """µs per call of what the arm adds to a derivative evaluation."""
    import numpy as np

    from drake_vs.arm.kinematics import ArmKinematics
    from drake_vs.arm.setup import place_arm
    from drake_vs.config.arm import ArmConfig

    X_WD = scaled_scene(Scenario(), 0.3).goal_pose()
    setup = place_arm(ArmConfig(), X_WD=X_WD)
    q = setup.q_goal + 0.1
    V_C = np.array([0.05, -0.02, 0.03, 0.2, -0.1, 0.3])
    dls = ArmKinematics(model=setup.model, q_initial=q)
    dik = ArmKinematics(model=setup.model, q_initial=q, mapping="dik")
    for name, function in (
        ("forward kinematics X_WC", lambda: setup.model.X_WC(q)),
        ("camera Jacobian", lambda: setup.model.camera_jacobian(q)),
        ("q̇ by DLS (Jacobian + SVD)", lambda: dls.joint_velocities(q, V_C)),
        ("q̇ by differential IK", lambda: dik.joint_velocities(q, V_C)),
    ):
        function()
        start = time.perf_counter()
        for _ in range(calls):
            function()
        print(f"{name:28s} {1e6 * (time.perf_counter() - start) / calls:7.1f} µs")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--study", action="store_true")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--estimator", default="auto",
                        help="the pose estimator of the pose-based laws (auto: Fiore's)")
    args = parser.parse_args()
    micro_benchmark()
    scene = scaled_scene(Scenario(), 0.3)
    common = {"target": {"points_O": scene.target.points_O},
              "X_OD": {"translation": scene.goal_pose().translation().tolist()},
              "estimator": args.estimator}
    print(f"{'law':14s} {'task':26s} {'free ms':>8s} {'DLS ms':>8s} {'ratio':>6s} "
          f"{'DIK ms':>8s} {'ratio':>6s}  steps/evals (free, DLS, DIK)  end")
    for method, task, amount in CASES:
        overrides = dict(common)
        if args.estimator == "true-pose" and method in ("ibvs", "partitioned", "2.5d"):
            overrides["estimator"] = "auto"  # laws without a "true-pose" variant
        common_here, common = common, overrides
        run_task(method, task, amount, **common)  # warm up imports and caches
        free_s, free = median_run(args.repeats, method, task, amount, **common)
        dls_s, dls = median_run(args.repeats, method, task, amount, arm={}, **common)
        dik_s, dik = median_run(args.repeats, method, task, amount,
                                arm={"mapping": "dik"}, **common)
        counts = ", ".join(f"{r.integrator_steps}/{r.derivative_evaluations}"
                           for r in (free, dls, dik))
        print(f"{method:14s} {task:26s} {1e3 * free_s:8.1f} {1e3 * dls_s:8.1f} "
              f"{dls_s / free_s:6.2f} {1e3 * dik_s:8.1f} {dik_s / free_s:6.2f}  "
              f"{counts:29s} {dls.metrics.termination}/"
              f"{dik.metrics.termination}")
        common = common_here
    if args.study:
        study = Study(workers=args.workers)
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            results = run_arm_study(ArmStudy(), study, results_dir=Path(folder))
            wall = time.perf_counter() - start
        print(f"arm study: {len(results.rows)} runs in {wall:.1f} s with {args.workers} "
              f"workers ({len(results.rows) / wall:.1f} runs/s)")


if __name__ == "__main__":
    main()
