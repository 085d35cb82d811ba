"""The findings of the benchmark report on hand-made tables: for each claim of the paper
(Kyrki et al. 2004, Figs. 2–7) a small table where it holds and tables where it fails, the
verdict and the measured numbers checked against values worked out by hand."""

import math

import numpy as np
import pytest

from drake_vs.presentation.findings import findings

PAPER = ("pbvs", "shortest-path", "deguchi")
SP, DEG = "shortest path (Kyrki et al.)", "Deguchi"  # the report's names of the two laws


def run(task: str, method: str, amount: float, **metrics) -> dict:
    """One row of the study table: a converged run with the features in view, the camera
    not moved and not rotated, unless ``metrics`` says otherwise."""
    row = {"task": task, "method": method, "amount": float(amount), "termination": "converged",
           "features_left_image": False, "time_to_convergence_s": 1.0,
           "max_feature_excursion_px": 300.0, "initial_feature_excursion_px": 300.0,
           "max_camera_excursion_m": 0.0, "max_camera_rotation_deg": 0.0}
    return row | metrics


def sweep(task: str, amounts, **columns) -> list[dict]:
    """Rows of ``task``: ``columns`` maps a column to {method: one value per amount}; a
    time to convergence of None is a run that ended at the horizon."""
    rows = []
    for method in PAPER:
        for k, amount in enumerate(amounts):
            metrics = {column: values[method][k] for column, values in columns.items()
                       if method in values}
            if metrics.get("time_to_convergence_s", 1.0) is None:
                metrics["termination"] = "horizon"
            rows.append(run(task, method, amount, **metrics))
    return rows


def finding(rows: list[dict], claim: str, trajectories=None):
    """The one finding whose claim contains ``claim``."""
    (found,) = [f for f in findings(rows, trajectories) if claim in f.claim]
    return found


# --- Fig. 2: optical-axis rotation ------------------------------------------------------

ROTATION = "optical-axis-rotation"
IDENTICAL = "identically to PBVS"
DEGUCHI_180 = "never converges at 180°"


def rotation_rows(*, shortest=(0.0, 4.0, 5.0), deguchi=(0.0, 6.0, None), moved_m=0.0,
                  excess_deg=0.0) -> list[dict]:
    amounts = (0.0, 90.0, 180.0)
    return sweep(ROTATION, amounts,
                 time_to_convergence_s={"pbvs": (0.0, 4.0, 5.0), "shortest-path": shortest,
                                        "deguchi": deguchi},
                 max_camera_rotation_deg={m: [a + excess_deg for a in amounts] for m in PAPER},
                 max_camera_excursion_m={m: [moved_m] * 3 for m in PAPER})


def test_optical_axis_rotation_agrees():
    rows = rotation_rows()
    same = finding(rows, IDENTICAL)
    assert (same.figure, same.agrees, same.reason) == ("2", "yes", "")
    assert same.measured == ("largest difference in time to convergence 0 s; camera centre "
                             "moved at most 0 m; max. rotation = initial rotation within 0°")
    deguchi = finding(rows, DEGUCHI_180)
    assert (deguchi.agrees, deguchi.reason) == ("yes", "")
    # Deguchi's slowest converged run 6 s, PBVS's 5 s.
    assert deguchi.measured == ("grows with the angle: yes; slowest Deguchi run 1.2× PBVS's "
                                "slowest; at 180°: never converged")


@pytest.mark.parametrize(("change", "measured"), [
    ({"shortest": (0.0, 4.002, 5.0)}, "time to convergence 0.002 s"),
    # One law converges where the other does not: not identical, however close the rest.
    ({"shortest": (0.0, 4.0, None)}, "time to convergence inf s"),
    ({"moved_m": 2e-6}, "moved at most 2e-06 m"),
    ({"excess_deg": 0.02}, "initial rotation within 0.02°"),
])
def test_optical_axis_rotation_not_identical(change, measured):
    same = finding(rotation_rows(**change), IDENTICAL)
    assert same.agrees == "no" and measured in same.measured and same.reason


def test_deguchi_converging_at_half_turn_or_not_growing():
    late = finding(rotation_rows(deguchi=(0.0, 6.0, 19.1)), DEGUCHI_180)
    assert late.agrees == "partly" and late.measured.endswith("at 180°: converged at 19.1 s")
    assert "out-of-plane points" in late.reason
    faster = finding(rotation_rows(deguchi=(0.0, 6.0, 5.5)), DEGUCHI_180)
    assert faster.agrees == "no" and faster.measured.startswith("grows with the angle: no")


