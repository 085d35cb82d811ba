"""The arm study's verdict on the paper's claim (Kyrki et al. 2004, abstract and Secs. I and
VII: the shortest-path law avoids the joint limits that image-based and partitioned laws
reach) on hand-made tables, with 95 % Wilson intervals worked out by hand."""

import math

import pytest

from drake_vs.presentation.arm_report import claim_verdict

LAWS = ["shortest-path", "ibvs", "partitioned"]
OVERLAP = "its 95 % interval overlaps that of a complex-path law"
HALF = "the shortest-path law reaches a limit in half of the runs or more"


def runs(method: str, reached: int, reachable: int, unreachable: int = 0) -> list[dict]:
    """``reachable`` runs of which ``reached`` reached a joint limit (joint 6), and
    ``unreachable`` starts the arm could not reach."""
    rows = [{"method": method, "set": "sweep", "termination": "converged",
             "joint_limit_reached": k < reached, "min_joint_limit_margin": 0.2,
             "limiting_joint": 6 if k < reached else None} for k in range(reachable)]
    return rows + [{"method": method, "set": "random", "termination": "unreachable",
                    "joint_limit_reached": False, "min_joint_limit_margin": None,
                    "limiting_joint": None}] * unreachable


def wilson(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials ** 2)) / (1 + z * z / trials)
    return centre - half, centre + half


def test_the_hand_worked_intervals():
    # 1/10: (0.0179, 0.4042); 7/10: (0.3968, 0.8922); 8/10: (0.4902, 0.9433).
    assert wilson(1, 10) == pytest.approx((0.0179, 0.4042), abs=1e-4)
    assert wilson(7, 10)[0] == pytest.approx(0.3968, abs=1e-4)
    assert wilson(8, 10)[0] == pytest.approx(0.4902, abs=1e-4)


def test_agrees_when_the_shortest_path_law_mostly_avoids_the_limits():
    # Unreachable starts are not in the denominator: 1 of 10 reachable, not 1 of 13.
    rows = runs("shortest-path", 1, 10, unreachable=3) + runs("ibvs", 9, 10) + runs(
        "partitioned", 8, 10)
    assert claim_verdict(rows, LAWS) == (
        "shortest path (Kyrki et al.) 10% of reachable runs; IBVS 90%; partitioned 80%",
        "yes", "")


def test_overlapping_intervals_disagree_though_the_fractions_differ():
    # 10 % against 70 %: 0.4042 (upper) is above 0.3968 (lower), so the intervals overlap.
    rows = runs("shortest-path", 1, 10) + runs("ibvs", 9, 10) + runs("partitioned", 7, 10)
    measured, agrees, why = claim_verdict(rows, LAWS)
    assert measured.endswith("IBVS 90%; partitioned 70%")
    assert (agrees, why) == ("no", OVERLAP)


def test_reaching_the_limits_in_half_of_the_runs_disagrees():
    rows = runs("shortest-path", 5, 10) + runs("ibvs", 10, 10) + runs("partitioned", 10, 10)
    measured, agrees, why = claim_verdict(rows, LAWS)
    assert measured.startswith("shortest path (Kyrki et al.) 50% of reachable runs")
    assert (agrees, why) == ("no", f"{HALF}; {OVERLAP}")
    # Fewer than half, and clear of a lone complex-path law: agrees.
    rows = runs("shortest-path", 4, 40) + runs("ibvs", 30, 40)
    assert claim_verdict(rows, ["shortest-path", "ibvs"])[1:] == ("yes", "")


def test_without_the_laws_or_the_starts_to_compare():
    rows = runs("shortest-path", 1, 10) + runs("ibvs", 9, 10)
    assert claim_verdict(rows, ["shortest-path", "pbvs"]) == (
        "the study lacks the laws to compare", "—", "")
    assert claim_verdict(rows, ["ibvs", "partitioned"])[1] == "—"
    no_start = runs("shortest-path", 0, 0, unreachable=4) + runs("ibvs", 9, 10)
    assert claim_verdict(no_start, LAWS) == ("no reachable start to compare on", "—", "")
    # A complex-path law with no reachable start is left out of the comparison.
    rows += runs("partitioned", 0, 0, unreachable=4)
    assert claim_verdict(rows, LAWS) == (
        "shortest path (Kyrki et al.) 10% of reachable runs; IBVS 90%", "yes", "")
