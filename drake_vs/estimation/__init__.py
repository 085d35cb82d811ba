"""Pose estimators: systems whose output ``X_CO`` is an estimate of the target's pose in C."""

from drake_vs.estimation.true_pose import TruePoseEstimator

__all__ = ["TruePoseEstimator"]
