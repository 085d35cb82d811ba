"""The rendered-camera study's figures and report (docs/studies/rendered.md): each law with
the analytic and the rendered camera side by side, and what the tracker measured."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Patch

from drake_vs.presentation import style
from drake_vs.studies.rendered import RenderedStudy


def _rows_of(rows: list[dict], label: str, method: str) -> list[dict]:
    return [r for r in rows if r["condition"] == label and r["method"] == method]


def _median(values: list) -> float:
    defined = [v for v in values if v is not None and np.isfinite(v)]
    return float(np.median(defined)) if defined else float("nan")


def _cell(value: float, unit: str, scale: float = 1.0, digits: int = 2) -> str:
    return "—" if not np.isfinite(value) else f"{value * scale:.{digits}f} {unit}".strip()


def rendered_figures(study: RenderedStudy, rows: list[dict], folder: Path) -> list[Path]:
    """Per law and condition: the success rate and the median time to convergence; per law,
    the rendered camera's measurement error (median and 95th percentile)."""
    labels = [c.label for c in study.conditions]
    x = np.arange(len(study.methods))
    width = 0.8 / len(labels)
    figure, (rates, times, errors) = plt.subplots(1, 3, figsize=(15, 3.8),
                                                  layout="constrained")
    for i, label in enumerate(labels):
        mine = [_rows_of(rows, label, method) for method in study.methods]
        rate = [sum(r["termination"] == "converged" for r in m) / max(len(m), 1) for m in mine]
        time = [_median([r["time_to_convergence_s"] for r in m if r["termination"] == "converged"])
                for m in mine]
        offset = (i - (len(labels) - 1) / 2) * width
        hatch = None if i == 0 else "//"
        colours = [style.law_colour(method) for method in study.methods]
        rates.bar(x + offset, rate, width, color=colours, hatch=hatch, edgecolor="black")
        times.bar(x + offset, time, width, color=colours, hatch=hatch, edgecolor="black")
        median = [_median([r["measurement_error_median_px"] for r in m]) for m in mine]
        p95 = [_median([r["measurement_error_p95_px"] for r in m]) for m in mine]
        errors.bar(x + offset, p95, width, color="lightgrey", hatch=hatch, edgecolor="black")
        errors.bar(x + offset, median, width, color=colours, hatch=hatch, edgecolor="black")
    for axis, title in ((rates, "success rate"), (times, "median time to convergence (s)"),
                        (errors, "measurement error (px): median, 95th percentile (grey)")):
        axis.set_xticks(x, [style.law_label(m) for m in study.methods], rotation=30, ha="right",
                        fontsize=8)
        axis.set_title(title, fontsize=10)
    rates.set_ylim(0, 1.05)
    figure.legend(handles=[Patch(facecolor="white", edgecolor="black",
                                 hatch=None if i == 0 else "//", label=style.figure_text(label))
                           for i, label in enumerate(labels)],
                  loc="outside upper center", ncols=len(labels), fontsize=8)
    return style.save_figure(figure, folder / "rendered")


def rendered_report(study: RenderedStudy, rows: list[dict], figures: list[Path]) -> str:
    """A table per condition and law, and what changed from the first condition to each
    other one."""
    starts = sum(len(s.resolved_amounts()) for s in study.starts)
    lines = ["# The rendered camera", "",
             f"{style.counted(len(study.conditions), 'camera')} × "
             f"{style.counted(starts, 'starting pose')} × "
             f"{style.counted(len(study.methods), 'law')} = {style.counted(len(rows), 'run')}. "
             "Per law and camera: runs "
             "converged / runs, runs that lost a dot, the median time to convergence and "
             "final position error of the converged runs, and the camera's measurement error "
             "against the true image (median and 95th percentile over the runs' frames and "
             "dots, the median over runs).", "",
             "| law | camera | converged | dot lost | time (s) | final error | error median "
             "| error 95 % |", "|---|---|---|---|---|---|---|---|"]
    for method in study.methods:
        for condition in study.conditions:
            mine = _rows_of(rows, condition.label, method)
            converged = [r for r in mine if r["termination"] == "converged"]
            lost = sum(r["termination"] == "features_lost" for r in mine)
            time = _median([r["time_to_convergence_s"] for r in converged])
            final = _median([r["final_position_error_m"] for r in converged])
            median = _median([r["measurement_error_median_px"] for r in mine])
            p95 = _median([r["measurement_error_p95_px"] for r in mine])
            lines.append(
                f"| {style.law_cell(method)} | {style.markdown_text(condition.label)} | "
                f"{len(converged)}/{len(mine)} | "
                f"{lost} | {_cell(time, '')} | {_cell(final, 'mm', 1e3)} | "
                f"{_cell(median, 'px')} | {_cell(p95, 'px')} |")
    lines += ["", "## What changed", "", *_changes(study, rows)]
    lines += style.conditions_and_figures("Cameras", study.conditions, figures)
    return "\n".join(lines)


def _changes(study: RenderedStudy, rows: list[dict]) -> list[str]:
    """One line per law and later condition: the runs whose outcome differs from the first
    condition's at the same start, and the change of the median time to convergence."""
    first, *others = study.conditions
    found = []
    for condition in others:
        for method in study.methods:
            before = {(r["task"], r["amount"]): r for r in _rows_of(rows, first.label, method)}
            after = {(r["task"], r["amount"]): r for r in _rows_of(rows, condition.label, method)}
            differ = [f"{task} {amount:g}: {before[(task, amount)]['termination']} → "
                      f"{row['termination']}" for (task, amount), row in after.items()
                      if (task, amount) in before
                      and row["termination"] != before[(task, amount)]["termination"]]
            shift = [row["time_to_convergence_s"] - before[start]["time_to_convergence_s"]
                     for start, row in after.items() if start in before
                     and row["termination"] == before[start]["termination"] == "converged"]
            change = (f"time to convergence {np.median(shift):+.3f} s (median over "
                      f"{len(shift)} starts)" if shift else "no start converged under both")
            found.append(f"- {style.law_cell(method)}, {style.markdown_text(condition.label)}: "
                         + (f"{len(differ)} outcome(s) changed ({'; '.join(differ)}); "
                            if differ else "the same outcome from every start; ") + change)
    return found
