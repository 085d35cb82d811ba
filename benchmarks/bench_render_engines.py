"""What a rendered frame costs by renderer, resolution and rendering threads: the measurements
behind choosing how the camera renders.

Run:  python benchmarks/bench_render_engines.py [--frames 40]

Each case runs in a fresh process (Mesa's software rasteriser, llvmpipe, reads its thread
count ``LP_NUM_THREADS`` when it loads), renders the target scene of
drake_vs.rendering.scene through ``TargetView`` (SceneGraph, RgbdSensor, colour only, as the
servo loop does) from poses along a general-motion start, and prints the median ms per frame.
Drake's ``RenderEngineGl`` is tried too: on Linux it opens its OpenGL context through an X
display (Drake's troubleshooting page, "gl-init"), so without one it reports why it cannot
render rather than a time.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

RESOLUTIONS = [(1024, 1024), (640, 480), (320, 240)]
THREADS = [1, 2]


def measure(width: int, height: int, frames: int) -> float:
    """Median ms per rendered frame with RenderEngineVtk (this process)."""
    import numpy as np
    from pydrake.math import RigidTransform

    from drake_vs.config.camera import PinholeCamera, Target
    from drake_vs.config.tasks import initial_pose
    from drake_vs.rendering.scene import TargetView

    focal = 1000.0 * width / 1024
    camera = PinholeCamera(image_size_px=[float(width), float(height)],
                           principal_point_px=[width / 2, height / 2], focal_px=focal)
    X_OD = RigidTransform([0.0, 0.0, -1.5])
    view = TargetView(camera=camera, target=Target(), X_OD=X_OD, dot_radius_m=0.02)
    start = initial_pose("general-motion", 30.0, X_WD=X_OD, X_WO=RigidTransform())
    poses = [RigidTransform(start.rotation(), (1 - s) * start.translation()
                            + s * X_OD.translation()) for s in np.linspace(0, 1, frames)]
    view.render(poses[0])  # VTK's start-up
    times = []
    for X_WC in poses:
        began = time.perf_counter()
        view.render(X_WC)
        times.append(time.perf_counter() - began)
    return 1e3 * statistics.median(times)


def gl_available() -> str:
    """Why RenderEngineGl cannot render here, or "available"."""
    from pydrake.geometry import MakeRenderEngineGl, RenderEngineGlParams

    try:
        MakeRenderEngineGl(RenderEngineGlParams())
    except RuntimeError as error:
        return str(error).strip().splitlines()[0]
    return "available"


def in_a_process(arguments: list[str], threads: int | None = None) -> dict:
    env = dict(os.environ)
    if threads is not None:
        env["LP_NUM_THREADS"] = str(threads)
    done = subprocess.run([sys.executable, __file__, "--case", json.dumps(arguments)],
                          capture_output=True, text=True, env=env, check=False)
    if done.returncode != 0:
        return {"error": (done.stderr.strip().splitlines() or ["exit " + str(done.returncode)])
                [-1]}
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--case", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.case:
        case = json.loads(args.case)
        if case[0] == "gl":
            print(json.dumps({"gl": gl_available()}))
        else:
            print(json.dumps({"ms": measure(case[1], case[2], case[3])}))
        return
    print("| renderer | image | llvmpipe threads | ms per frame |")
    print("|---|---|---|---|")
    for width, height in RESOLUTIONS:
        for threads in THREADS:
            found = in_a_process(["vtk", width, height, args.frames], threads)
            cell = f"{found['ms']:.1f}" if "ms" in found else found["error"]
            print(f"| RenderEngineVtk | {width} × {height} | {threads} | {cell} |")
    gl = in_a_process(["gl"])
    print(f"| RenderEngineGl | – | – | {gl.get('gl', gl.get('error'))} |")


if __name__ == "__main__":
    main()
