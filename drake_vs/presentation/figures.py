"""Figures of a study, laid out like the paper's Figs. 2–7 (matplotlib, PNG and SVG)."""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from drake_vs.config.camera import PinholeCamera
from drake_vs.config.tasks import TASKS
from drake_vs.presentation.style import law_colour, law_label, law_marker, save_figure

# The paper's figure number of each task, and the metrics it plots.
FIGURES = {
    "optical-axis-rotation": (2, ["time_to_convergence_s", "max_feature_excursion_px"]),
    "optical-axis-translation": (3, ["time_to_convergence_s", "max_feature_excursion_px"]),
    "y-axis-rotation": (4, ["time_to_convergence_s", "max_feature_excursion_px",
                            "max_camera_excursion_m", "max_camera_rotation_deg"]),
    "feature-plane-rotation": (5, ["time_to_convergence_s", "max_feature_excursion_px"]),
    "general-motion": (6, ["time_to_convergence_s", "max_feature_excursion_px"]),
}
LABELS = {
    "time_to_convergence_s": "time to convergence (s)",
    "max_feature_excursion_px": "max. feature excursion (px)",
    "max_camera_excursion_m": "max. camera translation (m)",
    "max_camera_rotation_deg": "max. camera rotation (deg)",
}


def series(rows: list[dict], task: str, method: str, column: str
           ) -> tuple[np.ndarray, np.ndarray]:
    """(amounts, values) of one column for one task and law, NaN where the value is None."""
    selected = sorted((r for r in rows if r["task"] == task and r["method"] == method),
                      key=lambda r: r["amount"])
    amounts = np.array([float(r["amount"]) for r in selected])
    values = np.array([np.nan if r[column] is None else float(r[column]) for r in selected])
    return amounts, values


def task_figure(rows: list[dict], task: str, methods: list[str], stem: Path) -> list[Path]:
    """One task's metrics against the amount, one panel per metric, one line per law.

    A run that never converged has no time to convergence: its point is left out and marked
    by a cross at the bottom of the panel.
    """
    number, columns = FIGURES[task]
    figure, axes = plt.subplots(1, len(columns), figsize=(4.2 * len(columns), 3.4),
                                squeeze=False, layout="constrained")
    for axis, column in zip(axes[0], columns, strict=True):
        for method in methods:
            color = law_colour(method)
            amounts, values = series(rows, task, method, column)
            axis.plot(amounts, values, marker=law_marker(method), markersize=3.5, color=color,
                      label=law_label(method))
            if column == "time_to_convergence_s":
                never = amounts[np.isnan(values)]
                axis.plot(never, np.zeros_like(never), linestyle="none", marker="x",
                          color=color, markersize=7)
        axis.set_xlabel(f"{task.replace('-', ' ')} ({TASKS[task].unit})")
        axis.set_ylabel(LABELS[column])
        axis.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=7)
    figure.suptitle(f"Fig. {number}: {task.replace('-', ' ')} (x at 0 s: never converged)",
                    fontsize=10)
    return save_figure(figure, stem)


def trajectory_figure(trajectories: dict[str, dict[str, np.ndarray]], methods: list[str],
                      camera: PinholeCamera, title: str, stem: Path) -> list[Path]:
    """The image trajectories of the features, one panel per law, with the image border."""
    figure, axes = plt.subplots(1, len(methods), figsize=(4.0 * len(methods), 4.2),
                                squeeze=False, layout="constrained")
    width, height = camera.image_size_px
    for axis, method in zip(axes[0], methods, strict=True):
        data = trajectories[method]
        uv = data["image_points"].reshape(len(data["t"]), -1, 2)
        goal = data["s_star"].reshape(-1, 2)
        for i in range(uv.shape[1]):
            axis.plot(uv[:, i, 0], uv[:, i, 1], color=law_colour(method), linewidth=1.0)
        axis.plot(uv[0, :, 0], uv[0, :, 1], "ko", markersize=4, label="start")
        axis.plot(goal[:, 0], goal[:, 1], "k*", markersize=7, label="goal")
        axis.add_patch(plt.Rectangle((0, 0), width, height, fill=False, color="black",
                                     linewidth=1.5))
        low = min(-50.0, float(np.nanmin(uv)) - 20)
        high = max(width + 50.0, float(np.nanmax(uv)) + 20)
        axis.set_xlim(low, high)
        axis.set_ylim(high, low)  # image v grows downward
        axis.set_aspect("equal")
        axis.set_title(law_label(method), fontsize=9)
        axis.set_xlabel("u (px)")
        axis.set_ylabel("v (px)")
    axes[0][0].legend(fontsize=7, loc="upper right")
    figure.suptitle(title, fontsize=10)
    return save_figure(figure, stem)
