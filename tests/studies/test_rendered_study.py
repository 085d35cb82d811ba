"""The rendered-camera study (drake_vs.studies.rendered): its defaults, its rows and its
report, on a small study run in this process."""

import pytest

from drake_vs.config import ConfigError
from drake_vs.presentation.rendered_report import rendered_report
from drake_vs.studies.dask_cluster import DaskConfig
from drake_vs.studies.executors import InProcess
from drake_vs.studies.rendered import RenderedStudy
from drake_vs.studies.robustness import run_robustness_study
from drake_vs.studies.study_file import load_study_file
from drake_vs.studies.sweeps import TaskSweep


def test_the_defaults_compare_the_analytic_and_the_rendered_camera_on_every_task():
    study = RenderedStudy()
    study.validate()
    assert [c.label for c in study.conditions] == ["analytic @ 30 Hz", "rendered @ 30 Hz"]
    assert "rendered: true" in study.conditions[1].overrides
    assert len({sweep.task for sweep in study.starts}) == 5
    assert len(study.runs()) == 2 * 10 * 7


def test_rows_and_report(tmp_path):
    study = RenderedStudy(methods=["pbvs"], starts=[TaskSweep("general-motion", [20.0])])
    rows = run_robustness_study(study, results_dir=tmp_path, dask=DaskConfig(),
                                executor=InProcess())
    analytic, rendered = (next(r for r in rows if r["condition"].startswith(kind))
                          for kind in ("analytic", "rendered"))
    assert analytic["termination"] == rendered["termination"] == "converged"
    assert analytic["measurement_error_p95_px"] < 1e-6  # a sampled exact image
    assert 0.0 < rendered["measurement_error_median_px"] < 0.5
    assert rendered["time_to_convergence_s"] == pytest.approx(
        analytic["time_to_convergence_s"], abs=0.1)
    report = rendered_report(study, rows, [])
    assert "| PBVS | rendered @ 30 Hz | 1/1 | 0 |" in report


def test_a_study_file_may_name_it_alone_and_its_errors_name_it():
    assert load_study_file(data="{rendered: {}}").rendered is not None
    with pytest.raises(ConfigError, match=r"rendered\.methods"):
        load_study_file(data="{rendered: {methods: [nonsense]}}")
