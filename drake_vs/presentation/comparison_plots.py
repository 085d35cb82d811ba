"""Several laws' runs of one task in one set of plots (``drake-vs plot --method a,b``): each
law's feature tracks side by side, and its error, distance and rotation from the goal and
camera path overlaid, each law in its colour (drake_vs.presentation.style)."""

import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from drake_vs.presentation.plots import (
    feature_tracks,
    position_from_goal,
    rotation_from_goal,
    write_plots,
)
from drake_vs.presentation.style import law_colour, law_label, save_figure
from drake_vs.simulation import metrics
from drake_vs.simulation.simulate import RunResult


def law_folder(method: str) -> str:
    """A folder name for a law's own plots: its method string, with anything but letters,
    digits, ``.``, ``_`` and ``-`` (the ``:`` of ``package.module:Name``) as ``_``."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", method)


# Each law's line style, in turn: laws that take the same path stay visible on each other.
LINE_STYLES = ("-", "--", ":", "-.")


def _line(k: int, result: RunResult) -> dict:
    method = result.scenario.method
    return {"color": law_colour(method), "label": law_label(method), "linewidth": 1.3,
            "linestyle": LINE_STYLES[k % len(LINE_STYLES)]}


def _overlay(axis, results: list[RunResult], values, ylabel: str, title: str, *,
             log: bool = False) -> None:
    for k, result in enumerate(results):
        (axis.semilogy if log else axis.plot)(result.t, values(result), **_line(k, result))
    axis.set_xlabel("t (s)")
    axis.set_ylabel(ylabel)
    axis.set_title(title, fontsize=9)
    axis.legend(fontsize=6)


def comparison(results: list[RunResult]):
    """One figure of several laws' runs on one task: a row of feature-track panels, one per
    law, above four overlays: the mean pixel error (log), the camera's distance ‖p_DC‖ and
    rotation angle ‖θu(R_DC)‖ from the goal, and its path in the goal frame D seen from
    the side (x against z, the goal at the origin)."""
    count = len(results)
    figure = plt.figure(figsize=(max(14.0, 3.3 * count), 7.6), layout="constrained")
    grid = figure.add_gridspec(2, 1, height_ratios=[1.15, 1.0])
    tracks = grid[0].subgridspec(1, count)
    for k, result in enumerate(results):
        axis = figure.add_subplot(tracks[k])
        feature_tracks(result, axis)
        axis.set_title(f"{law_label(result.scenario.method)}: {result.metrics.termination}",
                       fontsize=8, color=law_colour(result.scenario.method))
    below = grid[1].subgridspec(1, 4)
    axes = [figure.add_subplot(below[k]) for k in range(4)]
    first = results[0].scenario
    _overlay(axes[0], results,
             lambda r: metrics.mean_pixel_error(r.image_points, r.s_star),
             "mean pixel error (px)", "mean pixel error", log=True)
    axes[0].axhline(first.convergence_px, color="gray", linestyle="--", linewidth=0.8)
    _overlay(axes[1], results, lambda r: np.linalg.norm(position_from_goal(r), axis=1),
             "‖p_DC‖ (m)", "camera distance from the goal")
    _overlay(axes[2], results,
             lambda r: np.degrees(np.linalg.norm(rotation_from_goal(r), axis=1)),
             "‖θu(R_DC)‖ (deg)", "camera rotation from the goal")
    for k, result in enumerate(results):
        p_DC = position_from_goal(result)
        axes[3].plot(p_DC[:, 0], p_DC[:, 2], **_line(k, result))
    axes[3].plot([0.0], [0.0], "k*", markersize=8, label="goal")
    axes[3].set_aspect("equal", adjustable="datalim")
    axes[3].set_xlabel("x_D (m)")
    axes[3].set_ylabel("z_D (m), toward the target")
    axes[3].set_title("camera path in the goal frame (side view)", fontsize=9)
    axes[3].legend(fontsize=6)
    figure.suptitle(f"{first.task} {first.amount:g}: "
                    + ", ".join(law_label(r.scenario.method) for r in results), fontsize=10)
    return figure


def write_comparison(results: list[RunResult], folder: Path, *,
                     view_times: list[float] | None = None) -> list[Path]:
    """``folder``/comparison (PNG and SVG) and each law's own plots in
    ``folder``/<its method>/ (drake_vs.presentation.plots.write_plots); the paths."""
    folder = Path(folder)
    paths = save_figure(comparison(results), folder / "comparison", dpi=110)
    for result in results:
        paths += write_plots(result, folder / law_folder(result.scenario.method),
                             view_times=view_times)
    return paths
