"""TruePoseEstimator: X_CO = X_WC⁻¹ X_WO, against a 4×4 matrix inverse."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw

from drake_vs.estimation import TruePoseEstimator


def test_true_pose_is_inverse_composition(rng):
    X_WO = RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.3, -0.2, 0.1])
    estimator = TruePoseEstimator(X_WO=X_WO)
    context = estimator.CreateDefaultContext()
    for _ in range(10):
        X_WC = RigidTransform(RollPitchYaw(rng.uniform(-3, 3, size=3)), rng.normal(size=3))
        estimator.GetInputPort("X_WC").FixValue(context, AbstractValue.Make(X_WC))
        X_CO = estimator.GetOutputPort("X_CO").Eval(context)
        expected = np.linalg.inv(X_WC.GetAsMatrix4()) @ X_WO.GetAsMatrix4()
        np.testing.assert_allclose(X_CO.GetAsMatrix4(), expected, atol=1e-12)
