"""The paper's findings (Kyrki et al. 2004, its Figs. 2–7; docs/studies/benchmark.md) checked
against a study's table.

Every verdict here is computed from the table's rows (one per run: task, method, amount and
the metrics of Gans et al. 2003); the explanations of a disagreement are written beside the
check that produces it and are shown only when the data disagree. Each check reads the same
series (``figures.series``) that the figure of its task plots.
"""

import dataclasses as dc
import math

import numpy as np

from drake_vs.presentation.figures import series
from drake_vs.presentation.style import law_name
from drake_vs.simulation import metrics

PAPER = ("pbvs", "shortest-path", "deguchi")
# The standard image (docs/setup.md): 1024 px wide, its principal point at (512, 512).
IMAGE_CENTRE_PX = 512.0


@dc.dataclass
class Finding:
    """One claim of the paper, what this project measured, and whether they agree."""

    figure: str
    claim: str
    measured: str
    agrees: str  # "yes", "partly" or "no"
    reason: str = ""


def _number_or_never(value: float | None, unit: str) -> str:
    """``value`` to 3 significant digits with its unit, or "never" if it is None or not
    finite (a run that never converged; an excursion that never exceeded its threshold)."""
    return "never" if value is None or not math.isfinite(value) else f"{value:.3g}{unit}"


def _verdict(ok: bool) -> str:
    return "yes" if ok else "no"


def _swept(rows: list[dict], task: str) -> bool:
    """Whether the table has runs of ``task`` for each of the paper's laws."""
    return all(len(series(rows, task, m, "amount")[0]) for m in PAPER)


def _largest_difference(a: np.ndarray, b: np.ndarray, *, relative: bool = False) -> float:
    """max over the amounts of |a − b| (over b if ``relative``); NaN (never converged) on
    both sides counts as equal, on one side only as infinitely different."""
    difference = np.abs(a - b) / (np.maximum(b, 1e-9) if relative else 1.0)
    difference = np.where(np.isnan(a) & np.isnan(b), 0.0, difference)
    return float(np.max(np.nan_to_num(difference, nan=math.inf), initial=0.0))


def _never_to_inf(time_s: float) -> float:
    """A time to convergence, a run that never converged (NaN) being infinitely slow."""
    return math.inf if math.isnan(time_s) else float(time_s)