# --- Fig. 3: optical-axis translation ---------------------------------------------------

TRANSLATION = "optical-axis-translation"
SAME = "behave the same"


@pytest.mark.parametrize(("deguchi", "agrees", "measured"), [
    # Shortest path 1 % slower at -0.5 m; Deguchi as given at +0.5 m, PBVS 4 s there.
    ((3.0, 4.04), "yes", "times to convergence within 1 % of PBVS's at every amount"),
    ((3.0, 4.1), "no", "times to convergence within 2.5 % of PBVS's at every amount"),
    ((3.0, None), "no", "at some amount one law converged and another did not"),
])
def test_optical_axis_translation(deguchi, agrees, measured):
    rows = sweep(TRANSLATION, (-0.5, 0.5), time_to_convergence_s={
        "pbvs": (3.0, 4.0), "shortest-path": (3.03, 4.0), "deguchi": deguchi})
    same = finding(rows, SAME)
    assert (same.figure, same.agrees, same.measured) == ("3", agrees, measured)


# --- Fig. 4: y-axis rotation ------------------------------------------------------------

Y_AXIS = "y-axis-rotation"
AMOUNTS_Y = np.array([0.0, 10.0, 20.0, 30.0, 40.0])


def y_rows(times, *, excess_deg=0.005, moved_m=5e-4) -> list[dict]:
    return sweep(Y_AXIS, AMOUNTS_Y, time_to_convergence_s=times,
                 max_camera_rotation_deg={m: AMOUNTS_Y + excess_deg for m in PAPER},
                 max_camera_excursion_m={m: [moved_m] * 5 for m in PAPER})


def r_squared(x, y) -> float:
    """R² of the least-squares line through (x, y): the squared correlation."""
    return float(np.corrcoef(x, y)[0, 1] ** 2)


def test_y_axis_rotation_linear_times_agree():
    line = {m: 0.5 + 0.1 * AMOUNTS_Y for m in PAPER}
    linear = finding(y_rows(line), "linear in the angle")
    assert (linear.figure, linear.agrees, linear.reason) == ("4", "yes", "")
    assert linear.measured == f"R² of a straight-line fit: PBVS 1.000, {SP} 1.000, {DEG} 1.000"
    rotation = finding(y_rows(line), "equals the initial rotation")
    assert (rotation.agrees, rotation.measured) == (
        "yes", "max. rotation − initial rotation at most 0.005°")
    moved = finding(y_rows(line), "translation stays close to zero")
    assert (moved.agrees, moved.measured) == ("yes", "camera centre moved at most 0.0005 m")


def test_y_axis_rotation_logarithmic_times_are_partly_linear():
    # t = ln(e0 / 1 px) with e0 proportional to the angle, and a square root; the 0° run
    # (9 s here) is left out of the fit.
    x = AMOUNTS_Y[1:]
    curves = {"pbvs": np.log(x), "shortest-path": np.sqrt(x), "deguchi": 0.5 + 0.1 * x}
    expected = {m: r_squared(x, y) for m, y in curves.items()}
    assert expected["pbvs"] < 0.98 < expected["shortest-path"]  # the table is what we meant
    linear = finding(y_rows({m: np.concatenate([[9.0], y]) for m, y in curves.items()}),
                     "linear in the angle")
    assert linear.agrees == "partly" and "logarithm of the angle" in linear.reason
    assert linear.measured == (
        f"R² of a straight-line fit: PBVS {expected['pbvs']:.3f}, "
        f"{SP} {expected['shortest-path']:.3f}, {DEG} 1.000")


def test_y_axis_rotation_camera_rotating_further_or_moving():
    line = {m: 0.5 + 0.1 * AMOUNTS_Y for m in PAPER}
    rotation = finding(y_rows(line, excess_deg=0.02), "equals the initial rotation")
    assert (rotation.agrees, rotation.measured) == (
        "no", "max. rotation − initial rotation at most 0.02°")
    moved = finding(y_rows(line, moved_m=2e-3), "translation stays close to zero")
    assert (moved.agrees, moved.measured) == ("no", "camera centre moved at most 0.002 m")


# --- Fig. 5: feature-plane rotation -----------------------------------------------------

PLANE = "feature-plane-rotation"
AMOUNTS_PLANE = np.arange(0.0, 85.0, 5.0)


