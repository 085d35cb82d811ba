"""IBVS, the partitioned law and Deguchi's (docs/laws/ibvs.md, docs/laws/partitioned.md,
docs/laws/deguchi.md) against independent plain-numpy loops solved by scipy
(tests/support/reference_laws.py): the twist at one pose, and the closed loop."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from support import reference_laws, reference_loop
from support.reference_loop import X_WD, pose_from_state, rot_y, rot_z, trans

from drake_vs import Scenario, run_task
from drake_vs.config.camera import Target
from drake_vs.control.deguchi import deguchi_velocity
from drake_vs.control.ibvs import IbvsController, ibvs_velocity
from drake_vs.control.partitioned import PartitionedController, partitioned_velocity
from drake_vs.geometry import rotations_from_quaternions
from drake_vs.plant.projection import points_in_camera

TIGHT = {"simulator_config": {"accuracy": 1e-9}}
#: The estimator that gives each law exactly what its reference uses: the true pose for
#: Deguchi's p_CD; the image laws read no estimate.
ESTIMATOR = {"ibvs": "none", "partitioned": "none", "deguchi": "true-pose"}
CASES = [
    ("ibvs", "optical-axis-rotation", 90.0),
    ("ibvs", "general-motion", 30.0),
    ("partitioned", "optical-axis-rotation", 90.0),
    ("partitioned", "y-axis-rotation", 30.0),
    ("deguchi", "general-motion", 40.0),
    ("deguchi", "feature-plane-rotation", 60.0),
]
#: Relative agreement of the times to convergence at the default tolerances (both loops
#: integrate with a relative accuracy of 1e-4; measured agreement is 5e-6 or better).
TIME_RTOL = 1e-4

X_OD = RigidTransform([0.0, 0.0, -1.5])
#: A generic camera pose (W = O): off the goal in all six axes, every point in front.
X_WC = rot_y(25.0) @ X_WD @ trans(0.06, -0.08, 0.15) @ rot_z(40.0) @ rot_y(-8.0)


def package_inputs(X_WC: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(xy, Z) of the package's own target seen from X_WC: its normalised image and true
    depths (its points in its own order)."""
    p_CP = points_in_camera(RigidTransform(X_WC).inverse(), Target().p_OP)
    return p_CP[:, :2] / p_CP[:, 2:3], p_CP[:, 2]


def test_the_generic_pose_sees_every_point_and_is_off_the_goal():
    xy, Z = package_inputs(X_WC)
    assert np.all(Z > 0.5)
    assert np.all(np.abs(xy) < 0.6)
    V_C = reference_laws.deguchi_twist(X_WC)
    assert np.all(np.abs(V_C) > 1e-3)  # every axis takes part


def test_ibvs_default_depths_are_the_current_ones():
    """The reference uses the true current depths: the package's default too."""
    assert Scenario().ibvs_depth == "current"
    assert IbvsController(X_OD=X_OD).depth_mode == "current"


@pytest.mark.parametrize("gain", [1.0, 0.7])
def test_ibvs_twist_matches_the_package(gain):
    law = IbvsController(X_OD=X_OD)
    xy, Z = package_inputs(X_WC)
    expected = ibvs_velocity(xy, Z, law.xy_star, law.Z_star, gain)
    np.testing.assert_allclose(reference_laws.ibvs_twist(X_WC, gain=gain), expected,
                               rtol=0.0, atol=1e-9)


def test_partitioned_segment_and_polygon_are_the_package_s():
    """Same physical segment (two opposite corners) and the four corners as polygon, though
    the reference lists the target's points in another order."""
    law = PartitionedController(X_OD=X_OD)
    p_OP = Target().p_OP
    ours = reference_loop.TARGET_POINTS_O
    np.testing.assert_array_equal(np.sort(ours[list(reference_laws.SEGMENT)], axis=0),
                                  np.sort(p_OP[list(law.segment)], axis=0))
    np.testing.assert_array_equal(np.sort(ours[list(reference_laws.PLANE_POINTS)], axis=0),
                                  np.sort(p_OP[law.polygon], axis=0))


