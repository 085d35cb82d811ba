"""Study tables: one row projection for every study, and the CSV text of its rows."""

import csv
import io
import math

from drake_vs.studies.tables import (
    ACCURACY_COLUMNS,
    ARM_COLUMNS,
    ARM_TABLE_COLUMNS,
    DOMAIN_COLUMNS,
    ROBUSTNESS_COLUMNS,
    TABLE_COLUMNS,
    columns_csv,
    format_cell,
    run_row,
    table_csv,
)

# A free camera's record as RunResult.summary() writes it (hand-made values).
RECORD = {
    "method": "shortest-path", "estimator": "fiore", "task": "general-motion", "amount": 60.0,
    "time_to_convergence_s": 2.5, "max_feature_excursion_px": 310.25,
    "max_camera_excursion_m": 0.125, "max_camera_rotation_deg": 60.0,
    "path_length_ratio": 1.0000000000000002, "max_path_deviation_m": 0.0,
    "features_left_image": False, "termination": "converged",
    "termination_message": "converged at t = 2.5 s", "initial_feature_excursion_px": 300.5,
    "camera_path_length_m": 1.25,
    "simulated_time_s": 2.5, "final_mean_pixel_error_px": 0.99, "integrator_steps": 41,
    "derivative_evaluations": 290, "wall_time_s": 0.031, "key": "a stale key",
}


def test_a_row_is_labels_then_the_record_then_the_key():
    row = run_row(RECORD, "k123", {"condition": "noisy"})
    assert next(iter(row)) == "condition" and list(row)[-1] == "key"
    assert row["condition"] == "noisy"
    assert row["key"] == "k123"  # the store's key, not a key inside the record
    for column in TABLE_COLUMNS[:-1]:
        assert row[column] == RECORD[column], column
    assert all(row[column] is None for column in ARM_COLUMNS)  # a free camera
    assert all(row[column] is None for column in ACCURACY_COLUMNS)  # an older record
    assert "wall_time_s" not in row and "termination_message" not in row
    assert len(row) == 1 + len(TABLE_COLUMNS) + len(ACCURACY_COLUMNS) + len(ARM_COLUMNS)


def test_an_arm_row_carries_the_arm_metrics_and_an_unreachable_start_has_none():
    arm = {"min_joint_limit_margin": -0.002, "limiting_joint": 3, "joint_limit_reached": True,
           "joint_limit_time_s": 1.75}
    row = run_row(RECORD | arm, "k9", {"set": "random", "pose": 4, "rotation_deg": 33.0,
                                       "distance_m": 0.5})
    assert [row[c] for c in ARM_COLUMNS[:4]] == [-0.002, 3, True, 1.75]
    assert row["min_manipulability"] is None
    unreachable = run_row({"method": "ibvs", "termination": "unreachable"}, "k10")
    assert unreachable["termination"] == "unreachable"
    assert unreachable["time_to_convergence_s"] is None
    assert unreachable["min_joint_limit_margin"] is None


def test_each_table_takes_its_columns_from_the_one_row():
    row = run_row(RECORD, "k1", {"condition": "ideal"})
    text = columns_csv([row], ROBUSTNESS_COLUMNS)
    assert text.splitlines()[1] == (
        "ideal,general-motion,60.0,shortest-path,fiore,2.5,310.25,0.125,60.0,"
        "1.0000000000000002,0.0,false,converged,300.5,0.99,1.25,2.5,41,290,k1")
    assert table_csv([row]).splitlines()[1] == text.splitlines()[1].removeprefix("ideal,")
    assert ARM_TABLE_COLUMNS[:4] == ["set", "pose", "rotation_deg", "distance_m"]
    assert DOMAIN_COLUMNS[-len(TABLE_COLUMNS):] == TABLE_COLUMNS


def test_cells():
    assert format_cell(None) == ""
    assert format_cell(True) == "true" and format_cell(False) == "false"
    assert format_cell(0.1 + 0.2) == "0.30000000000000004"  # exact: floats read back equal
    assert format_cell(math.nan) == "" and format_cell(math.inf) == ""
    assert format_cell(7) == "7"
    text = columns_csv([{"label": "focal +5%, 30 Hz", "value": 1.5}], ["label", "value"])
    assert text == 'label,value\n"focal +5%, 30 Hz",1.5\n'
    assert list(csv.reader(io.StringIO(text)))[1] == ["focal +5%, 30 Hz", "1.5"]
