"""Convergence-domain studies: the same table whatever the number of workers."""

from drake_vs.api import run_studies
from drake_vs.studies.study_file import load_study_file


def test_same_seeds_same_table_with_one_and_two_workers(tmp_path):
    tables = []
    for workers in (1, 2):
        text = ("{domain: {methods: [pbvs, ibvs], sampling: {poses: 8, seed: 7}}, "
                "dask: {workers: WORKERS, batch_size: 3}}").replace("WORKERS", str(workers))
        study = load_study_file(data=[text])
        run_studies(study, tmp_path / f"w{workers}")
        tables.append((tmp_path / f"w{workers}" / "domain" / "runs.csv").read_text()
                      .splitlines())
    assert len(tables[0]) == 1 + 8 * 2
    assert tables[0] == tables[1]
    # Each pose's rows: every law, in the study's order.
    assert [line.split(",")[0] for line in tables[0][1:5]] == ["0", "0", "1", "1"]