@pytest.mark.parametrize("gain", [1.0, 0.7])
def test_partitioned_twist_matches_the_package(gain):
    law = PartitionedController(X_OD=X_OD)
    xy, Z = package_inputs(X_WC)
    expected = partitioned_velocity(xy, Z, law.xy_star, gain, segment=law.segment,
                                    polygon=law.polygon)
    np.testing.assert_allclose(reference_laws.partitioned_twist(X_WC, gain=gain), expected,
                               rtol=0.0, atol=1e-9)


@pytest.mark.parametrize("gain", [1.0, 0.7])
def test_deguchi_twist_matches_the_package(gain):
    xy, Z = package_inputs(X_WC)
    xy_star = IbvsController(X_OD=X_OD).xy_star
    p_CD = RigidTransform(X_WC).inverse().multiply(X_OD.translation())
    expected = deguchi_velocity(xy, Z, xy_star, p_CD, gain)
    np.testing.assert_allclose(reference_laws.deguchi_twist(X_WC, gain=gain), expected,
                               rtol=0.0, atol=1e-9)


def test_simulate_runs_every_law_and_keeps_the_old_entry_point():
    assert set(reference_laws.ALL_LAWS) == {"pbvs", "shortest-path", "ibvs", "partitioned",
                                            "deguchi"}
    old = reference_loop.simulate("pbvs", "general-motion", 20.0)
    new = reference_laws.simulate("pbvs", "general-motion", 20.0)
    assert new["time_to_convergence_s"] == old["time_to_convergence_s"]
    with pytest.raises(ValueError, match="unknown method"):
        reference_laws.simulate("hybrid", "general-motion", 20.0)
    with pytest.raises(ValueError, match="unknown method"):
        reference_loop.simulate("ibvs", "general-motion", 20.0)


@pytest.mark.parametrize(("law", "task", "amount"), CASES)
def test_agrees_with_independent_scipy_loop(law, task, amount):
    default = run_task(law, task, amount, estimator=ESTIMATOR[law])
    reference = reference_laws.simulate(law, task, amount)
    assert default.metrics.termination == "converged"
    assert default.metrics.time_to_convergence_s == pytest.approx(
        reference["time_to_convergence_s"], rel=TIME_RTOL
    )
    # The whole trajectory to a common horizon, both integrated tightly: the logged poses
    # against the reference's dense output at the same times.
    tight = run_task(law, task, amount, estimator=ESTIMATOR[law], stop_at_convergence=False,
                     horizon_s=8.0, **TIGHT)
    tight_reference = reference_laws.simulate(law, task, amount, stop_at_convergence=False,
                                              horizon=8.0, rtol=1e-10, atol=1e-12, dense=True)
    assert tight.t[-1] == pytest.approx(8.0)
    poses = [pose_from_state(x) for x in tight_reference["sol"].sol(tight.t).T]
    np.testing.assert_allclose(tight.p_WC, [X[:3, 3] for X in poses], atol=1e-6)
    np.testing.assert_allclose(rotations_from_quaternions(tight.q_WC),
                               [X[:3, :3] for X in poses], atol=1e-6)
    X_WC_end = tight_reference["X_WC_end"]
    np.testing.assert_allclose(tight.p_WC[-1], X_WC_end[:3, 3], atol=1e-6)
    assert tight.metrics.time_to_convergence_s == pytest.approx(
        tight_reference["time_to_convergence_s"], abs=1e-4
    )


@pytest.mark.parametrize(("law", "task", "amount"), CASES)
def test_the_comparison_tells_the_laws_apart(law, task, amount):
    """The previous test can fail: no other reference law converges within TIME_RTOL of
    this law's run."""
    t = run_task(law, task, amount, estimator=ESTIMATOR[law]).metrics.time_to_convergence_s
    for other in set(reference_laws.ALL_LAWS) - {law}:
        t_other = reference_laws.simulate(other, task, amount)["time_to_convergence_s"]
        assert t != pytest.approx(t_other, rel=TIME_RTOL), other
