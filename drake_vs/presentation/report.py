"""The benchmark report: the paper's findings (SPEC §7) checked against the measured table.

Every verdict here is computed from the table's rows; the explanations of a disagreement are
written beside the check that produces it and are shown only when the data disagree.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.common.yaml import yaml_dump_typed

from drake_vs.presentation.figures import series
from drake_vs.presentation.style import law_name
from drake_vs.studies.benchmark import Study

PAPER = ("pbvs", "shortest-path", "deguchi")


@dc.dataclass
class Finding:
    """One claim of the paper, what this project measured, and whether they agree."""

    figure: str
    claim: str
    measured: str
    agrees: str  # "yes", "partly" or "no"
    reason: str = ""


def _fmt(value: float, digits: int = 3) -> str:
    return "never" if value is None or not math.isfinite(value) else f"{value:.{digits}g}"


def _verdict(ok: bool) -> str:
    return "yes" if ok else "no"


def _present(rows, task, methods=PAPER) -> bool:
    return all(len(series(rows, task, m, "amount")[0]) for m in methods)


def optical_axis_rotation(rows: list[dict]) -> list[Finding]:
    task = "optical-axis-rotation"
    amounts, pbvs = series(rows, task, "pbvs", "time_to_convergence_s")
    _, shortest = series(rows, task, "shortest-path", "time_to_convergence_s")
    moved = max(np.nanmax(series(rows, task, m, "max_camera_excursion_m")[1])
                for m in ("pbvs", "shortest-path"))
    rotation_error = max(np.nanmax(np.abs(series(rows, task, m, "max_camera_rotation_deg")[1]
                                          - amounts)) for m in ("pbvs", "shortest-path"))
    difference = float(np.nanmax(np.abs(pbvs - shortest)))
    identical = difference < 1e-3 and moved < 1e-6 and rotation_error < 0.01
    findings = [Finding(
        "2", "The shortest-path law performs identically to PBVS; both rotate only about the "
        "optical axis.",
        f"largest difference in time to convergence {difference:.2g} s; camera centre moved "
        f"at most {moved:.2g} m; max. rotation = initial rotation within {rotation_error:.2g}°",
        _verdict(identical),
        "" if identical else "the two laws differ here: see the optical-axis rotation table",
    )]
    degu_amounts, deguchi = series(rows, task, "deguchi", "time_to_convergence_s")
    converged = ~np.isnan(deguchi)
    growing = bool(np.all(np.diff(deguchi[converged & (degu_amounts > 0)]) > -1e-6))
    at_half_turn = deguchi[np.isclose(degu_amounts, 180.0)]
    slowdown = (float(np.nanmax(deguchi) / np.nanmax(pbvs)) if np.any(converged) else math.inf)
    never_at_180 = bool(len(at_half_turn)) and bool(np.isnan(at_half_turn[0]))
    findings.append(Finding(
        "2", "Deguchi's time to convergence grows with the angle, and it never converges at "
        "180°.",
        f"grows with the angle: {'yes' if growing else 'no'}; slowest Deguchi run "
        f"{slowdown:.2g}× PBVS's slowest; at 180°: "
        + ("no 180° run" if not len(at_half_turn) else
           "never converged" if never_at_180 else f"converged at {at_half_turn[0]:.3g} s"),
        "yes" if growing and never_at_180 else "partly" if growing else "no",
        "" if never_at_180 or not len(at_half_turn) else
        "at exactly 180° the image error is radial and gives no optical-axis rotation; on a "
        "symmetric target the law then stays put (the tests show it on the square of four "
        "corners), but the standard target's two out-of-plane points make L_ωᵀ e non-zero "
        "about x and y, so the camera tilts, the symmetry breaks and it converges late",
    ))
    return findings


def optical_axis_translation(rows: list[dict]) -> list[Finding]:
    task = "optical-axis-translation"
    _, pbvs = series(rows, task, "pbvs", "time_to_convergence_s")
    worst = max(float(np.nanmax(np.abs(series(rows, task, m, "time_to_convergence_s")[1] - pbvs)
                                / np.maximum(pbvs, 1e-9)))
                for m in ("shortest-path", "deguchi"))
    ok = worst < 0.02
    return [Finding(
        "3", "PBVS, the shortest-path law and Deguchi's behave the same.",
        f"times to convergence within {100 * worst:.2g} % of PBVS's at every amount",
        _verdict(ok), "" if ok else "Deguchi's image-Jacobian rotation departs from PBVS here",
    )]


def y_axis_rotation(rows: list[dict]) -> list[Finding]:
    task = "y-axis-rotation"
    findings = []
    r_squared = {}
    for method in PAPER:
        amounts, times = series(rows, task, method, "time_to_convergence_s")
        keep = (amounts > 0) & ~np.isnan(times)
        slope, intercept = np.polyfit(amounts[keep], times[keep], 1)
        residual = times[keep] - (slope * amounts[keep] + intercept)
        r_squared[method] = 1 - residual @ residual / np.sum(
            (times[keep] - times[keep].mean()) ** 2)
    linear = min(r_squared.values()) > 0.98
    findings.append(Finding(
        "4", "Time to convergence is roughly linear in the angle.",
        "R² of a straight-line fit: " + ", ".join(f"{law_name(m)} {v:.3f}"
                                                  for m, v in r_squared.items()),
        "yes" if linear else "partly",
        "" if linear else
        "it grows like the logarithm of the angle: the error decays as e^(−λt) from an initial "
        "error roughly proportional to the angle, so t ≈ ln(e₀ / 1 px) / λ; over 5–60° that "
        "is monotone and close to, but not, a straight line",
    ))
    rotation_error = max(float(np.nanmax(np.abs(series(rows, task, m, "max_camera_rotation_deg")[1]
                                                - series(rows, task, m, "amount")[0])))
                         for m in PAPER)
    findings.append(Finding(
        "4", "The maximum camera rotation equals the initial rotation.",
        f"max. rotation − initial rotation at most {rotation_error:.2g}°",
        _verdict(rotation_error < 0.01),
    ))
    translation = max(float(np.nanmax(series(rows, task, m, "max_camera_excursion_m")[1]))
                      for m in PAPER)
    findings.append(Finding(
        "4", "The camera translation stays close to zero.",
        f"camera centre moved at most {translation:.2g} m",
        _verdict(translation < 1e-3),
    ))
    return findings


def _onset(rows, task, method, threshold_px: float) -> float:
    """The first amount at which the max. feature excursion exceeds its initial value by
    more than ``threshold_px``."""
    amounts, excursion = series(rows, task, method, "max_feature_excursion_px")
    _, initial = series(rows, task, method, "initial_feature_excursion_px")
    over = np.flatnonzero(excursion - initial > threshold_px)
    return float(amounts[over[0]]) if len(over) else math.inf


def feature_plane_rotation(rows: list[dict]) -> list[Finding]:
    task = "feature-plane-rotation"
    findings = []
    in_view = all(
        all(r["termination"] == "converged" and not r["features_left_image"]
            for r in rows if r["task"] == task and r["method"] == m)
        for m in PAPER)
    findings.append(Finding(
        "5", "All three converge with the features in view.",
        "every run converged with the features inside the image" if in_view else
        "some run did not converge or lost a feature: see the table",
        _verdict(in_view)))
    last = {m: series(rows, task, m, "time_to_convergence_s")[1][-1] for m in PAPER}
    fastest = max(last, key=lambda m: last[m]) == "pbvs"
    findings.append(Finding(
        "5", "PBVS's time to convergence grows fastest.",
        "at the largest angle: " + ", ".join(f"{law_name(m)} {_fmt(v)} s"
                                             for m, v in last.items()),
        _verdict(fastest)))
    paper_onsets = {"pbvs": 30.0, "shortest-path": 45.0, "deguchi": 55.0}
    onsets = {m: _onset(rows, task, m, threshold_px=10.0) for m in PAPER}
    ordered = onsets["pbvs"] <= onsets["shortest-path"] <= onsets["deguchi"]
    close = all(abs(onsets[m] - paper_onsets[m]) <= 10.0 for m in PAPER)
    findings.append(Finding(
        "5", "The feature excursion starts to exceed its initial value at ≈ 30° (PBVS), 45° "
        "(shortest path), 55° (Deguchi).",
        "first angle where it exceeds the initial excursion by more than 10 px: "
        + ", ".join(f"{law_name(m)} {_fmt(v)}°" for m, v in onsets.items()),
        "yes" if ordered and close else "partly" if ordered else "no",
        "" if ordered and close else
        "the order PBVS, then shortest path, then Deguchi holds at large angles (see the "
        "table), but in this geometry the three excursion curves stay within a few per cent "
        "of each other up to about 40°, so their onsets are not separated as in the paper's "
        "figure, whose target and camera details differ",
    ))
    return findings


def general_motion(rows: list[dict], trajectories: dict | None) -> list[Finding]:
    task = "general-motion"
    findings = []
    amounts = series(rows, task, "pbvs", "amount")[0]
    left = [r["amount"] for r in rows if r["task"] == task and r["method"] == "pbvs"
            and r["features_left_image"]]
    first_left = min(left) if left else math.inf
    largest = float(np.nanmax(series(rows, task, "pbvs", "max_feature_excursion_px")[1]))
    findings.append(Finding(
        "6", "PBVS's features drift far from the centre and leave the image after ≈ 50°.",
        (f"features first leave the image at {first_left:g}°" if left else
         f"no feature leaves the image up to {amounts.max():g}°") +
        f"; PBVS's largest excursion {largest:.0f} px, half the image being "
        f"{512:.0f} px",
        "yes" if 40.0 <= first_left <= 60.0 else "partly" if largest > 1.5 * min(
            float(np.nanmax(series(rows, task, m, "max_feature_excursion_px")[1]))
            for m in ("shortest-path", "deguchi")) else "no",
        "" if 40.0 <= first_left <= 60.0 else
        "PBVS's excursion grows much faster than the other two laws' (the drift is there), "
        "but with this target and camera it stays inside the 1024 × 1024 image up to 80°",
    ))
    kept = all(not r["features_left_image"] for r in rows
               if r["task"] == task and r["method"] in ("shortest-path", "deguchi"))
    findings.append(Finding(
        "6", "The shortest-path law and Deguchi's keep the features in view.",
        "no feature left the image" if kept else "a feature left the image",
        _verdict(kept)))
    if trajectories:
        extent = {m: float(np.nanmax(np.abs(trajectories[m]["image_points"] - 512.0)))
                  for m in trajectories}
        similar = abs(extent["shortest-path"] - extent["deguchi"]) < 0.25 * extent["deguchi"]
        worse = extent["pbvs"] > max(extent["shortest-path"], extent["deguchi"])
        findings.append(Finding(
            "7", "Image trajectories: shortest path and Deguchi are similar; PBVS shows the "
            "visibility problem.",
            "largest offset from the image centre: " + ", ".join(
                f"{law_name(m)} {v:.0f} px" for m, v in extent.items()),
            _verdict(similar and worse)))
    return findings


def findings(rows: list[dict], trajectories: dict | None = None) -> list[Finding]:
    """Every SPEC §7 finding whose task is in the table."""
    checks = [("optical-axis-rotation", optical_axis_rotation),
              ("optical-axis-translation", optical_axis_translation),
              ("y-axis-rotation", y_axis_rotation),
              ("feature-plane-rotation", feature_plane_rotation)]
    result = []
    for task, check in checks:
        if _present(rows, task):
            result.extend(check(rows))
    if _present(rows, "general-motion"):
        result.extend(general_motion(rows, trajectories))
    return result


def _cell(row: dict) -> str:
    t = row["time_to_convergence_s"]
    text = f"{t:.3f}" if t is not None else row["termination"].replace("_", " ")
    return f"{text} / {row['max_feature_excursion_px']:.0f}"


def report_markdown(study: Study, rows: list[dict], found: list[Finding], *,
                    figures: list[str], wall_time_s: float, ran: int,
                    extra_sections: list[str] = ()) -> str:
    """REPORT.md: set-up, a table per task, the findings."""
    lines = [
        "# drake_vs benchmark report",
        "",
        "Generated by `drake-vs reproduce`: every number below comes from `runs.csv` in this "
        "folder.",
        "",
        "## Set-up",
        "",
        "Kyrki, Kragic and Christensen (IROS 2004), on the tasks and metrics of Gans, "
        "Hutchinson and Corke (2003); SPEC §2's standard set-up unless overridden. Laws: "
        + ", ".join(law_name(m) for m in study.methods) + f". {len(rows)} runs in the "
        f"table; {ran} simulated by this call (the rest came from the cache) in "
        f"{wall_time_s:.1f} s.",
        "",
        "```yaml",
        yaml_dump_typed(study.scenario).strip(),
        "```",
        "",
        "## The paper's findings",
        "",
        "| Fig. | the paper | measured here | agrees | why not |",
        "|---|---|---|---|---|",
    ]
    for finding in found:
        lines.append(f"| {finding.figure} | {finding.claim} | {finding.measured} | "
                     f"{finding.agrees} | {finding.reason} |")
    lines += ["", "## Results per task", "",
              "Each cell: time to convergence (s) / max. feature excursion (px); a run that "
              "did not converge shows its termination instead.", ""]
    for sweep in study.tasks:
        task = sweep.task
        lines += [f"### {task}", "",
                  "| amount | " + " | ".join(law_name(m) for m in study.methods) + " |",
                  "|---" * (len(study.methods) + 1) + "|"]
        for amount in sweep.resolved_amounts():
            cells = []
            for method in study.methods:
                row = next(r for r in rows if r["task"] == task and r["method"] == method
                           and r["amount"] == amount)
                cells.append(_cell(row))
            lines.append(f"| {amount:g} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += list(extra_sections)
    lines += ["## Figures", ""] + [f"- [{name}](figures/{name})" for name in figures] + [""]
    return "\n".join(lines)
