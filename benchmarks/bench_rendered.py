"""What a rendered camera costs: ms per frame (rendering, then finding and matching the dots)
and s per run, at the standard camera's 1024 × 1024 pixels and at 640 × 480.

Run:  python benchmarks/bench_rendered.py [--frames 60] [--runs 3]

Per frame: the target rendered from poses along a general-motion start (the first frame of
the process, VTK's start-up, is timed apart), then drake_vs.rendering.dots on each image.
Per run: the shortest-path law with Fiore's estimator on general motion 30°, rendered at
30 frames per second, against the same run with the analytic camera at the same frame rate
(median of ``--runs``, each through a loop built beforehand).
"""

import argparse
import statistics
import time

import numpy as np
from pydrake.math import RigidTransform

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.config.scenario import scenario_with
from drake_vs.config.tasks import initial_pose
from drake_vs.rendering.dots import detect_blobs, match_dots
from drake_vs.rendering.scene import TargetView
from drake_vs.simulation.simulate import run, runner_for

CAMERAS = {
    "1024 x 1024 (standard)": {},
    "640 x 480": {"image_size_px": [640.0, 480.0], "principal_point_px": [320.0, 240.0],
                  "focal_px": 500.0},
}
X_OD = RigidTransform([0.0, 0.0, -1.5])


def frame_costs(camera: PinholeCamera, frames: int) -> tuple[float, float, float]:
    """(first frame, render, track) in ms; the last two medians over ``frames`` poses."""
    view = TargetView(camera=camera, target=Target(), X_OD=X_OD, dot_radius_m=0.02)
    start = initial_pose("general-motion", 30.0, X_WD=X_OD, X_WO=RigidTransform())
    poses = [RigidTransform(start.rotation(), (1 - s) * start.translation()
                            + s * X_OD.translation()) for s in np.linspace(0, 1, frames)]
    began = time.perf_counter()
    view.render(poses[0])
    first = time.perf_counter() - began
    render, track = [], []
    for X_WC in poses:
        began = time.perf_counter()
        image = view.render(X_WC)
        rendered = time.perf_counter()
        p_CP = X_WC.inverse().multiply(Target().p_OP.T).T
        match_dots(camera.pixels(p_CP[:, :2] / p_CP[:, 2:]), None, detect_blobs(image))
        render.append(rendered - began)
        track.append(time.perf_counter() - rendered)
    return 1e3 * first, 1e3 * statistics.median(render), 1e3 * statistics.median(track)


def run_seconds(camera: dict, rendered: bool, runs: int) -> tuple[float, int]:
    """(median wall time of a run, its frames)."""
    scenario = scenario_with(method="shortest-path", task="general-motion", amount=30.0,
                             camera=camera, sensor={"rendered": rendered,
                                                    "frame_period_s": 1 / 30})
    runner_for(scenario)  # built beforehand
    run(scenario=scenario)  # and its first frame rendered
    times = []
    for _ in range(runs):
        result = run(scenario=scenario)
        times.append(result.wall_time_s)
    return statistics.median(times), round(result.t[-1] * 30)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    print("| camera | first frame | render | find + match dots | run, rendered | run, "
          "analytic | frames |")
    print("|---|---|---|---|---|---|---|")
    for name, fields in CAMERAS.items():
        camera = PinholeCamera(**fields) if fields else PinholeCamera()
        first, render, track = frame_costs(camera, args.frames)
        rendered_s, frames = run_seconds(fields, True, args.runs)
        analytic_s, _ = run_seconds(fields, False, args.runs)
        print(f"| {name} | {first:.0f} ms | {render:.1f} ms | {track:.1f} ms | "
              f"{rendered_s:.2f} s | {analytic_s:.3f} s | {frames} |")


if __name__ == "__main__":
    main()
