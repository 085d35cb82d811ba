"""The rendered-camera study (drake_vs.studies.rendered): its defaults, its rows and its
report, on a small study run in this process."""

import csv

import pytest

from drake_vs.api import run_studies
from drake_vs.config.scenario import ConfigError
from drake_vs.studies.rendered import RenderedStudy
from drake_vs.studies.study_file import load_study_file


def test_the_defaults_compare_the_analytic_and_the_rendered_camera_on_every_task():
    study = RenderedStudy()
    study.validate()
    assert [c.label for c in study.conditions] == ["analytic @ 30 Hz", "rendered @ 30 Hz"]
    assert "rendered: true" in study.conditions[1].overrides
    assert len({sweep.task for sweep in study.starts}) == 5
    assert len(study.runs()) == 2 * 10 * 7


def test_a_study_end_to_end_on_a_dask_worker(tmp_path):
    # A Dask worker runs tasks in threads of its own: the rendering works there too.
    study = load_study_file(data=["""
rendered:
  methods: [pbvs]
  starts: [{task: general-motion, amounts: [20]}]
  scenario: {camera: {image_size_px: [512, 512], principal_point_px: [256, 256], focal_px: 400}}
dask: {workers: 1, batch_size: 1}
"""])
    paths = run_studies(study, tmp_path)
    with open(tmp_path / "rendered" / "runs.csv", newline="") as file:
        rows = {row["condition"]: row for row in csv.DictReader(file)}
    analytic, rendered = rows["analytic @ 30 Hz"], rows["rendered @ 30 Hz"]
    assert analytic["termination"] == rendered["termination"] == "converged"
    assert float(analytic["measurement_error_p95_px"]) < 1e-6  # a sampled exact image
    assert 0.0 < float(rendered["measurement_error_median_px"]) < 0.5
    assert float(rendered["time_to_convergence_s"]) == pytest.approx(
        float(analytic["time_to_convergence_s"]), abs=0.1)
    report = (tmp_path / "rendered" / "REPORT.md").read_text()
    assert "| PBVS | rendered @ 30 Hz | 1/1 | 0 |" in report
    assert any(path.suffix == ".png" for path in paths)


def test_a_study_file_may_name_it_alone_and_its_errors_name_it():
    assert load_study_file(data="{rendered: {}}").rendered is not None
    with pytest.raises(ConfigError, match=r"rendered\.methods"):
        load_study_file(data="{rendered: {methods: [nonsense]}}")