def optical_axis_rotation(rows: list[dict]) -> list[Finding]:
    task = "optical-axis-rotation"
    amounts, pbvs = series(rows, task, "pbvs", "time_to_convergence_s")
    _, shortest = series(rows, task, "shortest-path", "time_to_convergence_s")
    centre_moved_m = max(np.nanmax(series(rows, task, m, "max_camera_excursion_m")[1])
                         for m in ("pbvs", "shortest-path"))
    rotation_excess_deg = max(
        np.nanmax(np.abs(series(rows, task, m, "max_camera_rotation_deg")[1] - amounts))
        for m in ("pbvs", "shortest-path"))
    time_difference_s = _largest_difference(shortest, pbvs)
    identical = (time_difference_s < 1e-3 and centre_moved_m < 1e-6
                 and rotation_excess_deg < 0.01)
    findings = [Finding(
        "2", "The shortest-path law performs identically to PBVS; both rotate only about the "
        "optical axis.",
        f"largest difference in time to convergence {time_difference_s:.2g} s; camera centre "
        f"moved at most {centre_moved_m:.2g} m; max. rotation = initial rotation within "
        f"{rotation_excess_deg:.2g}°",
        _verdict(identical),
        "" if identical else "the two laws differ here: see the optical-axis rotation table",
    )]
    deguchi_amounts, deguchi = series(rows, task, "deguchi", "time_to_convergence_s")
    converged = ~np.isnan(deguchi)
    growing = bool(np.all(np.diff(deguchi[converged & (deguchi_amounts > 0)]) > -1e-6))
    at_half_turn = deguchi[np.isclose(deguchi_amounts, 180.0)]
    slowdown = (f"{float(np.nanmax(deguchi) / np.nanmax(pbvs)):.2g}× PBVS's slowest"
                if np.any(converged) and np.any(~np.isnan(pbvs)) else
                "no run of one of the two converged" if np.any(converged) else
                "no Deguchi run converged")
    never_at_180 = bool(len(at_half_turn)) and bool(np.isnan(at_half_turn[0]))
    findings.append(Finding(
        "2", "Deguchi's time to convergence grows with the angle, and it never converges at "
        "180°.",
        f"grows with the angle: {'yes' if growing else 'no'}; slowest Deguchi run "
        f"{slowdown}; at 180°: "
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
    worst_relative = max(
        _largest_difference(series(rows, task, m, "time_to_convergence_s")[1], pbvs,
                            relative=True) for m in ("shortest-path", "deguchi"))
    same = worst_relative < 0.02
    return [Finding(
        "3", "PBVS, the shortest-path law and Deguchi's behave the same.",
        f"times to convergence within {100 * worst_relative:.2g} % of PBVS's at every amount"
        if math.isfinite(worst_relative) else
        "at some amount one law converged and another did not",
        _verdict(same), "" if same else "Deguchi's image-Jacobian rotation departs from PBVS here",
    )]


def y_axis_rotation(rows: list[dict]) -> list[Finding]:
    task = "y-axis-rotation"
    findings = []
    r_squared = {}
    for method in PAPER:
        amounts, times = series(rows, task, method, "time_to_convergence_s")
        keep = (amounts > 0) & ~np.isnan(times)
        if np.unique(amounts[keep]).size < 3:  # too few converged runs to fit a line to
            r_squared[method] = math.nan
            continue
        if np.ptp(times[keep]) == 0:  # a constant: the line through it is exact
            r_squared[method] = 1.0
            continue
        slope, intercept = np.polyfit(amounts[keep], times[keep], 1)
        residual = times[keep] - (slope * amounts[keep] + intercept)
        r_squared[method] = 1 - residual @ residual / np.sum(
            (times[keep] - times[keep].mean()) ** 2)
    fitted = all(math.isfinite(v) for v in r_squared.values())
    linear = fitted and all(v > 0.98 for v in r_squared.values())
    findings.append(Finding(
        "4", "Time to convergence is roughly linear in the angle.",
        "R² of a straight-line fit: " + ", ".join(
            f"{law_name(m)} " + (f"{v:.3f}" if math.isfinite(v)
                                 else "no fit (fewer than 3 converged runs)")
            for m, v in r_squared.items()),
        "yes" if linear else "partly" if fitted else "not measured",
        "" if linear or not fitted else
        "it grows like the logarithm of the angle: the error decays as e^(−λt) from an initial "
        "error roughly proportional to the angle, so t ≈ ln(e₀ / 1 px) / λ; over 5–60° that "
        "is monotone and close to, but not, a straight line",
    ))
    rotation_excess_deg = max(
        float(np.nanmax(np.abs(series(rows, task, m, "max_camera_rotation_deg")[1]
                               - series(rows, task, m, "amount")[0]))) for m in PAPER)
    findings.append(Finding(
        "4", "The maximum camera rotation equals the initial rotation.",
        f"max. rotation − initial rotation at most {rotation_excess_deg:.2g}°",
        _verdict(rotation_excess_deg < 0.01),
    ))
    centre_moved_m = max(float(np.nanmax(series(rows, task, m, "max_camera_excursion_m")[1]))
                         for m in PAPER)
    findings.append(Finding(
        "4", "The camera translation stays close to zero.",
        f"camera centre moved at most {centre_moved_m:.2g} m",
        _verdict(centre_moved_m < 1e-3),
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
    in_view = all(r["termination"] == "converged" and not r["features_left_image"]
                  for r in rows if r["task"] == task and r["method"] in PAPER)
    findings.append(Finding(
        "5", "All three converge with the features in view.",
        "every run converged with the features inside the image" if in_view else
        "some run did not converge or lost a feature: see the table",
        _verdict(in_view)))
    # "Grows fastest", read at the sweep's largest angle: PBVS is the slowest there (a run
    # that never converged being the slowest of all).
    at_largest = {m: series(rows, task, m, "time_to_convergence_s")[1][-1] for m in PAPER}
    pbvs_slowest = all(_never_to_inf(at_largest["pbvs"]) > _never_to_inf(at_largest[m])
                       for m in PAPER if m != "pbvs")
    findings.append(Finding(
        "5", "PBVS's time to convergence grows fastest.",
        "at the largest angle: " + ", ".join(f"{law_name(m)} {_number_or_never(v, ' s')}"
                                             for m, v in at_largest.items()),
        _verdict(pbvs_slowest)))
    paper_onsets = {"pbvs": 30.0, "shortest-path": 45.0, "deguchi": 55.0}
    onsets = {m: _onset(rows, task, m, threshold_px=10.0) for m in PAPER}
    ordered = onsets["pbvs"] <= onsets["shortest-path"] <= onsets["deguchi"]
    close = all(abs(onsets[m] - paper_onsets[m]) <= 10.0 for m in PAPER)
    findings.append(Finding(
        "5", "The feature excursion starts to exceed its initial value at ≈ 30° (PBVS), 45° "
        "(shortest path), 55° (Deguchi).",
        "first angle where it exceeds the initial excursion by more than 10 px: "
        + ", ".join(f"{law_name(m)} {_number_or_never(v, '°')}" for m, v in onsets.items()),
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
    left_at = [r["amount"] for r in rows if r["task"] == task and r["method"] == "pbvs"
               and r["features_left_image"]]
    first_left = min(left_at) if left_at else math.inf
    pbvs_largest_px = float(np.nanmax(series(rows, task, "pbvs", "max_feature_excursion_px")[1]))
    others_largest_px = max(float(np.nanmax(series(rows, task, m, "max_feature_excursion_px")[1]))
                            for m in ("shortest-path", "deguchi"))
    leaves_near_50 = 40.0 <= first_left <= 60.0
    findings.append(Finding(
        "6", "PBVS's features drift far from the centre and leave the image after ≈ 50°.",
        (f"features first leave the image at {first_left:g}°" if left_at else
         f"no feature leaves the image up to {amounts.max():g}°") +
        f"; PBVS's largest excursion {pbvs_largest_px:.0f} px, half the image being "
        f"{IMAGE_CENTRE_PX:.0f} px",
        "yes" if leaves_near_50 else
        "partly" if pbvs_largest_px > 1.5 * others_largest_px else "no",
        "" if leaves_near_50 else
        "PBVS's excursion grows much faster than the other two laws' (the drift is there), "
        "but with this target and camera it stays inside the 1024 × 1024 image up to "
        f"{amounts.max():g}°",
    ))
    kept = all(not r["features_left_image"] for r in rows
               if r["task"] == task and r["method"] in ("shortest-path", "deguchi"))
    findings.append(Finding(
        "6", "The shortest-path law and Deguchi's keep the features in view.",
        "no feature left the image" if kept else "a feature left the image",
        _verdict(kept)))
    if trajectories and {"pbvs", "shortest-path", "deguchi"} <= set(trajectories):
        # The largest distance of a feature from the image centre (max_feature_excursion_px,
        # docs/metrics.md) over the trajectory run, its points behind the camera left out.
        offset_px = {m: metrics.max_of_defined(metrics.pixel_errors(
            run["image_points"], np.full(run["image_points"].shape[1], IMAGE_CENTRE_PX)))
            for m, run in trajectories.items()}
        similar = (abs(offset_px["shortest-path"] - offset_px["deguchi"])
                   < 0.25 * offset_px["deguchi"])
        pbvs_widest = offset_px["pbvs"] > max(offset_px["shortest-path"], offset_px["deguchi"])
        findings.append(Finding(
            "7", "Image trajectories: shortest path and Deguchi are similar; PBVS shows the "
            "visibility problem.",
            "largest distance of a feature from the image centre: " + ", ".join(
                f"{law_name(m)} {v:.0f} px" for m, v in offset_px.items()),
            _verdict(similar and pbvs_widest)))
    return findings


def findings(rows: list[dict], trajectories: dict | None = None) -> list[Finding]:
    """Every one of the paper's findings (docs/studies/benchmark.md) whose task the table
    sweeps for all three of the paper's laws; Fig. 7's only with ``trajectories`` of all three
    (method → its logged ``image_points``, n × 2N px)."""
    checks = {"optical-axis-rotation": optical_axis_rotation,
              "optical-axis-translation": optical_axis_translation,
              "y-axis-rotation": y_axis_rotation,
              "feature-plane-rotation": feature_plane_rotation,
              "general-motion": lambda rows: general_motion(rows, trajectories)}
    return [finding for task, check in checks.items() if _swept(rows, task)
            for finding in check(rows)]
