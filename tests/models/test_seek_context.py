"""What the instruction says besides the target, used by the seek front-end: the stated direction
(a sector seen from the start pose) and the target's room (refused beside an object that room
cannot hold, by the room prior counted on the train split)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sparkd.models import seeker as seekmod
from sparkd.models.detector import QueryError, TargetDetector
from sparkd.models.evidence import RES_M, TargetEvidence
from sparkd.models.rooms import RoomPrior
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import (
    bearing,
    direction_class,
    outside_sector,
    stated_direction,
    target_room,
)
from sparkd.sim.world import World


@pytest.fixture(scope="module")
def detector() -> TargetDetector:
    return TargetDetector.load()


def test_outside_sector_is_zero_exactly_in_the_direction_class() -> None:
    classes = ("ahead", "left", "right", "behind")
    for deg in np.arange(-179.75, 180.0, 0.5):  # off the sector edges
        b = math.radians(float(deg))
        inside = direction_class(b)
        for d in classes:
            out = outside_sector(b, d)
            assert (out == 0.0) == (d == inside), (deg, d)
            assert 0.0 <= out <= math.pi
    # how far outside: to the nearest edge of the sector
    assert math.degrees(outside_sector(math.radians(-10.0), "left")) == pytest.approx(40.0)
    assert math.degrees(outside_sector(math.radians(40.0), "ahead")) == pytest.approx(10.0)
    assert math.degrees(outside_sector(math.radians(100.0), "behind")) == pytest.approx(50.0)
    with pytest.raises(ValueError, match="direction"):
        outside_sector(0.0, "up")


def _strip(ev: TargetEvidence, pose: np.ndarray, depth_m: float, cols: slice) -> None:
    """Three sure frames of a target at `depth_m` in the block columns `cols`."""
    depth = np.full((64, 64), 5.0, np.float32)
    depth[24:40, cols.start * 4 : cols.stop * 4] = depth_m
    blocks = np.zeros((16, 16))
    blocks[6:10, cols] = 0.99
    for _ in range(3):
        ev.update(pose, depth, 0.99, blocks)


def test_a_stated_direction_bars_the_other_sectors() -> None:
    left = TargetEvidence(np.zeros(2), 90.0, pos_weight=5.0)
    assert left.restrict_to_direction(np.array([0.0, 0.0, 0.0]), "left") > 0
    facing_left = np.array([0.0, 0.0, math.pi / 2])  # the robot has turned left
    _strip(left, facing_left, 3.0, slice(7, 9))
    xy, score = left.best()
    assert score >= seekmod.GO and xy[1] > 2.0  # the target on the start's left is kept
    right = TargetEvidence(np.zeros(2), 90.0, pos_weight=5.0)
    right.restrict_to_direction(np.array([0.0, 0.0, 0.0]), "right")
    _strip(right, facing_left, 3.0, slice(7, 9))
    assert right.best()[1] < seekmod.GO  # the same sighting: nothing where "right" says
    # a cell within SECTOR_TOL_M of the sector's cone stays open (the surface of an object
    # whose centre lies in it), one farther is barred
    assert not right.vetoed[right.cell(np.array([0.1, 0.3]))]
    assert not right.vetoed[right.cell(np.array([3.0, -1.2]))]  # 8° short of the sector
    assert right.vetoed[right.cell(np.array([3.0, 3.0]))]


def test_the_target_of_every_stated_direction_lies_in_its_open_cells() -> None:
    n = 0
    for split in ("train", "val"):
        for spec in make_episodes("vln", split, 70):
            d = stated_direction(spec.instruction)
            if d is None:
                continue
            n += 1
            ev = TargetEvidence(np.asarray(spec.start[:2]), 90.0, pos_weight=5.0)
            ev.restrict_to_direction(np.asarray(spec.start), d)
            objs = [o for o in World(spec).scene.objects if o.label == spec.target_object]
            shown = [o for o in objs if direction_class(bearing(spec.start, o.center)) == d]
            assert shown, spec.instruction  # the generator's direction is an instance's
            o = shown[0]
            rc = ev.cell(o.center)
            assert rc is not None and not ev.vetoed[rc], (spec.episode_id, spec.instruction)
            # the faces the camera sees: the box's edge midpoints
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                face = o.center + 0.5 * np.array([dx * o.size[0], dy * o.size[1]])
                c = ev.cell(face)
                assert c is not None and not ev.vetoed[c], (spec.episode_id, face)
    assert n > 20


def test_target_room_reads_the_targets_room() -> None:
    named = 0
    for spec in make_episodes("vln", "train", 80):
        room = target_room(spec.instruction)
        if room is None:
            continue
        named += 1
        rooms = {o.room for o in World(spec).scene.objects if o.label == spec.target_object}
        assert room in rooms, (spec.instruction, rooms)
    assert 20 < named < 80
    text = "Leave the bedroom and go to the brown desk in the office area."
    assert target_room(text) == "office area"  # not the start room
    assert target_room("Turn left, then walk to the green plant.") is None
    assert target_room("Make tea in the kitchen.") is None


def test_the_shipped_room_prior_is_what_the_train_scenes_hold() -> None:
    shipped = RoomPrior.load()
    counted = RoomPrior.count("train", episodes=40)
    assert counted.scenes == 40 and shipped.scenes >= 300
    for room, names in counted.rooms.items():
        assert names <= shipped.rooms[room], room
    for name, colors in counted.names.items():
        assert set(colors) <= set(shipped.colors(name)), name
    ex = shipped.excluded("dining area")
    assert "bed" in ex and "fridge" in ex and "table" not in ex and "chair" not in ex
    assert "door" not in shipped.names  # the building's parts are no context
    assert shipped.excluded("spaceship") == ()
    with pytest.raises(ValueError, match="train"):
        RoomPrior.count("test", episodes=1)


def test_a_broken_room_prior_file_is_a_clear_error(tmp_path) -> None:  # type: ignore[no-untyped-def]
    p = tmp_path / "prior.json"
    p.write_text('{"rooms": {}}')
    with pytest.raises(ValueError, match="room prior"):
        RoomPrior.load(p)
    RoomPrior.from_objects([("lab", "table", "white")], 1).save(p)
    assert RoomPrior.load(p).rooms == {"lab": frozenset({"table"})}


def test_detect_any_is_the_most_likely_of_its_queries(detector: TargetDetector) -> None:
    (spec,) = make_episodes("vln", "val", 1, seed_offset=8788)
    w = World(spec)
    o = w.observe()
    qs = [detector.query(p) for p in ("green plant", "brown table", "white shelf")]
    singles = [detector.detect(o.rgb, o.depth, q) for q in qs]
    anyd = detector.detect_any(o.rgb, o.depth, qs)
    assert anyd.visible == pytest.approx(max(s.visible for s in singles), abs=1e-5)
    np.testing.assert_allclose(anyd.blocks, np.max([s.blocks for s in singles], 0), atol=1e-5)
    with pytest.raises(QueryError):
        detector.detect_any(o.rgb, o.depth, [])


def test_the_seeker_refuses_a_target_beside_what_its_room_cannot_hold(
    detector: TargetDetector,
) -> None:
    text = "Walk towards the green plant in the dining area. Stop next to the green plant."
    pose = np.array([0.0, 0.0, 0.0])
    s = seekmod.Seeker(text, detector, pose, 90.0, room_check=True)
    assert s.room == "dining area"
    queried = {detector.cfg.names[q.name_index] for q in s.context}
    assert {"bed", "couch", "fridge"} <= queried and not queried & {"table", "chair", "plant"}
    plain = seekmod.Seeker(text, detector, pose, 90.0)  # the default: no room check
    assert plain.context == []
    # a plant 4 m ahead, and a couch 2 m behind it: the plant is in no dining area
    for ev in (s.evidence, plain.evidence):
        r, c = ev.cell(np.array([4.0, 0.0]))
        ev.L[r - 1 : r + 2, c - 1 : c + 2] = 10.0
    couch = s.context_ev.cell(np.array([6.0, 0.0]))
    s.context_ev.L[couch] = 10.0
    assert s.other_room(np.array([4.0, 0.0])) and not s.other_room(np.array([-4.0, 0.0]))
    depth = np.full((64, 64), 5.0, np.float32)
    s._decide(pose, depth, 0.0)
    plain._decide(pose, depth, 0.0)
    assert plain.est is not None and np.hypot(*(plain.est - [4.0, 0.0])) < 2 * RES_M
    assert s.est is None and s.room_vetoes == 1
    assert s.evidence.at(np.array([4.0, 0.0])) < seekmod.GO  # refuted for the episode
    # the object itself (within OWN_M) is not its own context
    s.context_ev.L[couch] = 0.0
    s.context_ev.L[s.context_ev.cell(np.array([4.25, 0.0]))] = 10.0
    assert not s.other_room(np.array([4.0, 0.0]))
