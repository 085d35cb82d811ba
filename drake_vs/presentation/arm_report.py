"""The arm study's figure and its section of the benchmark report: the paper's claim that
the shortest-path law avoids the joint limits an eye-in-hand arm reaches under image-based
and partitioned laws (Kyrki et al. 2004, abstract and Secs. I and VII)."""

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Patch

from drake_vs import registry
from drake_vs.presentation.style import law_cell, law_colour, law_label, save_figure
from drake_vs.studies.arm import ArmStudy, LimitSummary, summarise_limits

# The arm study's two sets of starts: (set, its label, the hatch of its bars).
SETS = (("sweep", "task sweeps", ""), ("random", "random poses", "//"))
# The laws the paper says drive the camera on complex Cartesian paths (its Secs. I, VII),
# and the one it says avoids the limits in most cases.
COMPLEX_PATH_LAWS = registry.laws_with("image")
(SHORTEST_PATH_LAW,) = registry.laws_with("straight")


def arm_figure(rows: list[dict], methods: list[str], stem: Path) -> list[Path]:
    """Per law: the fraction of reachable runs that reached a joint limit (95 % Wilson
    intervals), on the sweeps and on the random poses; the distribution of the smallest
    joint-limit margin; and which joint reached its limit."""
    figure, (fractions, margins, joints) = plt.subplots(1, 3, figsize=(15, 4.2),
                                                        layout="constrained")
    x = np.arange(len(methods))
    width = 0.38
    for offset, (set_name, label, hatch) in zip((-width / 2, width / 2), SETS, strict=True):
        summaries = summarise_limits(rows, methods, set_name)
        values = np.array([s.fraction for s in summaries])
        low = np.clip(values - np.array([s.interval[0] for s in summaries]), 0, None)
        high = np.clip(np.array([s.interval[1] for s in summaries]) - values, 0, None)
        fractions.bar(x + offset, np.nan_to_num(values), width, yerr=[low, high], capsize=3,
                      label=label, hatch=hatch, color=[law_colour(m) for m in methods],
                      edgecolor="black", linewidth=0.5)
    fractions.set_xticks(x, [law_label(m) for m in methods], rotation=30, ha="right",
                         fontsize=8)
    fractions.set_ylabel("runs that reached a joint limit")
    fractions.set_ylim(0, 1)
    fractions.legend(handles=[Patch(facecolor="white", edgecolor="black", hatch=hatch,
                                    label=label) for _, label, hatch in SETS], fontsize=8)
    fractions.set_title("fraction of reachable starts (95 % interval)", fontsize=10)

    data = [[r["min_joint_limit_margin"] for r in rows if r["method"] == m
             and r["min_joint_limit_margin"] is not None] for m in methods]
    margins.boxplot([d if d else [np.nan] for d in data], showfliers=False)
    margins.set_xticks(x + 1, [law_label(m) for m in methods], rotation=30, ha="right",
                       fontsize=8)
    margins.axhline(0.0, color="black", linewidth=0.8)
    margins.set_ylabel("smallest joint-limit margin (fraction of range)")
    margins.set_title("closest approach to a limit, all reachable runs", fontsize=10)

    summaries = summarise_limits(rows, methods)
    count = max((max(s.limiting_joints, default=0) for s in summaries), default=0)
    bottom = np.zeros(len(methods))
    for joint in range(1, count + 1):
        heights = np.array([s.limiting_joints.get(joint, 0) for s in summaries], float)
        if heights.any():
            joints.bar(x, heights, bottom=bottom, label=f"joint {joint}")
            bottom += heights
    joints.set_xticks(x, [law_label(m) for m in methods], rotation=30, ha="right",
                      fontsize=8)
    joints.set_ylabel("runs")
    joints.set_title("the joint whose limit was reached", fontsize=10)
    if count:
        joints.legend(fontsize=8)
    return save_figure(figure, stem)


def _percent(summary: LimitSummary) -> str:
    if not summary.reachable:
        return "—"
    return (f"{summary.reached_limit}/{summary.reachable} = {summary.fraction:.0%} "
            f"({summary.interval[0]:.0%}–{summary.interval[1]:.0%})")