def plane_rows(*, onsets=(30.0, 45.0, 55.0), at_80=(5.9, 4.79, 4.8)) -> list[dict]:
    """Excursions 10 px over the initial 300 px below each law's onset (not "more than
    10 px"), 20 px over from it on; times rising linearly to ``at_80`` at 80°."""
    return sweep(
        PLANE, AMOUNTS_PLANE,
        max_feature_excursion_px={m: np.where(onset <= AMOUNTS_PLANE, 320.0, 310.0)
                                  for m, onset in zip(PAPER, onsets, strict=True)},
        time_to_convergence_s={
            m: [None if t is None else 1.0 + (t - 1.0) * a / 80.0 for a in AMOUNTS_PLANE]
            for m, t in zip(PAPER, at_80, strict=True)})


def test_feature_plane_rotation_agrees():
    rows = plane_rows()
    assert finding(rows, "converge with the features in view").agrees == "yes"
    slowest = finding(rows, "grows fastest")
    assert (slowest.figure, slowest.agrees) == ("5", "yes")
    assert slowest.measured == f"at the largest angle: PBVS 5.9 s, {SP} 4.79 s, {DEG} 4.8 s"
    onsets = finding(rows, "starts to exceed its initial value")
    assert (onsets.agrees, onsets.reason) == ("yes", "")
    assert onsets.measured == ("first angle where it exceeds the initial excursion by more "
                               f"than 10 px: PBVS 30°, {SP} 45°, {DEG} 55°")


def test_feature_plane_rotation_lost_feature_or_unconverged_run():
    rows = plane_rows()
    lost = [r | {"features_left_image": True} if (r["method"], r["amount"]) == ("deguchi", 40.0)
            else r for r in rows]
    assert finding(lost, "features in view").agrees == "no"
    stuck = [r | {"termination": "horizon", "time_to_convergence_s": None}
             if (r["method"], r["amount"]) == ("pbvs", 10.0) else r for r in rows]
    assert finding(stuck, "features in view").agrees == "no"


@pytest.mark.parametrize(("at_80", "agrees", "measured"), [
    ((5.9, 4.79, 6.0), "no", f"PBVS 5.9 s, {SP} 4.79 s, {DEG} 6 s"),
    ((5.9, 5.9, 4.8), "no", f"PBVS 5.9 s, {SP} 5.9 s, {DEG} 4.8 s"),  # a tie: not fastest
    # A law that never converged at the largest angle is the slowest of all.
    ((5.9, 4.79, None), "no", f"PBVS 5.9 s, {SP} 4.79 s, {DEG} never"),
    ((None, 4.79, 4.8), "yes", f"PBVS never, {SP} 4.79 s, {DEG} 4.8 s"),
])
def test_pbvs_slowest_at_the_largest_angle_or_not(at_80, agrees, measured):
    slowest = finding(plane_rows(at_80=at_80), "grows fastest")
    assert (slowest.agrees, slowest.measured) == (agrees, "at the largest angle: " + measured)


@pytest.mark.parametrize(("onsets", "agrees", "shown"), [
    ((30.0, 45.0, 70.0), "partly", f"PBVS 30°, {SP} 45°, {DEG} 70°"),  # 70° is 15° off
    ((45.0, 30.0, 55.0), "no", f"PBVS 45°, {SP} 30°, {DEG} 55°"),
    ((30.0, 45.0, math.inf), "partly", f"PBVS 30°, {SP} 45°, {DEG} never"),
])
def test_feature_excursion_onsets_out_of_place(onsets, agrees, shown):
    found = finding(plane_rows(onsets=onsets), "starts to exceed its initial value")
    assert found.agrees == agrees and found.measured.endswith(shown)
    assert ("not separated as in the paper's figure" in found.reason) == (agrees != "yes")


# --- Figs. 6 and 7: general motion ------------------------------------------------------

GENERAL = "general-motion"
AMOUNTS_GENERAL = np.arange(0.0, 90.0, 10.0)
LEAVES = "leave the image after"
KEPT = "keep the features in view"


def general_rows(*, pbvs_left_from=50.0, largest=(600.0, 256.0, 254.0), deguchi_left=False):
    """Each law's excursion rising linearly from 100 px at 0° to ``largest`` at 80°; PBVS's
    features out of the image from ``pbvs_left_from`` on."""
    return sweep(
        GENERAL, AMOUNTS_GENERAL,
        max_feature_excursion_px={m: 100.0 + (top - 100.0) * AMOUNTS_GENERAL / 80.0
                                  for m, top in zip(PAPER, largest, strict=True)},
        features_left_image={"pbvs": pbvs_left_from <= AMOUNTS_GENERAL,
                             "shortest-path": [False] * 9,
                             "deguchi": (80.0 if deguchi_left else 90.0) <= AMOUNTS_GENERAL})


