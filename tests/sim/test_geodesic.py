"""Geodesic fields agree with Dijkstra on the 8-connected grid; shortest paths are valid."""

from __future__ import annotations

import heapq

import numpy as np
import pytest

from sparkd.sim.config import SCENE_KINDS
from sparkd.sim.geodesic import geodesic_field, polyline_length
from sparkd.sim.scenes import make_scene


def _dijkstra(free: np.ndarray, src: tuple[int, int], res: float) -> np.ndarray:
    h, w = free.shape
    dist = np.full(free.shape, np.inf)
    dist[src] = 0.0
    heap = [(0.0, src)]
    steps = [(dr, dc, np.hypot(dr, dc) * res) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        for dr, dc, cost in steps:
            rr, cc = r + dr, c + dc
            if 0 <= rr < h and 0 <= cc < w and free[rr, cc] and d + cost < dist[rr, cc]:
                dist[rr, cc] = d + cost
                heapq.heappush(heap, (d + cost, (rr, cc)))
    return dist


def test_geodesic_matches_dijkstra_within_8_percent() -> None:
    res = 0.1
    free = np.ones((60, 80), bool)
    free[10:50, 30:34] = False  # a wall to walk around
    free[0:25, 55:58] = False
    goal = np.array([5.05, 3.05])  # centre of cell (30, 50)
    f = geodesic_field(free, np.zeros(2), res, goal)
    ref = _dijkstra(free, (30, 50), res)
    mask = free & (ref > 1.0)
    rel = np.abs(f[mask] - ref[mask]) / ref[mask]
    # FMM is closer to Euclid than 8-connectivity (which overestimates by up to ~8 %)
    assert rel.max() < 0.08
    assert (f[mask] <= ref[mask] * 1.001).mean() > 0.95
    assert np.isinf(f[~free]).all()


def test_unreachable_is_inf() -> None:
    free = np.ones((30, 30), bool)
    free[:, 14:16] = False
    f = geodesic_field(free, np.zeros(2), 0.1, np.array([0.55, 1.55]))
    assert np.isfinite(f[:, :14]).all() and np.isinf(f[:, 16:]).all()


@pytest.mark.parametrize("kind", SCENE_KINDS)
def test_shortest_path_is_free_and_near_geodesic(kind: str) -> None:
    s = make_scene(kind, 11)
    cells = np.argwhere(s.traversable & (s.esdf > 0.5))
    rng = np.random.default_rng(0)
    for _ in range(3):
        a, b = s.cell_to_world(cells[rng.choice(len(cells), 2, replace=False)])
        geo = s.geodesic_distance(a, b)
        path = s.shortest_path(a, b)
        assert np.allclose(path[0], a) and np.allclose(path[-1], b)
        steps = np.hypot(*np.diff(path, axis=0).T)
        assert steps.max() <= s.path_spacing + 1e-6
        assert s.is_traversable(path).mean() > 0.97
        length = polyline_length(path)
        assert length >= np.hypot(*(b - a)) - 1e-6
        assert abs(length - geo) <= 0.05 * geo + 0.2, (length, geo)


def test_geodesic_cache_returns_same_field() -> None:
    s = make_scene("hall", 2)
    g = np.array([5.0, 5.0])
    assert s.geodesic_to(g) is s.geodesic_to(g.copy())
