"""Metrics on hand-made traces, checked against values computed by hand (DESIGN §6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sparkd.bench.metrics import aggregate, bootstrap_ci, episode_metrics, paired_bootstrap_diff
from sparkd.sim.world import EpisodeTrace


def _trace(robot_xy, ped_xy, *, success=True, geo_start=4.0, geo_end=0.5, path=5.0, updates=()):
    robot_xy = np.asarray(robot_xy, dtype=np.float64)
    ped_xy = np.asarray(ped_xy, dtype=np.float64).reshape(len(robot_xy), -1, 2)
    return EpisodeTrace(
        dt=0.05,
        robot_xy=robot_xy,
        robot_yaw=np.zeros(len(robot_xy)),
        ped_xy=ped_xy,
        ped_radius=0.3,
        robot_radius=0.25,
        goal=np.array([4.0, 0.0]),
        geodesic_start=geo_start,
        geodesic_end=geo_end,
        path_length=path,
        success=success,
        updates=list(updates),
    )


def test_hand_computed_episode() -> None:
    # Robot walks along x; one pedestrian at (2, 0.5). Distances: 2.06, 1.12, 0.5, 1.12.
    robot = [[0, 0], [1, 0], [2, 0], [3, 0]]
    peds = [[[2, 0.5]]] * 4
    m = episode_metrics(_trace(robot, peds, updates=[(0.2, 0.1), (0.6, 0.3)]))
    d = [math.hypot(2, 0.5), math.hypot(1, 0.5), 0.5, math.hypot(1, 0.5)]
    assert m["SR"] == 100.0
    assert m["NE"] == 0.5
    assert m["SPL"] == pytest.approx(100.0 * 4.0 / 5.0)
    assert m["PSC"] == pytest.approx(75.0)  # one of four steps within 1.0 m
    assert m["Col"] == 100.0  # 0.5 < 0.25 + 0.3
    assert m["AvgD"] == pytest.approx(sum(d) / 4)
    assert m["lat_avg"] == pytest.approx(0.4) and m["lat_max"] == pytest.approx(0.6)
    assert m["disp_avg"] == pytest.approx(0.2) and m["disp_max"] == pytest.approx(0.3)


def test_failure_and_no_pedestrians() -> None:
    m = episode_metrics(_trace([[0, 0], [1, 0]], np.zeros((2, 0, 2)), success=False, geo_end=3.0))
    assert m["SR"] == 0.0 and m["SPL"] == 0.0 and m["NE"] == 3.0
    assert m["PSC"] == 100.0 and m["Col"] == 0.0
    assert math.isnan(m["AvgD"])
    assert m["lat_avg"] == 0.0 and m["disp_max"] == 0.0


def test_spl_shorter_path_than_geodesic_is_capped() -> None:
    m = episode_metrics(_trace([[0, 0]], [[[9, 9]]], path=3.0, geo_start=4.0))
    assert m["SPL"] == 100.0


def test_nearest_of_several_pedestrians_and_contact_threshold() -> None:
    # Two pedestrians; the nearest is 0.56 m away: just outside contact (0.55).
    m = episode_metrics(_trace([[0, 0]], [[[0.56, 0], [3, 0]]]))
    assert m["Col"] == 0.0 and m["AvgD"] == pytest.approx(0.56) and m["PSC"] == 0.0


def test_aggregate_means_and_maxes() -> None:
    rows = [
        {
            "SR": 100,
            "NE": 1,
            "SPL": 80,
            "PSC": 90,
            "Col": 0,
            "AvgD": 2.0,
            "lat_avg": 0.1,
            "lat_max": 0.5,
            "disp_avg": 0.0,
            "disp_max": 0.2,
        },
        {
            "SR": 0,
            "NE": 3,
            "SPL": 0,
            "PSC": 70,
            "Col": 100,
            "AvgD": float("nan"),
            "lat_avg": 0.3,
            "lat_max": 0.9,
            "disp_avg": 0.2,
            "disp_max": 0.4,
        },
    ]
    a = aggregate(rows)
    assert a["episodes"] == 2
    assert a["SR"] == 50 and a["NE"] == 2 and a["SPL"] == 40 and a["PSC"] == 80 and a["Col"] == 50
    assert a["AvgD"] == 2.0  # NaN skipped
    assert a["lat_avg"] == pytest.approx(0.2) and a["lat_max"] == 0.9 and a["disp_max"] == 0.4


def test_bootstrap_ci_is_seeded_and_brackets_the_mean() -> None:
    x = np.r_[np.full(60, 100.0), np.zeros(40)]
    lo, hi = bootstrap_ci(x, seed=3)
    assert (lo, hi) == bootstrap_ci(x, seed=3)
    assert lo < 60.0 < hi
    # binomial standard error ≈ 4.9 points → 95 % CI half-width ≈ 9.6
    assert 7.0 < (hi - lo) / 2 < 12.0
    assert bootstrap_ci([5.0]) == (5.0, 5.0)


def test_paired_difference_removes_shared_variance() -> None:
    rng = np.random.default_rng(0)
    base = rng.uniform(0, 100, 200)
    a, b = base + 2.0, base  # same episodes, a always 2 points better
    out = paired_bootstrap_diff(a, b)
    assert out["diff"] == pytest.approx(2.0)
    assert out["lo"] == pytest.approx(2.0) and out["hi"] == pytest.approx(2.0)
    assert out["p_le0"] == 0.0
    with pytest.raises(ValueError, match="equal shapes"):
        paired_bootstrap_diff([1.0, 2.0], [1.0])
