"""The bundled Franka Emika Panda (drake_vs/models/panda.urdf) against its published tables,
computed here independently: the modified Denavit–Hartenberg chain, the joint limits, and the
masses of Gaz et al. (2019), typed in from the papers, not read from the model file."""

from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from support.panda_dh import flange_by_dh

from drake_vs.arm.model import ArmModel

MODEL = Path(str(resources.files("drake_vs") / "models" / "panda.urdf"))
LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
SPEED = np.array([2.175] * 4 + [2.61] * 3)
TORQUE = np.array([87.0] * 4 + [12.0] * 3)
MASS = [4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522]


@pytest.fixture(scope="module")
def panda() -> ArmModel:
    return ArmModel(model_file=MODEL, flange_frame="flange", X_FC=RigidTransform())


def test_its_flange_is_where_the_dh_table_puts_it(panda):
    rng = np.random.default_rng(7)
    for q in [np.zeros(7), (LOWER + UPPER) / 2, *rng.uniform(LOWER, UPPER, (20, 7))]:
        np.testing.assert_allclose(panda.X_WC(q).GetAsMatrix4(), flange_by_dh(q),
                                   rtol=0.0, atol=1e-12)
    # At q = 0 the flange is 0.088 m forward and 0.333 + 0.316 + 0.384 - 0.107 m up, its z
    # axis pointing down: Franka's published zero configuration.
    T = flange_by_dh(np.zeros(7))
    np.testing.assert_allclose(T[:3, 3], [0.088, 0.0, 0.926], atol=1e-12)
    np.testing.assert_allclose(T[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


def test_its_limits_and_masses_are_the_published_ones():
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(MODEL))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link"))
    plant.Finalize()
    np.testing.assert_array_equal(plant.GetPositionLowerLimits(), LOWER)
    np.testing.assert_array_equal(plant.GetPositionUpperLimits(), UPPER)
    np.testing.assert_array_equal(plant.GetVelocityUpperLimits(), SPEED)
    np.testing.assert_array_equal(plant.GetEffortUpperLimits(), TORQUE)
    masses = [plant.GetBodyByName(f"link{i}").default_mass() for i in range(1, 8)]
    assert masses == MASS
    assert sum(masses) == pytest.approx(16.062, abs=1e-3)


def test_arm_model_panda_selects_the_bundled_panda_at_its_goal_configuration():
    """`arm: {model: panda}` loads this file, 7 joints, and its default goal puts the camera
    exactly at the goal pose (the base placed for it)."""
    from drake_vs.arm.setup import place_arm
    from drake_vs.config.arm import PANDA_GOAL_DEG, ArmConfig

    X_WD = RigidTransform([0.1, -0.2, 0.45])
    placement = place_arm(ArmConfig(model="panda"), X_WD=X_WD)
    assert placement.model.num_joints == 7
    np.testing.assert_allclose(np.degrees(placement.q_goal), PANDA_GOAL_DEG, atol=1e-12)
    np.testing.assert_allclose(placement.model.X_WC(placement.q_goal).GetAsMatrix4(),
                               X_WD.GetAsMatrix4(), atol=1e-12)
    np.testing.assert_allclose(placement.model.position_upper, UPPER)


def test_it_agrees_with_the_robotics_toolbox_panda():
    """Against Corke's Robotics Toolbox for Python (tests/support/make_rtb_panda_reference.py
    wrote its values): the flange by its DH model and by Franka's URDF, its gravity load and
    its inertia matrix (the toolbox's dynamic parameters are Gaz et al.'s too)."""
    import json

    reference = json.loads((Path(__file__).parent / "rtb_panda_reference.json").read_text())
    model = ArmModel(model_file=MODEL, flange_frame="flange", X_FC=RigidTransform())
    for i, q in enumerate(np.array(reference["q"])):
        X = model.X_WC(q).GetAsMatrix4()
        np.testing.assert_allclose(X, reference["flange_by_dh"][i], rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(X, reference["flange_by_urdf"][i], rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(model.gravity_torques(q), reference["gravity_load"][i],
                                   rtol=0.0, atol=1e-10)
        np.testing.assert_allclose(model.mass_matrix(q), reference["inertia"][i],
                                   rtol=0.0, atol=1e-12)