def test_general_motion_agrees():
    rows = general_rows()
    leaves = finding(rows, LEAVES)
    assert (leaves.figure, leaves.agrees, leaves.reason) == ("6", "yes", "")
    assert leaves.measured == ("features first leave the image at 50°; PBVS's largest "
                               "excursion 600 px, half the image being 512 px")
    kept = finding(rows, KEPT)
    assert (kept.agrees, kept.measured) == ("yes", "no feature left the image")
    assert not [f for f in findings(rows) if f.figure == "7"]  # no trajectories given


@pytest.mark.parametrize(("left_from", "largest", "agrees"), [
    (math.inf, (480.0, 256.0, 254.0), "partly"),  # 480 > 1.5 × 256: the drift is there
    (math.inf, (350.0, 256.0, 254.0), "no"),  # 350 < 1.5 × 256 = 384
    # Faster than one of the two laws (400 > 1.5 × 200) is not faster than both (< 450).
    (math.inf, (400.0, 300.0, 200.0), "no"),
    (20.0, (600.0, 256.0, 254.0), "partly"),  # leaves, but long before 50°
])
def test_pbvs_features_not_leaving_near_50_degrees(left_from, largest, agrees):
    leaves = finding(general_rows(pbvs_left_from=left_from, largest=largest), LEAVES)
    assert leaves.agrees == agrees and "stays inside the 1024 × 1024 image" in leaves.reason
    start = ("no feature leaves the image up to 80°" if left_from == math.inf
             else f"features first leave the image at {left_from:g}°")
    assert leaves.measured == (f"{start}; PBVS's largest excursion {largest[0]:.0f} px, half "
                               "the image being 512 px")


def test_a_feature_lost_by_deguchi():
    kept = finding(general_rows(deguchi_left=True), KEPT)
    assert (kept.agrees, kept.measured) == ("no", "a feature left the image")


def trajectories(offsets: dict[str, float]) -> dict[str, dict[str, np.ndarray]]:
    """Two steps of two points per law; the farthest point ``offset`` px from the centre
    (512, 512), the others nearer on both axes (89 px: not a per-axis maximum)."""
    return {m: {"image_points": np.array([[512.0, 512.0, 600.0, 500.0],
                                          [512.0 - offset * 0.6, 512.0 + offset * 0.8,
                                           512.0, 512.0]])}
            for m, offset in offsets.items()}


@pytest.mark.parametrize(("offsets", "agrees"), [
    ({"pbvs": 332.0, "shortest-path": 223.0, "deguchi": 217.0}, "yes"),
    # Not similar: |300 − 217| = 83 px ≥ 25 % of 217 px.
    ({"pbvs": 332.0, "shortest-path": 300.0, "deguchi": 217.0}, "no"),
    ({"pbvs": 200.0, "shortest-path": 223.0, "deguchi": 217.0}, "no"),  # PBVS not widest
    ({"pbvs": 220.0, "shortest-path": 223.0, "deguchi": 217.0}, "no"),  # wider than one only
])
def test_image_trajectories(offsets, agrees):
    found = finding(general_rows(), "Image trajectories", trajectories(offsets))
    assert (found.figure, found.agrees) == ("7", agrees)
    assert found.measured == ("largest distance of a feature from the image centre: "
                              + ", ".join(
        f"{name} {offsets[m]:.0f} px" for name, m in
        (("PBVS", "pbvs"), (SP, "shortest-path"), (DEG, "deguchi"))))


def test_no_image_trajectory_finding_without_all_three_laws():
    # A study whose paper_methods leave out a law has no trajectory of it: no Fig. 7 claim.
    partial = trajectories({"pbvs": 332.0, "shortest-path": 223.0})
    assert [f.figure for f in findings(general_rows(), partial)] == ["6", "6"]


def test_the_sweep_end_is_the_one_swept():
    rows = [r for r in general_rows() if r["amount"] <= 60.0]
    leaves = finding([dict(r, features_left_image=False) for r in rows], LEAVES)
    assert leaves.reason.endswith("image up to 60°")


# --- Which findings the table gives -----------------------------------------------------

def test_only_tasks_swept_for_all_three_laws():
    rows = rotation_rows() + general_rows()
    assert [f.figure for f in findings(rows)] == ["2", "2", "6", "6"]
    without_deguchi = [r for r in rows if not (r["task"] == GENERAL
                                               and r["method"] == "deguchi")]
    assert [f.figure for f in findings(without_deguchi)] == ["2", "2"]
    assert findings([]) == []
