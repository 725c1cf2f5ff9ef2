"""Geodesic distance fields (fast marching) and shortest paths descending them.

`geodesic_field` solves the eikonal equation with scikit-fmm on the robot-radius-inflated free
space: cells outside it are masked, cells it cannot reach read +inf. `descend_path` walks the
8-connected grid downhill from the start to the goal, then pulls the string (line-of-sight
shortcuts through free space) and resamples it at a fixed spacing.
"""

from __future__ import annotations

import numpy as np
import skfmm

_NEIGHBOURS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)])


def geodesic_field(
    free: np.ndarray,
    origin: np.ndarray,
    resolution: float,
    goal_xy: np.ndarray,
    speed: np.ndarray | None = None,
) -> np.ndarray:
    """float32 (H, W): geodesic distance (m) to `goal_xy` through `free` (bool); inf elsewhere.
    With `speed` (H, W) in (0, 1]: the travel time at that speed instead (a cell of speed 1/3
    costs three times its length), a weighted distance."""
    h, w = free.shape
    ys = origin[1] + (np.arange(h) + 0.5) * resolution
    xs = origin[0] + (np.arange(w) + 0.5) * resolution
    euclid = np.hypot(xs[None, :] - goal_xy[0], ys[:, None] - goal_xy[1])
    r0 = 0.75 * resolution
    phi = euclid - r0
    gc = np.clip(np.floor((goal_xy - origin) / resolution).astype(int), 0, [w - 1, h - 1])
    mask = ~free
    if mask[gc[1], gc[0]] and free.any():
        # goal inside an obstacle band: the front starts from the nearest free cell
        rc = np.argwhere(free)
        k = int(np.argmin(np.hypot(rc[:, 0] - gc[1], rc[:, 1] - gc[0])))
        gc = rc[k, ::-1]
    phi[gc[1], gc[0]] = min(phi[gc[1], gc[0]], -1e-3)
    mask[gc[1], gc[0]] = False
    try:
        masked = np.ma.MaskedArray(phi, mask)
        if speed is None:
            d = skfmm.distance(masked, dx=resolution)
        else:
            d = skfmm.travel_time(masked, np.asarray(speed, np.float64), dx=resolution)
    except ValueError:  # no free neighbour: nothing is reachable
        out = np.full((h, w), np.inf, dtype=np.float32)
        out[gc[1], gc[0]] = 0.0
        return out
    vals = np.ma.filled(d.astype(np.float64), np.inf) + r0
    near = euclid <= r0 + 1e-9
    vals = np.where(near & ~mask, euclid, vals)
    return np.maximum(vals, 0.0).astype(np.float32)


def _cell(
    xy: np.ndarray, origin: np.ndarray, resolution: float, shape: tuple[int, int]
) -> tuple[int, int]:
    c = np.floor((np.asarray(xy, dtype=np.float64) - origin) / resolution).astype(int)
    return int(np.clip(c[1], 0, shape[0] - 1)), int(np.clip(c[0], 0, shape[1] - 1))


def line_of_sight(
    free: np.ndarray, origin: np.ndarray, resolution: float, a: np.ndarray, b: np.ndarray
) -> bool:
    """True when every cell the segment a->b passes over (sampled at half a cell) is free."""
    n = max(int(np.ceil(np.hypot(*(b - a)) / (0.5 * resolution))), 1)
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    p = a[None, :] * (1 - t) + b[None, :] * t
    c = np.floor((p - origin) / resolution).astype(int)
    h, w = free.shape
    if (c[:, 0] < 0).any() or (c[:, 1] < 0).any() or (c[:, 0] >= w).any() or (c[:, 1] >= h).any():
        return False
    return bool(free[c[:, 1], c[:, 0]].all())


def resample(path: np.ndarray, spacing: float) -> np.ndarray:
    """Points every `spacing` m along the polyline (first and last point kept)."""
    seg = np.hypot(*np.diff(path, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 1e-9:
        return path[:1].copy()
    n = max(int(np.ceil(s[-1] / spacing)), 1)
    q = np.linspace(0.0, s[-1], n + 1)
    return np.stack([np.interp(q, s, path[:, 0]), np.interp(q, s, path[:, 1])], axis=1)


def polyline_length(path: np.ndarray) -> float:
    return float(np.hypot(*np.diff(np.asarray(path), axis=0).T).sum()) if len(path) > 1 else 0.0


def descend_path(
    field: np.ndarray,
    free: np.ndarray,
    origin: np.ndarray,
    resolution: float,
    start_xy: np.ndarray,
    goal_xy: np.ndarray,
    spacing: float,
) -> np.ndarray:
    """(P, 2) path from start to goal down `field`; raises ValueError if the start is unreachable."""
    start_xy = np.asarray(start_xy, dtype=np.float64)
    goal_xy = np.asarray(goal_xy, dtype=np.float64)
    shape = field.shape
    r, c = _cell(start_xy, origin, resolution, shape)
    if not np.isfinite(field[r, c]):
        # start slightly inside the inflated obstacle band: hop to the best reachable neighbour
        win = field[max(r - 6, 0) : r + 7, max(c - 6, 0) : c + 7]
        if not np.isfinite(win).any():
            raise ValueError(f"start {start_xy.tolist()} cannot reach goal {goal_xy.tolist()}")
        rr, cc = np.unravel_index(int(np.argmin(win)), win.shape)
        r, c = int(rr) + max(r - 6, 0), int(cc) + max(c - 6, 0)
    g = _cell(goal_xy, origin, resolution, shape)
    cells = [(r, c)]
    h, w = shape
    for _ in range(h * w):
        if (r, c) == g or field[r, c] <= 1.5 * resolution:
            break
        nb = _NEIGHBOURS + np.array([r, c])
        ok = (nb[:, 0] >= 0) & (nb[:, 0] < h) & (nb[:, 1] >= 0) & (nb[:, 1] < w)
        nb = nb[ok]
        step = np.hypot(*(nb - (r, c)).T)
        # steepest descent per unit step; diagonal moves weighed by their length
        slope = (field[nb[:, 0], nb[:, 1]] - field[r, c]) / step
        k = int(np.argmin(slope))
        if not slope[k] < 0:
            break
        r, c = int(nb[k, 0]), int(nb[k, 1])
        cells.append((r, c))
    pts = origin + (np.array(cells, dtype=np.float64)[:, ::-1] + 0.5) * resolution
    pts = (
        np.vstack([start_xy, pts[1:], goal_xy]) if len(pts) > 1 else np.vstack([start_xy, goal_xy])
    )
    # string pulling: from each anchor jump to the farthest point still in sight
    out = [pts[0]]
    i = 0
    n = len(pts)
    while i < n - 1:
        j = min(n - 1, i + 1)
        step = 8
        while j + step <= n - 1 and line_of_sight(free, origin, resolution, pts[i], pts[j + step]):
            j += step
        while j + 1 <= n - 1 and line_of_sight(free, origin, resolution, pts[i], pts[j + 1]):
            j += 1
        out.append(pts[j])
        i = j
    return resample(np.array(out), spacing)
