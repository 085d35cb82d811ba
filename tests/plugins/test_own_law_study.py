"""The example law (examples/drake_vs_example) in the studies: ``drake-vs reproduce`` writes
its rows, names it in REPORT.md and draws it in a colour of its own; a convergence-domain
study on Dask runs it on the workers; and a worker that cannot import a law stops the study
with one line (docs/own-law.md)."""

import csv
import importlib.util
import os
import re
from pathlib import Path

import pytest
from support.own_law import LAW

from drake_vs import ConfigError, cli
from drake_vs.presentation.style import LAWS, law_colour
from drake_vs.studies.dask_cluster import DaskConfig
from drake_vs.studies.domain import DomainStudy, run_domain_study
from drake_vs.studies.sampling import PoseSampling

AMOUNTS = [30.0, 90.0, 150.0]
STUDY = f"""\
methods: [pbvs, {LAW}]
paper_methods: [pbvs]
tasks: [{{task: optical-axis-rotation, amounts: [{", ".join(f"{a:g}" for a in AMOUNTS)}]}}]
trajectory_task: optical-axis-rotation
trajectory_amount: 90
arm: null
workers: 1
"""


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory) -> Path:
    """The folder of ``drake-vs reproduce --config`` a study of PBVS and the example law."""
    folder = tmp_path_factory.mktemp("reproduce")
    (folder / "study.yaml").write_text(STUDY, encoding="utf-8")
    assert cli.main(["reproduce", "--out", str(folder), "--config",
                     str(folder / "study.yaml")]) == 0
    return folder


def test_reproduce_writes_the_laws_rows(reproduced):
    with open(reproduced / "runs.csv", newline="", encoding="utf-8") as file:
        rows = list(csv.DictReader(file))
    by_law = {method: {float(r["amount"]): r for r in rows if r["method"] == method}
              for method in ("pbvs", LAW)}
    assert sorted(by_law[LAW]) == AMOUNTS and sorted(by_law["pbvs"]) == AMOUNTS
    assert len(rows) == 2 * len(AMOUNTS)
    for amount in AMOUNTS:
        law, pbvs = by_law[LAW][amount], by_law["pbvs"][amount]
        assert law["termination"] == pbvs["termination"] == "converged"
        assert float(law["time_to_convergence_s"]) == pytest.approx(
            float(pbvs["time_to_convergence_s"]) / 2.0, rel=1e-3)


def test_reproduce_names_the_law_in_the_report(reproduced):
    report = (reproduced / "REPORT.md").read_text(encoding="utf-8")
    assert f"Laws: PBVS, {LAW}." in report
    header, = [line for line in report.splitlines() if line.startswith("| amount |")]
    assert header == f"| amount | PBVS | {LAW} |"


def _strokes(svg: str) -> set[str]:
    return set(re.findall(r"stroke: (#[0-9a-f]{6})", svg))


def test_the_figures_draw_the_law_in_a_colour_of_its_own(reproduced):
    colour = law_colour(LAW)
    assert colour not in {style.colour for style in LAWS.values()}
    figures = reproduced / "figures"
    all_laws = (figures / "fig2_optical_axis_rotation_all_laws.svg").read_text(encoding="utf-8")
    paper = (figures / "fig2_optical_axis_rotation.svg").read_text(encoding="utf-8")
    assert colour in _strokes(all_laws) and LAWS["pbvs"].colour in _strokes(all_laws)
    assert LAW in all_laws  # its legend entry
    assert colour not in _strokes(paper) and LAW not in paper  # not one of the paper's laws
    assert (figures / "fig2_optical_axis_rotation_all_laws.png").stat().st_size > 0


@pytest.fixture(scope="module")
def client(dask_client):
    """A local Dask cluster of one worker, started before any test changes sys.path."""
    return dask_client


def test_a_domain_study_on_dask_runs_the_law(tmp_path, client):
    study = DomainStudy(methods=["pbvs", LAW], sampling=PoseSampling(poses=3, seed=5))
    rows = run_domain_study(study, results_dir=tmp_path, dask=DaskConfig(workers=1),
                            client=client)
    assert len(rows) == 6 and len({row["key"] for row in rows}) == 6
    for pose in {row["pose"] for row in rows}:
        pbvs, = [r for r in rows if r["pose"] == pose and r["method"] == "pbvs"]
        law, = [r for r in rows if r["pose"] == pose and r["method"] == LAW]
        assert law["estimator"] == pbvs["estimator"] == "true-pose"  # the study's oracle pose
        assert law["termination"] == pbvs["termination"]
        if pbvs["termination"] == "converged":  # the same path, twice as fast
            assert law["time_to_convergence_s"] == pytest.approx(
                pbvs["time_to_convergence_s"] / 2.0, rel=1e-3)
    assert any(row["termination"] == "converged" for row in rows)


LOCAL_LAW = '''\
from drake_vs.control import PbvsController


def law(*, X_OD, gain):
    return PbvsController(X_OD=X_OD, gain=gain)
'''


def _finds(module: str) -> bool:
    """Whether this process can import ``module``."""
    return importlib.util.find_spec(module) is not None


def test_a_worker_that_cannot_import_the_law_is_one_config_error(tmp_path, client,
                                                                   monkeypatch):
    # The law's module is on this process's path only: the worker, started before, has not.
    module = f"law_only_here_{os.getpid()}"
    (tmp_path / "laws").mkdir()
    (tmp_path / "laws" / f"{module}.py").write_text(LOCAL_LAW, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path / "laws"))
    assert _finds(module)
    assert not any(client.run(_finds, module).values()), "the worker can import the law"
    name = f"{module}:law"
    study = DomainStudy(methods=[name], sampling=PoseSampling(poses=2, seed=5))
    with pytest.raises(ConfigError) as error:
        run_domain_study(study, results_dir=tmp_path / "study", dask=DaskConfig(workers=1),
                         client=client)
    message = str(error.value)
    assert "\n" not in message
    assert re.search(rf"^on .+, process \d+: law {name!r}: cannot import {module}: "
                     rf"ModuleNotFoundError: No module named {module!r}$", message), message
