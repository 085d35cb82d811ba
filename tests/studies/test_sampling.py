"""Random starting poses: seeded per pose, inside the box, the target in view, and their
labels computed as documented."""

import math

import numpy as np
import pytest

from drake_vs import ConfigError
from drake_vs.simulation.simulate import run
from drake_vs.studies.domain import DomainStudy
from drake_vs.studies.sampling import PoseSampling, aim_at, sample_pose
from drake_vs.studies.tables import POSE_COLUMNS


def test_pose_sampling_is_seeded_per_pose_and_in_view():
    study = DomainStudy(sampling=PoseSampling(poses=20, seed=3))
    poses = study.poses()
    again = DomainStudy(sampling=PoseSampling(poses=5, seed=3)).poses()
    for a, b in zip(poses, again, strict=False):  # pose i does not depend on the count
        np.testing.assert_array_equal(a.X_DC.GetAsMatrix4(), b.X_DC.GetAsMatrix4())
    low, high = np.array(study.sampling.translation_min_m), np.array(
        study.sampling.translation_max_m)
    X_OD = study.scenario.goal_pose().GetAsMatrix4()
    for pose in poses:
        X_DC = pose.X_DC.GetAsMatrix4()
        assert np.all(low <= pose.translation_m) and np.all(np.array(pose.translation_m) <= high)
        np.testing.assert_allclose(X_DC[:3, 3], pose.translation_m, atol=1e-12)
        # The labels: the angle of R_DC from its trace, the distance to the object origin.
        angle = math.degrees(math.acos(np.clip((np.trace(X_DC[:3, :3]) - 1) / 2, -1, 1)))
        assert pose.rotation_deg == pytest.approx(angle, abs=1e-6)
        assert pose.distance_m == pytest.approx(np.linalg.norm((X_OD @ X_DC)[:3, 3]),
                                                abs=1e-12)
        assert list(pose.labels()) == POSE_COLUMNS
        # In view at the start: the shortest-path law converges from it.
        assert run(scenario=study.run_scenario("shortest-path", pose)).metrics.termination \
            == "converged"


def test_aim_at_points_the_optical_axis_with_no_roll():
    direction = np.array([0.3, -0.2, 1.0])
    R_DC = aim_at(direction).matrix()
    np.testing.assert_allclose(R_DC[:, 2], direction / np.linalg.norm(direction), atol=1e-12)
    assert abs(R_DC[1, 0]) < 1e-12  # the image x axis has no component along D's y axis
    np.testing.assert_allclose(R_DC.T @ R_DC, np.eye(3), atol=1e-12)
    assert aim_at(np.array([0.0, 2.0, 0.0])) is None


def test_a_region_with_no_view_of_the_target_is_an_error():
    inside = PoseSampling(poses=1, translation_min_m=[-0.05, -0.05, 1.49],
                          translation_max_m=[0.05, 0.05, 1.51], max_tries=200)
    with pytest.raises(ConfigError, match="empty of valid starting poses"):
        sample_pose(inside, 0, DomainStudy().scenario)
