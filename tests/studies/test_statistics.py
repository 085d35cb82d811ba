"""Statistics of many runs, on hand-made rows, against values worked out independently."""

import math

import numpy as np
import pytest

from drake_vs.studies.statistics import OUTCOMES, success_map, summarise, wilson_interval


@pytest.mark.parametrize(("successes", "trials"), [(0, 10), (3, 10), (10, 10), (47, 300)])
def test_wilson_interval_solves_its_quadratic(successes, trials):
    """The Wilson bounds are the p with (p̂ − p)² = z² p (1 − p) / n."""
    z, n, p_hat = 1.959964, trials, successes / trials
    roots = np.sort(np.roots([1 + z * z / n, -(2 * p_hat + z * z / n), p_hat * p_hat]).real)
    np.testing.assert_allclose(wilson_interval(successes, trials), roots, atol=1e-12)


def test_wilson_interval_tabulated_values():
    # 0 of 10: the upper bound 0.2775 of the usual tables; no trials: undefined.
    assert wilson_interval(0, 10)[0] == 0.0
    assert wilson_interval(0, 10)[1] == pytest.approx(0.2775, abs=5e-5)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def rows_of(method, terminations, times=None, ratios=None, **extra):
    times = times or [None] * len(terminations)
    ratios = ratios or [None] * len(terminations)
    return [{"method": method, "termination": t, "time_to_convergence_s": s,
             "path_length_ratio": r, **extra}
            for t, s, r in zip(terminations, times, ratios, strict=True)]


def test_summarise_counts_rates_and_quantiles():
    rows = rows_of("pbvs", ["converged"] * 10, times=[float(v) for v in range(1, 11)],
                   ratios=[1.0] * 10)
    rows += rows_of("ibvs", ["converged", "features_left_image", "features_left_image",
                             "singular"], times=[2.0, None, None, None], ratios=[1.5, None,
                                                                               None, None])
    pbvs, ibvs, other = summarise(rows, ["pbvs", "ibvs", "2.5d"])
    assert (pbvs.runs, pbvs.successes, pbvs.rate) == (10, 10, 1.0)
    # Linear interpolation between order statistics: 1.9, 5.5 and 9.1 of 1 … 10.
    np.testing.assert_allclose(pbvs.time_quantiles, [1.9, 5.5, 9.1], atol=1e-12)
    assert pbvs.path_ratio_quantiles == (1.0, 1.0, 1.0)
    assert (ibvs.runs, ibvs.successes, ibvs.rate) == (4, 1, 0.25)
    assert ibvs.outcomes == dict.fromkeys(OUTCOMES, 0) | {
        "converged": 1, "features_left_image": 2, "singular": 1}
    assert ibvs.interval == wilson_interval(1, 4)
    assert other.runs == 0 and math.isnan(other.rate)
    assert all(math.isnan(v) for v in other.time_quantiles)


def test_success_map_bins_rotation_and_distance():
    rows = [
        {"method": "pbvs", "rotation_deg": 10.0, "distance_m": 1.0, "termination": "converged"},
        {"method": "pbvs", "rotation_deg": 20.0, "distance_m": 1.2, "termination": "horizon"},
        {"method": "pbvs", "rotation_deg": 100.0, "distance_m": 1.1, "termination": "converged"},
        {"method": "pbvs", "rotation_deg": 170.0, "distance_m": 2.5, "termination": "diverged"},
        {"method": "ibvs", "rotation_deg": 170.0, "distance_m": 2.5, "termination": "converged"},
    ]
    fraction, counts = success_map(rows, "pbvs", np.array([0.0, 90.0, 180.0]),
                                   np.array([0.5, 2.0, 3.0]))
    np.testing.assert_array_equal(counts, [[2, 0], [1, 1]])
    np.testing.assert_array_equal(fraction, [[0.5, np.nan], [1.0, 0.0]])
