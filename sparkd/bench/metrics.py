"""Per-episode benchmark metrics (DESIGN §6), their aggregation, and bootstrap confidence intervals.

Everything here is a pure function of an `EpisodeTrace` (see `sparkd.sim.world`), so the metrics can
be recomputed offline from stored traces. Percentages are 0–100 like the paper; distances in metres,
latencies in seconds. Distances to pedestrians are centre-to-centre, as in the Falcon/Social-HM3D
convention (a PSC-compliant step keeps every pedestrian ≥ 1.0 m away from the robot's centre).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from sparkd.sim.world import EpisodeTrace

METRIC_KEYS = (
    "SR",
    "NE",
    "SPL",
    "PSC",
    "Col",
    "AvgD",
    "lat_avg",
    "lat_max",
    "disp_avg",
    "disp_max",
)

PSC_RADIUS_M = 1.0


def nearest_pedestrian_distance(robot_xy: np.ndarray, ped_xy: np.ndarray) -> np.ndarray:
    """Per step, the centre distance from the robot to its nearest pedestrian; inf if none.

    robot_xy (T,2), ped_xy (T,P,2) -> (T,)
    """
    robot_xy = np.asarray(robot_xy, dtype=np.float64)
    ped_xy = np.asarray(ped_xy, dtype=np.float64)
    if ped_xy.ndim != 3 or ped_xy.shape[1] == 0:
        return np.full(len(robot_xy), np.inf)
    d = np.linalg.norm(ped_xy - robot_xy[:, None, :], axis=-1)  # (T,P)
    return d.min(axis=1)


def episode_metrics(trace: EpisodeTrace, psc_radius: float = PSC_RADIUS_M) -> dict[str, float]:
    """The DESIGN §6 metrics of one episode.

    SR/PSC/Col are 0 or 100 (PSC a fraction of steps × 100); SPL uses the shortest-path length
    `geodesic_start` and the executed `path_length`. AvgD is NaN when the episode has no
    pedestrians (the aggregate skips NaNs). Lat/Disp are 0 when the episode had no guidance updates
    (oracles, or the zero-latency model).
    """
    success = bool(trace.success)
    ell = float(trace.geodesic_start)
    p = float(trace.path_length)
    spl = 100.0 * ell / max(p, ell) if success and max(p, ell) > 0 else (100.0 if success else 0.0)
    dmin = nearest_pedestrian_distance(trace.robot_xy, trace.ped_xy)  # (T,)
    steps = max(len(dmin), 1)
    contact = float(trace.robot_radius) + float(trace.ped_radius)
    finite = dmin[np.isfinite(dmin)]
    updates = np.asarray(trace.updates, dtype=np.float64).reshape(-1, 2)
    lat, disp = updates[:, 0], updates[:, 1]
    return {
        "SR": 100.0 if success else 0.0,
        "NE": float(trace.geodesic_end),
        "SPL": float(spl),
        "PSC": 100.0 * float(np.count_nonzero(dmin >= psc_radius)) / steps,
        "Col": 100.0 if bool(np.any(dmin < contact)) else 0.0,
        "AvgD": float(finite.mean()) if finite.size else float("nan"),
        "lat_avg": float(lat.mean()) if lat.size else 0.0,
        "lat_max": float(lat.max()) if lat.size else 0.0,
        "disp_avg": float(disp.mean()) if disp.size else 0.0,
        "disp_max": float(disp.max()) if disp.size else 0.0,
    }


def aggregate(rows: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """Mean over episodes of each metric (NaNs skipped); `*_max` keys take the max instead.

    Returns the metric keys plus `episodes`. An empty input gives NaN metrics and 0 episodes.
    """
    out: dict[str, float] = {"episodes": float(len(rows))}
    for key in METRIC_KEYS:
        vals = np.array([float(r[key]) for r in rows if key in r], dtype=np.float64)
        vals = vals[~np.isnan(vals)]
        if vals.size == 0:
            out[key] = float("nan")
        elif key.endswith("_max"):
            out[key] = float(vals.max())
        else:
            out[key] = float(vals.mean())
    return out


def bootstrap_ci(
    values: Sequence[float] | np.ndarray, n: int = 2000, seed: int = 0, level: float = 0.95
) -> tuple[float, float]:
    """Percentile bootstrap CI of the mean, resampling episodes with replacement (seeded)."""
    x = np.asarray(values, dtype=np.float64)
    x = x[~np.isnan(x)]
    if x.size == 0:
        return (float("nan"), float("nan"))
    if x.size == 1:
        return (float(x[0]), float(x[0]))
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(n, x.size))  # (n, N)
    means = x[idx].mean(axis=1)
    alpha = (1.0 - level) / 2.0
    lo, hi = np.quantile(means, [alpha, 1.0 - alpha])
    return (float(lo), float(hi))


def paired_bootstrap_diff(
    a: Sequence[float] | np.ndarray,
    b: Sequence[float] | np.ndarray,
    n: int = 2000,
    seed: int = 0,
    level: float = 0.95,
) -> dict[str, float]:
    """Mean of a − b over shared episodes with a paired percentile bootstrap CI.

    `a[i]` and `b[i]` must be the same episode under two methods; episodes are resampled jointly,
    which removes the between-episode variance both methods share. Returns `diff`, `lo`, `hi` and
    `p_le0` (bootstrap fraction of resampled differences ≤ 0, a one-sided p-value for a > b).
    """
    xa = np.asarray(a, dtype=np.float64)
    xb = np.asarray(b, dtype=np.float64)
    if xa.shape != xb.shape:
        raise ValueError(f"paired samples need equal shapes, got {xa.shape} and {xb.shape}")
    d = xa - xb
    d = d[~np.isnan(d)]
    if d.size == 0:
        nan = float("nan")
        return {"diff": nan, "lo": nan, "hi": nan, "p_le0": nan}
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, d.size, size=(n, d.size))
    means = d[idx].mean(axis=1)
    alpha = (1.0 - level) / 2.0
    lo, hi = np.quantile(means, [alpha, 1.0 - alpha])
    return {
        "diff": float(d.mean()),
        "lo": float(lo),
        "hi": float(hi),
        "p_le0": float(np.mean(means <= 0.0)),
    }
