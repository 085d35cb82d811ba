"""The figures and reports of the convergence-domain and robustness studies (the rendered
study's are ``drake_vs.presentation.rendered_report``'s), drawn from their table rows."""

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from drake_vs.presentation.style import (
    conditions_and_figures,
    counted,
    figure_text,
    law_cell,
    law_colour,
    law_label,
    markdown_text,
    save_figure,
)
from drake_vs.studies.domain import DomainStudy
from drake_vs.studies.robustness import RobustnessStudy
from drake_vs.studies.statistics import OUTCOMES, success_map, summarise


def domain_figures(study: DomainStudy, rows: list[dict], folder: Path) -> list[Path]:
    """Success rates with 95 % intervals and failure reasons; distributions of time to
    convergence and path length ratio; success maps over rotation angle × distance."""
    summaries = summarise(rows, study.methods)
    names = [law_label(s.method) for s in summaries]
    paths = []
    figure, (rates, reasons) = plt.subplots(1, 2, figsize=(11, 3.8), layout="constrained")
    x = np.arange(len(summaries))
    values = np.array([s.rate for s in summaries])
    low = np.clip(values - np.array([s.interval[0] for s in summaries]), 0.0, None)
    high = np.clip(np.array([s.interval[1] for s in summaries]) - values, 0.0, None)
    rates.bar(x, values, yerr=[low, high], capsize=4,
              color=[law_colour(s.method) for s in summaries])
    rates.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
    rates.set_ylabel("success rate (95 % interval)")
    rates.set_ylim(0, 1)
    bottom = np.zeros(len(summaries))
    for outcome in OUTCOMES:
        counts = np.array([s.outcomes[outcome] / max(s.runs, 1) for s in summaries])
        reasons.bar(x, counts, bottom=bottom, label=outcome.replace("_", " "))
        bottom += counts
    reasons.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
    reasons.set_ylabel("fraction of runs")
    reasons.legend(fontsize=7)
    paths += save_figure(figure, folder / "success_and_outcomes")

    figure, (times, ratios) = plt.subplots(1, 2, figsize=(11, 3.6), layout="constrained")
    for method in study.methods:
        converged = [r for r in rows if r["method"] == method and r["termination"] == "converged"]
        color = law_colour(method)
        t = [r["time_to_convergence_s"] for r in converged if r["time_to_convergence_s"]]
        ratio = [r["path_length_ratio"] for r in converged if r["path_length_ratio"]]
        if t:
            times.hist(t, bins=30, histtype="step", color=color, label=law_label(method))
        if ratio:
            # A straight path's ratio may round to just below 1: it counts in the first bin.
            ratios.hist(np.clip(ratio, 1.0, 5.0), bins=np.linspace(1, 5, 41), histtype="step",
                        color=color, label=law_label(method))
    times.set_xlabel("time to convergence (s), converged runs")
    ratios.set_xlabel("path length ratio (clipped at 5), converged runs")
    for axis in (times, ratios):
        axis.set_ylabel("runs")
    times.legend(fontsize=7)
    paths += save_figure(figure, folder / "distributions")

    rotation_edges = np.linspace(0.0, 180.0, study.map_rotation_bins + 1)
    distances = [r["distance_m"] for r in rows]
    distance_edges = np.linspace(min(distances), max(distances) + 1e-9,
                                 study.map_distance_bins + 1)
    columns = min(4, len(study.methods))
    lines = math.ceil(len(study.methods) / columns)
    figure, axes = plt.subplots(lines, columns, figsize=(3.3 * columns, 3.0 * lines),
                                squeeze=False, layout="constrained")
    image = None
    for axis, method in zip(axes.flat, study.methods, strict=False):
        fraction, _ = success_map(rows, method, rotation_edges, distance_edges)
        image = axis.pcolormesh(distance_edges, rotation_edges, fraction, vmin=0, vmax=1,
                                cmap="viridis")
        axis.set_title(law_label(method), fontsize=9)
        axis.set_xlabel("distance to target (m)")
        axis.set_ylabel("initial rotation (deg)")
    for axis in list(axes.flat)[len(study.methods):]:
        axis.set_visible(False)
    if image is not None:
        figure.colorbar(image, ax=axes, label="success rate")
    paths += save_figure(figure, folder / "success_maps")
    return paths


