"""The redundant-arm study's figure and report (docs/studies/redundancy.md), from its rows:
per arm and law, joint limits reached, torques saturated, twists lost and runs converged,
with 95 % Wilson intervals, and the paper's claim answered in words."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from drake_vs.presentation import style
from drake_vs.studies.redundant_arm import (
    LOST_TRACK_FRACTION,
    ArmSummary,
    Count,
    RedundantArmStudy,
    summarise_arms,
)

COMPLEX_PATH_LAWS = ("ibvs", "partitioned")


def redundancy_figures(study: RedundantArmStudy, rows: list[dict], folder: Path
                       ) -> list[Path]:
    """Per law, grouped by arm: the fraction of reachable runs that reached a joint limit,
    and the fraction that converged, with 95 % Wilson intervals."""
    labels = [c.label for c in study.conditions]
    summaries = summarise_arms(rows, labels, study.methods)
    figure, axes = plt.subplots(2, 1, figsize=(11, 6.5), layout="constrained", sharex=True)
    x = np.arange(len(study.methods))
    width = 0.8 / len(labels)
    colours = plt.get_cmap("tab10")
    for axis, what, ylabel in ((axes[0], "reached_limit", "reached a joint limit"),
                               (axes[1], "converged", "converged")):
        for i, label in enumerate(labels):
            counts = [getattr(s, what) for s in summaries if s.condition == label]
            values = np.array([c.fraction for c in counts])
            low = np.array([c.interval[0] for c in counts])
            high = np.array([c.interval[1] for c in counts])
            axis.bar(x - 0.4 + (i + 0.5) * width, np.nan_to_num(values), width,
                     yerr=[np.nan_to_num(np.clip(values - low, 0, None)),
                           np.nan_to_num(np.clip(high - values, 0, None))],
                     capsize=2, color=colours(i % 10), label=style.figure_text(label))
        axis.set_ylabel(f"fraction {ylabel}\n(reachable starts, 95 %)", fontsize=8)
        axis.set_ylim(0, 1.05)
    axes[1].set_xticks(x, [style.law_label(m) for m in study.methods], fontsize=8)
    handles, names = axes[0].get_legend_handles_labels()
    figure.legend(handles, names, loc="outside upper center", ncols=4, fontsize=7)
    return style.save_figure(figure, Path(folder) / "redundancy")


def _cell(count: Count) -> str:
    if count.runs == 0:
        return "–"
    low, high = count.interval
    return f"{count.count}/{count.runs} ({100 * low:.0f}–{100 * high:.0f} %)"


def _of(summaries: list[ArmSummary], condition: str, method: str) -> ArmSummary | None:
    return next((s for s in summaries if s.condition == condition and s.method == method),
                None)


def keeps_its_advantage(summaries: list[ArmSummary], condition: str, methods: list[str]
                        ) -> str:
    """Whether the shortest-path law reaches a joint limit less often than the complex-path
    laws on ``condition``, in words: with intervals apart, fewer but overlapping, or not."""
    own = _of(summaries, condition, "shortest-path")
    others = [s for s in (_of(summaries, condition, m) for m in COMPLEX_PATH_LAWS
                          if m in methods) if s is not None and s.reachable]
    if own is None or not own.reachable or not others:
        return f"{condition}: not judged (it needs the shortest-path law and IBVS or the " \
               "partitioned law, with reachable starts)"
    mine = own.reached_limit
    parts = [f"{style.law_name(s.method)} {s.reached_limit.count}/{s.reached_limit.runs}"
             for s in others]
    apart = all(mine.interval[1] < s.reached_limit.interval[0] for s in others)
    fewer = all(mine.fraction < s.reached_limit.fraction for s in others)
    more = [style.law_name(s.method) for s in others if mine.fraction > s.reached_limit.fraction]
    tied = [style.law_name(s.method) for s in others
            if mine.fraction == s.reached_limit.fraction]
    verdict = ("yes: its 95 % interval lies below theirs" if apart else
               "fewer, but the intervals overlap" if fewer else
               f"no: more often than {', '.join(more)}" if more else
               f"no: as often as {', '.join(tied)}")
    return (f"{condition}: the shortest-path law reached a joint limit in "
            f"{mine.count}/{mine.runs} runs, against {', '.join(parts)} — {verdict}")


def rescues(summaries: list[ArmSummary], study: RedundantArmStudy) -> list[str]:
    """For IBVS and the partitioned law: converged and limit-reaching runs on each arm
    without a secondary task against the same arm with each one."""
    lines = []
    for base, tasked in study.secondary_task_variants():
        for method in (m for m in COMPLEX_PATH_LAWS if m in study.methods):
            first = _of(summaries, base, method)
            if first is None or not first.reachable:
                continue
            steps = [f"{label}: converged {s.converged.count}/{s.converged.runs}, limit "
                     f"{s.reached_limit.count}" for label in tasked
                     if (s := _of(summaries, label, method)) is not None]
            lines.append(f"- {style.law_cell(method)} — {style.markdown_text(base)}: "
                         f"converged {first.converged.count}/{first.converged.runs}, limit "
                         f"{first.reached_limit.count}; "
                         + style.markdown_text("; ".join(steps)))
    return lines


def redundancy_report(study: RedundantArmStudy, rows: list[dict], figures: list[Path]) -> str:
    """The table per arm and law, the two answers, the arms' fields and the figures."""
    labels = [c.label for c in study.conditions]
    summaries = summarise_arms(rows, labels, study.methods)
    starts = sum(len(s.resolved_amounts()) for s in study.starts)
    lines = [
        "# The paper's claim on a redundant arm with dynamics", "",
        f"{style.counted(len(labels), 'arm')} × {style.counted(starts, 'starting pose')} × "
        f"{style.counted(len(study.methods), 'law')} = {style.counted(len(rows), 'run')}, in "
        "the arm study's scene (the standard set-up scaled by 0.3). Each count is over the "
        "starts the arm can reach within its limits, with its 95 % Wilson interval: runs "
        "that reached a joint limit, that saturated a torque (dynamics only), that lost track "
        f"of the law's twist (more than {LOST_TRACK_FRACTION:.0%} of its largest norm once "
        "the velocity loop settled) and that converged.", "",
        "| arm | law | reachable | joint limit | torque saturated | lost track | converged |",
        "|---|---|---|---|---|---|---|"]
    for s in summaries:
        lines.append(f"| {style.markdown_text(s.condition)} | {style.law_cell(s.method)} | "
                     f"{s.reachable}/{s.runs} | {_cell(s.reached_limit)} | "
                     f"{_cell(s.saturated)} | {_cell(s.lost_track)} | {_cell(s.converged)} |")
    plain = study.plain_arms()
    lines += ["", "## Does the shortest-path law keep its advantage?", ""]
    lines += [f"- {style.markdown_text(keeps_its_advantage(summaries, label, study.methods))}"
              for label in plain]
    lines += ["", "## Does the joint-limit task rescue IBVS and the partitioned law?", ""]
    lines += rescues(summaries, study) or ["- not judged: no Panda arm without and with a "
                                           "secondary task, or neither law"]
    lines += style.conditions_and_figures("Arms", study.conditions, figures)
    return "\n".join(lines)
