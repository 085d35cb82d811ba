"""µs per evaluation of each system's output (the estimators and the loop's parts).

Run:  python benchmarks/bench_systems.py [--repeats 3000]

Each system is evaluated alone on a fixed input, re-fixed before every evaluation so that
Drake's cache cannot answer; the cost of re-fixing alone is measured and subtracted.
"""

import argparse
import timeit

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.control import (
    DeguchiController,
    HybridController,
    IbvsController,
    PartitionedController,
    PbvsController,
    ShortestPathController,
    TwoAndHalfDController,
)
from drake_vs.estimation import (
    FiorePoseEstimator,
    HomographyEstimator,
    RefinedPoseEstimator,
    TruePoseEstimator,
)
from drake_vs.plant.kinematics import CameraKinematics
from drake_vs.plant.projection import CameraProjection, points_in_camera, project

CAMERA, TARGET = PinholeCamera(), Target()
X_OD = RigidTransform([0.0, 0.0, -1.5])
X_WC = RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.1, 0.2, -1.8])


def per_evaluation_us(system, input_value, output_name: str, repeats: int) -> float:
    context = system.CreateDefaultContext()
    port = system.get_input_port(0)
    output = system.GetOutputPort(output_name)

    def fix_only():
        port.FixValue(context, input_value)

    def fix_and_evaluate():
        port.FixValue(context, input_value)
        output.Eval(context)

    best = [min(timeit.repeat(f, number=repeats, repeat=5)) / repeats * 1e6
            for f in (fix_and_evaluate, fix_only)]
    return best[0] - best[1]


def image_law_us(system, uv, depths, extra: dict, repeats: int) -> float:
    """µs of V_C for a law reading image_points and depths (and maybe X_CO)."""
    context = system.CreateDefaultContext()
    system.GetInputPort("depths").FixValue(context, depths)
    for name, value in extra.items():
        system.GetInputPort(name).FixValue(context, value)
    port, output = system.GetInputPort("image_points"), system.GetOutputPort("V_C")

    def best(function) -> float:
        return min(timeit.repeat(function, number=repeats, repeat=5)) / repeats * 1e6

    return best(lambda: (port.FixValue(context, uv), output.Eval(context))) - best(
        lambda: port.FixValue(context, uv))


def kinematics_us(repeats: int) -> tuple[float, float]:
    """µs of the X_WC output (after a state change) and of the time derivatives."""
    kinematics = CameraKinematics(X_WC_initial=X_WC)
    context = kinematics.CreateDefaultContext()
    state = context.get_continuous_state_vector().CopyToVector()
    port = kinematics.GetOutputPort("X_WC")
    kinematics.get_input_port().FixValue(context, np.ones(6))
    derivatives = kinematics.AllocateTimeDerivatives()

    def best(function) -> float:
        return min(timeit.repeat(function, number=repeats, repeat=5)) / repeats * 1e6

    reset = best(lambda: context.SetContinuousState(state))
    pose = best(lambda: (context.SetContinuousState(state), port.Eval(context)))
    rate = best(lambda: kinematics.CalcTimeDerivatives(context, derivatives))
    return pose - reset, rate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3000)
    args = parser.parse_args()
    uv = project(CAMERA, points_in_camera(X_WC.inverse(), TARGET.p_OP)).ravel()
    s_star = project(CAMERA, points_in_camera(X_OD.inverse(), TARGET.p_OP)).ravel()
    homography = HomographyEstimator(camera=CAMERA, desired_image_points=s_star,
                                     plane_point_indices=[0, 1, 2, 3])
    estimate = homography.estimate(uv, np.array([0.0, 0.0, 1.0]))
    cases = [
        ("CameraProjection.image_points", CameraProjection(camera=CAMERA, target=TARGET),
         AbstractValue.Make(X_WC), "image_points"),
        ("TruePoseEstimator.X_CO", TruePoseEstimator(), AbstractValue.Make(X_WC), "X_CO"),
        ("FiorePoseEstimator.X_CO", FiorePoseEstimator(camera=CAMERA, target=TARGET), uv,
         "X_CO"),
        ("RefinedPoseEstimator.X_CO (exact image)",
         RefinedPoseEstimator(camera=CAMERA, target=TARGET), uv, "X_CO"),
        ("RefinedPoseEstimator.X_CO (0.5 px noise)",
         RefinedPoseEstimator(camera=CAMERA, target=TARGET),
         uv + np.random.default_rng(0).normal(0.0, 0.5, len(uv)), "X_CO"),
        ("HomographyEstimator.homography", homography, uv, "homography"),
        ("PbvsController.V_C", PbvsController(X_OD=X_OD), AbstractValue.Make(X_WC.inverse()),
         "V_C"),
        ("ShortestPathController.V_C", ShortestPathController(X_OD=X_OD),
         AbstractValue.Make(X_WC.inverse()), "V_C"),
        ("HybridController.V_C", HybridController(X_OD=X_OD), AbstractValue.Make(estimate),
         "V_C"),
        ("TwoAndHalfDController.V_C", TwoAndHalfDController(X_OD=X_OD),
         AbstractValue.Make(estimate), "V_C"),
    ]
    depths = points_in_camera(X_WC.inverse(), TARGET.p_OP)[:, 2]
    image_laws = [("IbvsController.V_C", IbvsController(X_OD=X_OD), {}),
                  ("PartitionedController.V_C", PartitionedController(X_OD=X_OD), {}),
                  ("DeguchiController.V_C", DeguchiController(X_OD=X_OD),
                   {"X_CO": AbstractValue.Make(X_WC.inverse())})]
    print("| system output | µs per evaluation |")
    print("|---|---|")
    for name, system, value, output in cases:
        print(f"| {name} | {per_evaluation_us(system, value, output, args.repeats):.1f} |")
    for name, system, extra in image_laws:
        print(f"| {name} | {image_law_us(system, uv, depths, extra, args.repeats):.1f} |")
    pose_us, rate_us = kinematics_us(args.repeats)
    print(f"| CameraKinematics.X_WC | {pose_us:.1f} |")
    print(f"| CameraKinematics time derivatives | {rate_us:.1f} |")

if __name__ == "__main__":
    main()
