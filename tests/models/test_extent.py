"""An object's top from the robot's own depth, the size prior counted on train scenes, and the
seeker's size check at the stop."""

from __future__ import annotations

import numpy as np
import pytest

from sparkd.models import seeker as seekmod
from sparkd.models.detector import TargetDetector
from sparkd.models.extent import MIN_FRAMES, TOP_TOL_M, Extent, SizePrior, measure
from sparkd.sim.config import SimSettings
from sparkd.sim.episodes import make_episodes
from sparkd.sim.scenes import make_scene


def _views(names: set[str], n_scenes: int = 8):  # type: ignore[no-untyped-def]
    """Real renders of train scenes: each named object seen from 1–3 m, facing it, with its
    true pixels as detector-style blocks."""
    sim = SimSettings()
    for spec in make_episodes("vln", "train", n_scenes, seed_offset=300):
        scene = make_scene(spec.scene_kind, spec.scene_seed, sim)
        ren = scene.renderer()
        cells = scene.cell_to_world(np.argwhere(scene.traversable))
        for k, o in enumerate(scene.objects):
            if o.name not in names:
                continue
            d = o.distance_to(cells)
            ok = np.flatnonzero((d > 1.0) & (d < 3.0))
            if not len(ok):
                continue
            xy = cells[ok[len(ok) // 2]]
            v = o.center - xy
            pose = np.array([*xy, np.arctan2(v[1], v[0])])
            _, depth, ids = ren.render_with_ids(pose, np.zeros((0, 2)), 0.3, 64, 64, 90.0)
            px = (ids == k).reshape(16, 4, 16, 4).sum(axis=(1, 3))
            if (ids == k).sum() >= 30:
                yield o, depth, (px >= 3).astype(np.float32)


def test_measure_reads_an_objects_top_not_the_wall_behind_it() -> None:
    """Against walls (plants in corners, shelves, cabinets) and in the open (tables, chairs), the
    measured top is the object's own, within 5 cm; the wall behind and the ceiling never count."""
    seen: dict[str, list[float]] = {}
    views = missed = 0
    for o, depth, blocks in _views({"plant", "shelf", "cabinet", "table", "chair", "desk"}):
        views += 1
        e = measure(depth, blocks)
        if e is None:  # e.g. a face hidden behind something nearer
            missed += 1
            continue
        if not e.cut_top:
            seen.setdefault(o.name, []).append(e.top_m - o.height)
        assert 0.5 < e.depth_m < 3.5
    assert views >= 20 and missed <= 0.2 * views, (views, missed)
    assert len(seen) >= 4, seen
    for name, errs in seen.items():
        assert np.median(np.abs(errs)) < 0.05, (name, errs)


def test_measure_needs_a_target_near_enough() -> None:
    depth = np.full((64, 64), 5.0, np.float32)
    blocks = np.zeros((16, 16))
    assert measure(depth, blocks) is None  # no target block
    blocks[6:10, 7:9] = 0.99
    assert measure(depth, blocks) is None  # clipped depth: too far to measure
    depth[20:44, 28:36] = 2.0  # a 2 m-deep face from row 20 (above the horizon) down
    e = measure(depth, blocks)
    assert e is not None and e.depth_m == pytest.approx(2.0)
    # the face's upper edge, row 20: 1 m camera + (32 - 20) px × 2 m / 32 px
    assert e.top_m == pytest.approx(1.0 + 12 * 2.0 / 32, abs=0.01)
    assert abs(e.lateral_m) < 0.2 and not e.cut_top


def _extents(top: float, n: int = MIN_FRAMES, cut: bool = False) -> list[Extent]:
    return [Extent(top, 2.0, 0.0, cut) for _ in range(n)]


def test_the_size_check_judges_the_top_against_the_names_range() -> None:
    prior = SizePrior.from_objects(
        [("couch", 0.85, 2.0, 0.9), ("plant", 1.3, 0.5, 0.5), ("tv", 0.7, 1.2, 0.08)], scenes=1
    )
    assert prior.check("couch", _extents(0.87)) is True
    assert prior.check("couch", _extents(1.3)) is False  # a plant is not a couch
    assert prior.check("plant", _extents(0.85)) is False  # nor a couch a plant
    assert prior.check("couch", _extents(0.85 + TOP_TOL_M + 0.02)) is False
    assert prior.check("couch", _extents(0.9, n=MIN_FRAMES - 1)) is None  # too few frames
    assert prior.check("tv", _extents(2.0)) is None  # thin, wall-mounted: not judged
    assert prior.check("spaceship", _extents(1.0)) is None
    # a top cut by the image's edge is a lower bound: above the range it still rules out
    assert prior.check("plant", _extents(1.0, cut=True)) is True
    assert prior.check("couch", _extents(1.2, cut=True)) is False
    # the median of the frames, so one bad frame does not decide
    mixed = _extents(0.86, n=3) + _extents(1.5, n=1)
    assert prior.check("couch", mixed) is True


def test_the_shipped_size_prior_is_what_the_train_scenes_hold(tmp_path) -> None:  # type: ignore[no-untyped-def]
    shipped = SizePrior.load()
    counted = SizePrior.count("train", episodes=12)
    assert counted.scenes == 12 and shipped.scenes >= 300
    for name, (lo, hi) in counted.tops.items():
        assert shipped.tops[name][0] <= lo and hi <= shipped.tops[name][1], name
    assert shipped.judged("couch") and shipped.judged("plant") and not shipped.judged("tv")
    with pytest.raises(ValueError, match="train"):
        SizePrior.count("val", episodes=1)
    p = tmp_path / "sizes.json"
    counted.save(p)
    assert SizePrior.load(p) == counted


def test_the_seeker_does_not_stop_at_an_object_of_another_size() -> None:
    """Arrived and sure of a "green couch" whose measured top is a plant's: with the size check
    the estimate is refuted and the search goes on; without it the seeker stops."""
    detector = TargetDetector.load()
    text = "Walk towards the green couch in the lounge. Stop next to the green couch."
    pose = np.array([0.0, 0.0, 0.0])
    depth = np.full((64, 64), 5.0, np.float32)
    results = {}
    for check in (False, True):
        s = seekmod.Seeker(text, detector, pose, 90.0, size_check=check)
        r, c = s.evidence.cell(np.array([1.0, 0.0]))
        s.evidence.L[r - 1 : r + 2, c - 1 : c + 2] = 10.0
        s.last_sure = 0.0
        if check:
            s.measured = [(np.array([1.0, 0.0]), e) for e in _extents(1.3)]  # a plant's top
        s._decide(pose, depth, 0.1)
        results[check] = s
    assert results[False].stop and results[False].size_vetoes == 0
    s = results[True]
    assert not s.stop and s.size_vetoes == 1 and s.est is None
    assert s.evidence.at(np.array([1.0, 0.0])) < seekmod.GO  # refuted for the episode
    assert s.size_fits(np.array([1.0, 0.0])) is False
    assert s.size_fits(np.array([5.0, 0.0])) is None  # nothing measured there
