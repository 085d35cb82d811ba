"""The convergence-domain study's figures (drake_vs.presentation.study_reports)."""

from pathlib import Path

import numpy as np

from drake_vs.presentation import study_reports
from drake_vs.studies.domain import DomainStudy


def _row(pose: int, ratio: float) -> dict:
    return {"pose": pose, "method": "pbvs", "termination": "converged",
            "time_to_convergence_s": 5.0, "path_length_ratio": ratio,
            "rotation_deg": 10.0 * pose, "distance_m": 1.0 + 0.1 * pose}


def test_straight_paths_rounded_below_one_are_counted(monkeypatch, tmp_path: Path):
    # A straight path's length ratio can come out as 1 - 2e-16; every converged run must
    # still be in the histogram of path length ratios (7 is clipped into the last bin).
    figures = []
    monkeypatch.setattr(study_reports, "save_figure",
                        lambda figure, stem: figures.append(figure) or [stem])
    rows = [_row(0, 1.0 - 2e-16), _row(1, 1.0 - 2e-16), _row(2, 1.0), _row(3, 7.0)]
    study_reports.domain_figures(DomainStudy(methods=["pbvs"]), rows, tmp_path)
    ratios = figures[1].axes[1]
    (outline,) = ratios.patches  # one law: one step outline
    heights = outline.get_xy()[:, 1]
    assert np.max(heights) == 3.0  # the three straight paths, in the first bin
