"""Wiring the servo loop: camera kinematics → projection / estimator → law → kinematics."""

from __future__ import annotations

import dataclasses as dc

from pydrake.math import RigidTransform
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput, VectorLogSink

from drake_vs.config import Scenario
from drake_vs.estimation import TruePoseEstimator
from drake_vs.kinematics import CameraKinematics
from drake_vs.methods import METHODS
from drake_vs.projection import CameraProjection
from drake_vs.tasks import initial_pose

# The target frame is the world frame in the standard set-up (SPEC §2).
X_WO = RigidTransform()


@dc.dataclass
class ServoLoop:
    """A built servo-loop diagram and handles to the parts a simulation reads."""

    diagram: Diagram
    kinematics: CameraKinematics
    projection: CameraProjection
    estimator: LeafSystem
    controller: LeafSystem
    # Loggers, one sample per integrator step: "state" (7), "image_points" (2N), "V_C" (6).
    loggers: dict[str, VectorLogSink]
    X_WC_initial: RigidTransform
    X_WD: RigidTransform


def make_diagram(*, scenario: Scenario) -> ServoLoop:
    """Add, name and connect the systems of one run, with a logger on each signal.

    The diagram exports the output ports ``X_WC``, ``image_points``, ``depths`` and ``V_C``.

    Args:
        scenario: a validated Scenario (see ``Scenario.validate``).
    """
    X_WD = X_WO @ scenario.goal_pose()
    X_WC_initial = initial_pose(scenario.task, scenario.amount, X_WD=X_WD, X_WO=X_WO)

    builder = DiagramBuilder()
    kinematics = builder.AddNamedSystem(
        "camera_kinematics", CameraKinematics(X_WC_initial=X_WC_initial)
    )
    projection = builder.AddNamedSystem(
        "camera_projection",
        CameraProjection(camera=scenario.camera, target=scenario.target, X_WO=X_WO),
    )
    estimator = builder.AddNamedSystem("pose_estimator", TruePoseEstimator(X_WO=X_WO))
    controller = builder.AddNamedSystem(
        "controller",
        METHODS[scenario.method].make_controller(
            X_OD=scenario.goal_pose(),
            gain=scenario.gain,
            camera=scenario.camera,
            target=scenario.target,
        ),
    )
    X_WC = kinematics.GetOutputPort("X_WC")
    builder.Connect(X_WC, projection.GetInputPort("X_WC"))
    builder.Connect(X_WC, estimator.GetInputPort("X_WC"))
    builder.Connect(estimator.GetOutputPort("X_CO"), controller.GetInputPort("X_CO"))
    builder.Connect(controller.GetOutputPort("V_C"), kinematics.GetInputPort("V_C"))

    loggers = {}
    for name, port in (
        ("state", kinematics.GetOutputPort("state")),
        ("image_points", projection.GetOutputPort("image_points")),
        ("V_C", controller.GetOutputPort("V_C")),
    ):
        # publish_period=0: one sample per integrator step, forcing no extra steps.
        loggers[name] = LogVectorOutput(port, builder, publish_period=0.0)
        loggers[name].set_name(f"{name}_log")
    # The loop's signals, exported so that the whole loop can sit inside a larger diagram.
    builder.ExportOutput(X_WC, "X_WC")
    builder.ExportOutput(projection.GetOutputPort("image_points"), "image_points")
    builder.ExportOutput(projection.GetOutputPort("depths"), "depths")
    builder.ExportOutput(controller.GetOutputPort("V_C"), "V_C")
    diagram = builder.Build()
    diagram.set_name(f"servo_loop[{scenario.method}]")
    return ServoLoop(
        diagram=diagram,
        kinematics=kinematics,
        projection=projection,
        estimator=estimator,
        controller=controller,
        loggers=loggers,
        X_WC_initial=X_WC_initial,
        X_WD=X_WD,
    )