def domain_report(study: DomainStudy, rows: list[dict], figures: list[Path]) -> str:
    summaries = summarise(rows, study.methods)
    sampling = study.sampling
    lines = [
        "# Convergence domain", "",
        f"{counted(sampling.poses, 'starting pose')} × {counted(len(study.methods), 'law')} "
        f"= {counted(len(rows), 'run')}, on "
        "the finite image plane. Poses, relative to the goal: the camera centre uniform in "
        f"the box {sampling.translation_min_m} … {sampling.translation_max_m} m, aimed at "
        f"the object origin, rolled by up to ±{sampling.max_roll_deg:g}° and tilted by up to "
        f"{sampling.max_tilt_deg:g}°; kept only with the whole target in view; seed "
        f"{sampling.seed} (drake_vs/studies/sampling.py)." + (
            " Pose-based laws on the true pose." if study.oracle_pose else ""), "",
        "| law | success | 95 % interval | time to convergence s (10/50/90 %) | path length "
        "ratio (10/50/90 %) | " + " | ".join(o.replace("_", " ") for o in OUTCOMES) + " |",
        "|---" * (5 + len(OUTCOMES)) + "|",
    ]
    for s in summaries:
        none = "no run converged" if s.runs and not s.successes else "no runs" if not s.runs \
            else "none recorded"
        times, ratios = (" / ".join(f"{v:.{digits}f}" for v in values)
                         if all(math.isfinite(v) for v in values) else none
                         for values, digits in ((s.time_quantiles, 2),
                                                (s.path_ratio_quantiles, 3)))
        rate = (f"{s.rate:.1%} | {s.interval[0]:.1%} – {s.interval[1]:.1%}" if s.runs
                else "no runs | —")
        lines.append(f"| {law_cell(s.method)} | {rate} | {times} | {ratios} | "
                     + " | ".join(str(s.outcomes[o]) for o in OUTCOMES) + " |")
    lines += ["", "## Figures", ""] + [f"- [{p.name}](figures/{p.name})" for p in figures
                                       if p.suffix == ".png"] + [""]
    return "\n".join(lines)


def robustness_figures(study: RobustnessStudy, rows: list[dict], folder: Path) -> list[Path]:
    """Success rate and median time to convergence per condition and law, as heat maps."""
    labels = [c.label for c in study.conditions]
    rate = np.full((len(labels), len(study.methods)), np.nan)
    median = np.full_like(rate, np.nan)
    for i, label in enumerate(labels):
        for j, method in enumerate(study.methods):
            mine = [r for r in rows if r["condition"] == label and r["method"] == method]
            converged = [r["time_to_convergence_s"] for r in mine
                         if r["termination"] == "converged"]
            rate[i, j] = len(converged) / len(mine) if mine else np.nan
            median[i, j] = np.median(converged) if converged else np.nan
    figure, axes = plt.subplots(1, 2, figsize=(12, 0.35 * len(labels) + 2.5),
                                layout="constrained")
    for axis, values, title in ((axes[0], rate, "success rate"),
                                (axes[1], median, "median time to convergence (s)")):
        image = axis.imshow(values, aspect="auto", cmap="viridis")
        axis.set_xticks(range(len(study.methods)),
                        [law_label(m) for m in study.methods], rotation=30, ha="right",
                        fontsize=8)
        axis.set_yticks(range(len(labels)), [figure_text(label) for label in labels],
                        fontsize=8)
        axis.set_title(title, fontsize=10)
        for (i, j), value in np.ndenumerate(values):
            if np.isfinite(value):
                axis.text(j, i, f"{value:.2f}", ha="center", va="center", fontsize=6,
                          color="white")
        figure.colorbar(image, ax=axis)
    return save_figure(figure, folder / "robustness")


def robustness_report(study: RobustnessStudy, rows: list[dict], figures: list[Path]) -> str:
    starts = sum(len(s.resolved_amounts()) for s in study.starts)
    lines = ["# Robustness", "",
             f"{counted(len(study.conditions), 'camera condition')} × "
             f"{counted(starts, 'starting pose')} (the benchmark's tasks) × "
             f"{counted(len(study.methods), 'law')} = {counted(len(rows), 'run')}. Each cell: "
             "runs converged / runs, median time to convergence (s).", "",
             "| condition | " + " | ".join(law_cell(m) for m in study.methods) + " |",
             "|---" * (len(study.methods) + 1) + "|"]
    for condition in study.conditions:
        cells = []
        for method in study.methods:
            mine = [r for r in rows if r["condition"] == condition.label
                    and r["method"] == method]
            times = [r["time_to_convergence_s"] for r in mine if r["termination"] == "converged"]
            median = f"{np.median(times):.2f}" if times else "—"
            cells.append(f"{len(times)}/{len(mine)}, {median}")
        lines.append(f"| {markdown_text(condition.label)} | " + " | ".join(cells) + " |")
    lines += conditions_and_figures("Conditions", study.conditions, figures)
    return "\n".join(lines)
