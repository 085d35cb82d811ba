"""Diagram SVGs: valid, stable, and the committed ones current with the code."""

import xml.etree.ElementTree as ET
from pathlib import Path

from drake_vs.loop.methods import METHODS
from drake_vs.presentation.diagram_svg import (
    ARM_DIAGRAMS,
    OVERVIEW_STEM,
    RENDERED_DIAGRAMS,
    diagram_structure,
    diagram_variants,
    method_diagram,
    render_svg,
    stale_method_diagrams,
    structure_signature,
    svg_signature,
    write_method_diagrams,
)

DIAGRAMS = Path(__file__).resolve().parents[2] / "diagrams"


def test_committed_diagrams_are_current():
    """Fails when a diagram's systems, ports or wiring change without `drake-vs diagrams`."""
    assert stale_method_diagrams(DIAGRAMS) == []


def test_structure_names_every_system_and_connection():
    structure = diagram_structure(method_diagram("shortest-path"))
    for name in ("camera_kinematics", "camera_projection", "pose_estimator", "controller",
                 "ShortestPathController"):
        assert name in structure
    assert "edge controller.V_C -> camera_kinematics.V_C" in structure
    # Fiore's estimator (the default) reads the image; the true pose reads the camera pose.
    assert "edge camera_projection.image_points -> pose_estimator.image_points" in structure
    true_pose = diagram_structure(method_diagram("shortest-path", "true-pose"))
    assert "edge camera_kinematics.X_WC -> pose_estimator.X_WC" in true_pose
    hybrid = diagram_structure(method_diagram("hybrid"))
    assert "edge pose_estimator.homography -> controller.homography" in hybrid


def test_signatures_differ_between_variants():
    variants = diagram_variants()
    assert set(variants) >= {"pbvs", "pbvs-true-pose", "shortest-path", "hybrid"}
    assert {method for method, _ in variants.values()} == set(METHODS)
    signatures = {structure_signature(method_diagram(*v)) for v in variants.values()}
    assert len(signatures) == len(variants)


def test_svg_is_valid_stable_and_signed(tmp_path):
    diagram = method_diagram("pbvs")
    first, second = render_svg(diagram), render_svg(method_diagram("pbvs"))
    assert first == second  # the same bytes from a second build of the same diagram
    root = ET.fromstring(first.encode())
    assert root.tag.endswith("svg")
    assert svg_signature(first) == structure_signature(diagram)


def test_stale_detection_and_current_files_left_unwritten(tmp_path):
    written = write_method_diagrams(tmp_path)
    assert sorted(written) == sorted(tmp_path.glob("*.svg"))
    assert stale_method_diagrams(tmp_path) == []
    # A current SVG is left as it is, whatever its bytes (another Graphviz or matplotlib
    # draws the same diagram with other glyph ids): a user's checkout stays clean.
    overview = tmp_path / f"{OVERVIEW_STEM}.svg"
    redrawn = overview.read_text() + "<!-- drawn by another matplotlib -->\n"
    overview.write_text(redrawn)
    assert write_method_diagrams(tmp_path) == []
    assert overview.read_text() == redrawn
    path = tmp_path / "pbvs.svg"
    path.write_text(path.read_text().replace(svg_signature(path.read_text()), "0" * 64))
    (tmp_path / "shortest-path.svg").unlink()
    assert stale_method_diagrams(tmp_path) == ["pbvs", "shortest-path"]
    # Only those two are written again.
    rewritten = write_method_diagrams(tmp_path)
    assert rewritten == [tmp_path / "pbvs.svg", tmp_path / "shortest-path.svg"]
    assert stale_method_diagrams(tmp_path) == []
    assert overview.read_text() == redrawn
    (tmp_path / "shortest-path.svg").unlink()
    assert sorted(p.stem for p in tmp_path.glob("*.svg")) == sorted(
        (set(diagram_variants()) | set(ARM_DIAGRAMS) | set(RENDERED_DIAGRAMS)
         | {OVERVIEW_STEM}) - {"shortest-path"})


def test_arm_loop_diagram_replaces_the_free_camera_by_the_arm():
    structure = diagram_structure(method_diagram("shortest-path", arm=True))
    assert "camera_kinematics" not in structure
    for edge in ("controller.V_C -> arm_kinematics.V_C",
                 "arm_kinematics.X_WC -> camera_projection.X_WC",
                 "arm_kinematics.camera_state -> state_log",
                 "arm_kinematics.joint_positions -> joint_positions_log",
                 "arm_kinematics.joint_velocities -> joint_velocities_log"):
        assert any(edge in line for line in structure.splitlines()), edge
    assert (DIAGRAMS / "shortest-path-arm.svg").exists()


def test_rendered_loop_diagram_puts_the_tracker_where_the_image_was():
    structure = diagram_structure(method_diagram("shortest-path", rendered=True)).splitlines()
    for edge in ("camera_kinematics.X_WC -> camera_frame_pose.X_WC",
                 "camera_frame_pose.frame_poses -> scene_graph.",
                 "scene_graph.query -> rgbd_sensor.geometry_query",
                 "rgbd_sensor.color_image -> dot_tracker.color_image",
                 "dot_tracker.image_points -> pose_estimator.image_points",
                 "dot_tracker.image_points -> image_points_log"):
        assert any(edge in line for line in structure), edge
    # The analytic image no longer reaches the estimator; the depths still come sampled.
    assert not any("camera_projection.image_points ->" in line for line in structure)
    assert any("depths_frames" in line for line in structure)
    assert (DIAGRAMS / "shortest-path-rendered.svg").exists()
