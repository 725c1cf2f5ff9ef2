"""Scenes: every kind is connected, labelled, deterministic per seed, with sane polygons."""

from __future__ import annotations

import numpy as np
import pytest

from sparkd.sim.config import SCENE_KINDS, SimSettings
from sparkd.sim.grid import largest_component
from sparkd.sim.scenes import make_scene


@pytest.mark.parametrize("kind", SCENE_KINDS)
def test_scene_connected_labelled_and_sized(kind: str) -> None:
    for seed in (0, 1, 2):
        s = make_scene(kind, seed)
        assert s.occupancy.dtype == bool and s.esdf.dtype == np.float32
        assert s.occupancy.shape == s.esdf.shape == s.traversable.shape
        assert 10.0 <= max(s.width_m, s.height_m) <= 25.0
        # traversable space is one 8-connected component and a large share of the free floor
        assert np.array_equal(largest_component(s.traversable), s.traversable)
        free_cells = (~s.occupancy).sum()
        assert s.traversable.sum() > 0.5 * free_cells
        assert 60.0 < s.free_area_m2 < s.width_m * s.height_m
        # named, coloured objects with rooms that exist
        labels = {r.label for r in s.rooms}
        names = {o.name for o in s.objects}
        assert len(s.objects) >= 6 and len(names) >= 4
        assert all(o.room in labels for o in s.objects)
        assert all(o.color and len(o.rgb) == 3 for o in s.objects)
        assert len(labels) == len(s.rooms)  # room labels are unique within a scene


@pytest.mark.parametrize("kind", SCENE_KINDS)
def test_scene_deterministic_per_seed(kind: str) -> None:
    a, b, c = make_scene(kind, 7), make_scene(kind, 7), make_scene(kind, 8)
    assert a.digest() == b.digest()
    assert [(o.name, o.color, tuple(o.center)) for o in a.objects] == [
        (o.name, o.color, tuple(o.center)) for o in b.objects
    ]
    assert a.digest() != c.digest()


def test_door_gaps_are_wide_and_open() -> None:
    for kind in ("bedroom", "office", "corridor", "multiroom"):
        s = make_scene(kind, 3)
        assert s.doors, kind
        for d in s.doors:
            assert d.hi - d.lo >= 1.0 - 1e-9
            assert s.is_traversable(np.array(d.center)), (kind, d)


def test_obstacles_are_ccw_polygons_covering_occupancy() -> None:
    s = make_scene("office", 5)
    polys = s.obstacles
    assert polys and all(p.shape == (4, 2) for p in polys)
    for p in polys:
        x, y = p[:, 0], p[:, 1]
        area2 = np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
        assert area2 > 0  # counter-clockwise
    # a blocked cell centre lies inside some polygon
    rc = np.argwhere(s.occupancy)[::97]
    pts = s.cell_to_world(rc)
    inside = np.zeros(len(pts), bool)
    for p in polys:
        lo, hi = p.min(axis=0), p.max(axis=0)
        inside |= np.all((pts >= lo - 1e-9) & (pts <= hi + 1e-9), axis=1)
    assert inside.all()


def test_cell_world_round_trip_and_settings() -> None:
    s = make_scene("hall", 1)
    rc = np.array([[3, 5], [10, 40]])
    assert np.array_equal(s.world_to_cell(s.cell_to_world(rc)), rc)
    assert s.resolution == SimSettings().resolution
    with pytest.raises(ValueError, match="unknown scene kind"):
        make_scene("castle", 0)