def claim_verdict(rows: list[dict], methods: list[str]) -> tuple[str, str, str]:
    """(measured, agrees, why not) for the paper's claim, computed from the runs.

    It agrees when the shortest-path law reaches a limit in fewer than half of its reachable
    runs ("in most cases" it avoids them) and its 95 % interval lies wholly below that of
    every complex-path law in ``methods``.
    """
    by_law = {s.method: s for s in summarise_limits(rows, methods)}
    if SHORTEST_PATH_LAW not in by_law or not any(m in by_law for m in COMPLEX_PATH_LAWS):
        return "the study lacks the laws to compare", "—", ""
    shortest = by_law[SHORTEST_PATH_LAW]
    complex_path = [by_law[m] for m in COMPLEX_PATH_LAWS if m in by_law and by_law[m].reachable]
    if not shortest.reachable or not complex_path:
        return "no reachable start to compare on", "—", ""
    measured = f"{law_cell(SHORTEST_PATH_LAW)} {shortest.fraction:.0%} of reachable runs; " + (
        "; ".join(f"{law_cell(o.method)} {o.fraction:.0%}" for o in complex_path))
    avoids_mostly = shortest.fraction < 0.5
    fewer_than_complex = all(shortest.interval[1] < o.interval[0] for o in complex_path)
    why = []
    if not avoids_mostly:
        why.append("the shortest-path law reaches a limit in half of the runs or more")
    if not fewer_than_complex:
        why.append("its 95 % interval overlaps that of a complex-path law")
    return measured, "yes" if avoids_mostly and fewer_than_complex else "no", "; ".join(why)


def _arm_words(arm) -> str:
    """The arm of the study, with the source of its model, in words."""
    if arm.model_file:
        return f"the arm of `{arm.model_file}`"
    if arm.model == "panda":
        return ("a Franka Emika Panda (`drake_vs/models/panda.urdf`: Franka's modified DH "
                "table and limits, Gaz et al.'s inertias)")
    return ("a PUMA 560 (`drake_vs/models/puma560.urdf`: Corke and Armstrong-Hélouvry's DH "
            "parameters, the Robotics Toolbox joint limits)")


def arm_section(arm_study: ArmStudy, rows: list[dict], methods: list[str], figure: str,
                wall_time_s: float, ran: int) -> list[str]:
    """The report's section: set-up, the claim's verdict, a table per law."""
    arm = arm_study.arm
    measured, agrees, why = claim_verdict(rows, methods)
    goal = ", ".join(f"{v:g}" for v in arm.resolved_goal_deg())
    lines = [
        "## The paper's motivation, measured: joint limits on an eye-in-hand arm", "",
        "The paper argues that image-based and partitioned laws take the robot to its joint "
        "limits while the shortest-path law \"avoids the limits in most cases\" (abstract, "
        "Secs. I and VII), without measuring it. Here every law runs with the camera on the "
        f"flange of {_arm_words(arm)}, the camera 5 cm out along the "
        f"flange axis; the goal configuration is ({goal})° and the base is placed so that it "
        "puts the camera at the goal pose. Joint velocities come from the law's twist by "
        "damped least squares (exact away from singularities); the limits are not enforced, "
        "so a run that crosses one ends as `joint_limit`. Starts are reached by inverse "
        "kinematics from the goal configuration; a start the arm cannot reach within its "
        "limits is `unreachable` and left out. The scene is the standard set-up scaled by "
        f"{arm_study.scene_scale:g} (the images are unchanged) to fit the arm's reach; the "
        f"random poses are {arm_study.random_poses} draws of the convergence-domain "
        f"distribution (seed {arm_study.seed}), box scaled likewise, finite image plane. "
        f"{len(rows)} runs (`arm_runs.csv`); {ran} simulated by this call in "
        f"{wall_time_s:.1f} s.", "",
        "| claim | measured here | agrees | why not |", "|---|---|---|---|",
        "| Partitioned and image-based laws reach the joint limits; the shortest-path law "
        f"avoids them in most cases. | {measured} | {agrees} | {why} |", "",
        "Per law: runs that reached a joint limit / reachable runs (95 % Wilson interval); "
        "converged runs; median smallest joint-limit margin (fraction of the joint's range; "
        "negative: how far the unconstrained mapping went past a limit within the step that "
        "crossed it); median joint path length (rad); the joints whose limits were reached.",
        "",
        "| law | task sweeps | random poses | converged | unreachable | median margin | "
        "median joint path (rad) | joints |", "|---|---|---|---|---|---|---|---|",
    ]
    sweeps = {s.method: s for s in summarise_limits(rows, methods, "sweep")}
    randoms = {s.method: s for s in summarise_limits(rows, methods, "random")}
    for summary in summarise_limits(rows, methods):
        method = summary.method
        paths = sorted(r["joint_path_length_rad"] for r in rows if r["method"] == method
                       and r["joint_path_length_rad"] is not None)
        median_path = f"{paths[len(paths) // 2]:.2f}" if paths else "—"
        margin = ("—" if summary.median_min_margin is None
                  else f"{summary.median_min_margin:.3f}")
        joints = ", ".join(f"{j}: {n}" for j, n in summary.limiting_joints.items()) or "—"
        lines.append(
            f"| {law_cell(method)} | {_percent(sweeps[method])} | "
            f"{_percent(randoms[method])} | {summary.converged}/{summary.reachable} | "
            f"{summary.runs - summary.reachable} | {margin} | {median_path} | {joints} |")
    lines += ["", f"![joint limits](figures/{figure})", ""]
    if any(not math.isfinite(s.fraction) for s in summarise_limits(rows, methods)):
        lines += ["A law with no reachable start has no fraction (—).", ""]
    return lines
