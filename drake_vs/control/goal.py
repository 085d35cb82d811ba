"""What a law is given of its goal, from a Scenario: the goal image and the goal distance
estimate (docs/setup.md)."""

from __future__ import annotations

import numpy as np

from drake_vs.config.scenario import Scenario
from drake_vs.control.homography_based import plane_distance_from_goal
from drake_vs.geometry import interaction_matrix
from drake_vs.plant.projection import points_in_camera, project


def goal_distance_estimate(scenario: Scenario) -> float:
    """d̂*: the scenario's estimate (or the exact plane distance) times its error scale."""
    estimate = scenario.goal_distance_estimate_m
    if estimate is None:
        estimate = plane_distance_from_goal(scenario.goal_pose(), scenario.target)
    return estimate * scenario.goal_distance_scale


def goal_image_px(scenario: Scenario) -> np.ndarray:
    """s*: the goal image in pixels as the true camera takes it."""
    X_DO = scenario.goal_pose().inverse()
    return project(scenario.camera, points_in_camera(X_DO, scenario.target.p_OP)).ravel()


def image_law_arguments(scenario: Scenario) -> dict:
    """An image-based law's arguments: it normalises pixels with the assumed intrinsics, and
    its goal image is the one the true camera took at the goal (teaching by showing)."""
    return {"X_OD": scenario.goal_pose(), "gain": scenario.law_gain(),
            "camera": scenario.assumed_camera(), "target": scenario.target,
            "desired_image_points_px": goal_image_px(scenario)}


def homography_law_arguments(scenario: Scenario) -> dict:
    """A homography-based law's arguments: the goal, the gain, the target and d̂*."""
    return {"X_OD": scenario.goal_pose(), "gain": scenario.law_gain(),
            "target": scenario.target,
            "goal_distance_estimate_m": goal_distance_estimate(scenario)}


def goal_rotation_matrix(scenario: Scenario, xy: np.ndarray, Z: np.ndarray, x: float,
                         y: float) -> np.ndarray:
    """L_ωxy, columns 4–5 of the interaction matrix of the object origin (any depth): the
    matrix the shortest-path and hybrid laws invert for the control point."""
    return interaction_matrix(x, y, 1.0)[:, 3:5]
