"""Every built-in law's system with its inputs fixed at one camera pose, for the tests of the
laws' errors and gains (docs/laws/index.md)."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform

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
from drake_vs.estimation import HomographyDecomposition, HomographyEstimate
from drake_vs.plant.projection import points_in_camera, project

CAMERA, TARGET = PinholeCamera(), Target()
X_OD = RigidTransform([0.0, 0.0, -1.5])
D_STAR = 1.5  # the target plane z = 0 of O seen from the goal
N_D = np.array([0.0, 0.0, 1.0])

LAWS = {
    "pbvs": PbvsController,
    "shortest-path": ShortestPathController,
    "hybrid": HybridController,
    "deguchi": DeguchiController,
    "ibvs": IbvsController,
    "2.5d": TwoAndHalfDController,
    "partitioned": PartitionedController,
}


def make_law(method: str, gain: float = 1.0):
    return LAWS[method](X_OD=X_OD, gain=gain)


def exact_homography(X_CO: RigidTransform) -> HomographyEstimate:
    """H = R_CD + (p_CD/d*) n_Dᵀ and its decomposition, for the standard plane."""
    X_CD = X_CO @ X_OD
    R_CD, t = X_CD.rotation().matrix(), X_CD.translation() / D_STAR
    return HomographyEstimate(R_CD + np.outer(t, N_D), HomographyDecomposition(R_CD, t, N_D))


def law_inputs(law, X_CO: RigidTransform) -> dict:
    """The values of ``law``'s input ports at the target pose X_CO (exact data)."""
    p_CP = points_in_camera(X_CO, TARGET.p_OP)
    values = {"X_CO": AbstractValue.Make(X_CO),
              "homography": AbstractValue.Make(exact_homography(X_CO)),
              "image_points": project(CAMERA, p_CP).ravel(), "depths": p_CP[:, 2]}
    return {law.get_input_port(i).get_name(): values[law.get_input_port(i).get_name()]
            for i in range(law.num_input_ports())}


def fixed_context(law, X_CO: RigidTransform):
    """A context of ``law`` with every input fixed at X_CO."""
    context = law.CreateDefaultContext()
    for name, value in law_inputs(law, X_CO).items():
        law.GetInputPort(name).FixValue(context, value)
    return context
