"""Room extents: the own map splits at walls and door gaps, a real room seen from inside is one
component of its true room, the pooled reading vetoes and costs only rooms read as another kind,
and the seeker uses it only for an instruction that names a room."""

from __future__ import annotations

import numpy as np
import pytest

from sparkd.models import room_extents as xmod
from sparkd.models.detector import TargetDetector
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.room_extents import RoomExtents, segment
from sparkd.models.room_net import ROOM_LABELS, RoomRecogniser
from sparkd.models.seeker import Seeker
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import target_room
from sparkd.sim.world import World


@pytest.fixture(scope="module")
def recogniser() -> RoomRecogniser:
    return RoomRecogniser.load()


def _two_rooms(door_m: float) -> tuple[EgoMap, np.ndarray]:
    """A seen map of two 4 x 4 m rooms side by side (x 0..4 and 4..8, y 0..4), walls all round,
    a door of `door_m` in the wall between them; and the world xy of each room's centre."""
    m = EgoMap(EgoMapConfig(margin_m=16.0, layout_source="wall_lines", layout_block_p=0.5))
    m.reset(np.array([2.0, 2.0]), np.array([2.0, 2.0]))
    res = m.cfg.resolution

    def cells(x0: float, x1: float, y0: float, y1: float) -> tuple[slice, slice]:
        r0, c0 = np.floor((np.array([y0, x0]) - m._origin[::-1]) / res).astype(int)
        r1, c1 = np.floor((np.array([y1, x1]) - m._origin[::-1]) / res).astype(int)
        return slice(r0, r1), slice(c0, c1)

    m._kept[cells(-0.2, 8.2, -0.2, 4.2)] = 5.0  # everything a wall, then carve the rooms
    m._kept[cells(0.0, 8.0, 0.0, 4.0)] = -5.0
    m._kept[cells(3.9, 4.1, 0.0, 4.0)] = 5.0  # the middle wall
    m._kept[cells(3.9, 4.1, 2.0 - door_m / 2, 2.0 + door_m / 2)] = -5.0  # its door
    m._tall[:] = np.where(m._kept > 0, 5.0, 0.0)
    return m, np.array([[2.0, 2.0], [6.0, 2.0]])


def test_segment_splits_the_map_at_walls_and_closes_door_gaps() -> None:
    m, centres = _two_rooms(door_m=1.2)
    lab = segment(m)
    r, c, _ = m._cells(centres)
    a, b = lab[r, c]
    assert a > 0 and b > 0 and a != b  # the 1.2 m door is closed: two rooms
    assert set(np.unique(lab)) == {0, a, b}
    m, centres = _two_rooms(door_m=2.4)  # wider than CLOSE_M: one space
    lab = segment(m)
    r, c, _ = m._cells(centres)
    assert lab[r[0], c[0]] == lab[r[1], c[1]] > 0
    m._kept[:] = 0.0  # nothing seen: no room
    assert not segment(m).any()


def _turn_in_place(recogniser: RoomRecogniser, kind: int | None) -> tuple[World, RoomExtents]:
    """Val episode 9700's start (a used seed), turned through two full circles; its frames fold
    into RoomExtents named `3`, with the recogniser's blocks (`kind` None) or blocks that all say
    `kind`."""
    spec = make_episodes("vln", "val", 1, seed_offset=9700)[0]
    w = World(spec)
    w.reset()
    x = RoomExtents(w.pose[:2], 90.0, len(ROOM_LABELS), named=3)
    for k in range(24):
        o = w.observe()
        probs = recogniser.probs(o.rgb, o.depth)
        if kind is not None:
            probs = np.zeros_like(probs)
            probs[..., kind] = 1.0
        x.update(w.pose, o.depth, probs, 0.1 * k)
        w.step_action("turn left 30 degrees")
    x.split()
    return w, x


def test_a_real_room_seen_from_inside_is_one_component_of_it(recogniser: RoomRecogniser) -> None:
    w, x = _turn_in_place(recogniser, None)
    here = x.room_at(w.pose[:2])
    assert here > 0
    assert x.views[here] >= xmod.READ_VIEWS  # two turns read the room whole
    assert xmod.SEGMENT_S == 1.0 and x.splits == 4  # at t = 0, 1 and 2 s, and the last
    rooms = w.scene.rooms
    (home,) = [rm for rm in rooms if rm.contains(*w.pose[:2])]
    xy = x.map.cell_centres(x.lab == here)
    inside = np.array([home.contains(px, py) for px, py in xy])
    assert len(xy) > 300 and inside.mean() >= 0.9  # the component lies in the robot's true room


def test_only_a_room_read_as_another_kind_is_vetoed_and_costed(recogniser: RoomRecogniser) -> None:
    w, other = _turn_in_place(recogniser, kind=7)  # every block says another kind than 3
    xy = w.pose[:2]
    here = other.room_at(xy)
    assert other.share[here] == 0.0 and other.reads_other(here)
    assert other.other_kind(xy) and other.frontier_cost(xy) == xmod.FRONTIER_M
    assert not other.other_kind(np.array([999.0, 999.0]))  # off the map: no room, no veto
    assert other.frontier_cost(np.array([999.0, 999.0])) == 0.0
    _, named = _turn_in_place(recogniser, kind=3)  # the named kind: never vetoed
    assert not named.other_kind(xy) and named.frontier_cost(xy) == 0.0
    few = RoomExtents(xy, 90.0, len(ROOM_LABELS), named=3)  # too few views to read
    few.map, few.S = other.map, other.S * (0.5 * xmod.READ_VIEWS / other.views[here])
    few.split()
    assert not few.other_kind(xy)
    with pytest.raises(ValueError, match="named room index"):
        RoomExtents(xy, 90.0, 4, named=4)


def test_the_seeker_reads_extents_only_for_an_instruction_that_names_a_room(
    recogniser: RoomRecogniser,
) -> None:
    det = TargetDetector.load()
    specs = make_episodes("vln", "val", 40, seed_offset=9700)
    named = next(s for s in specs if target_room(s.instruction) in xmod.READ_KINDS)
    unread = next(s for s in specs if target_room(s.instruction) == "reading corner")
    bare = next(s for s in specs if target_room(s.instruction) is None)
    for spec in (bare, unread):  # no room named, or one not read whole: no extents
        sk = Seeker(spec.instruction, det, World(spec).pose, 90.0, room_extents=recogniser)
        assert sk.extents is None and sk.explorer.frontier_cost is None
    assert set(xmod.READ_KINDS) < set(recogniser.cfg.labels)
    w = World(named)
    sk = Seeker(named.instruction, det, w.pose, 90.0, room_extents=recogniser)
    assert sk.extents is not None and sk.rooms is None
    assert sk.extents.named == ROOM_LABELS.index(str(target_room(named.instruction)))
    assert sk.explorer.frontier_cost == sk.extents.frontier_cost
    for k in range(3):  # real frames: the recogniser's blocks land on the extents' cells
        o = w.observe()
        assert sk.step(w.pose, o.rgb, o.depth, 0.1 * k)
    assert sk.extents.S.sum() > 100 and sk.extents.splits == 1
    # an estimate in a room read as another kind is refused, and counted
    _, other = _turn_in_place(recogniser, kind=(sk.extents.named + 1) % len(ROOM_LABELS))
    xy = other.map.cell_centres(other.lab == other.room_at(other.map._origin + 16.0))[0]
    sk.extents = other
    assert sk.other_room(xy) and sk.extent_vetoes == 1 and sk.room_net_vetoes == 0
    assert not Seeker(named.instruction, det, w.pose, 90.0).other_room(xy)  # off: no veto
    both = Seeker(
        named.instruction, det, w.pose, 90.0, room_net=recogniser, room_extents=recogniser
    )
    assert both.rooms is not None and both.extents is not None
    cost = both.explorer.frontier_cost
    assert cost is not None and cost(xy) == 0.0  # nothing read by either yet
    both.extents.S, both.extents.map = other.S, other.map
    both.extents.split()
    assert cost(xy) == pytest.approx(both.rooms.distance_to_named(xy) + xmod.FRONTIER_M)


def test_a_held_estimate_keeps_its_evidence_and_is_released_when_its_room_reads_right(
    recogniser: RoomRecogniser,
) -> None:
    """`extents_hold`: an estimate in a room read as another kind is skipped, not refuted; when
    the room reads as the named kind it is the estimate again; and when the search runs out
    while a place is held, the extents veto nothing more. Off, the same veto refutes it."""
    det = TargetDetector.load()
    spec = next(
        s
        for s in make_episodes("vln", "val", 40, seed_offset=9700)
        if target_room(s.instruction) in xmod.READ_KINDS
    )
    w, other = _turn_in_place(recogniser, kind=7)  # its room reads as another kind than 3
    _, right = _turn_in_place(recogniser, kind=3)  # the same room read as the named kind
    o = w.observe()
    xy = w.pose[:2] + np.array([2.0, 0.0])  # beyond ARRIVE_M: no arrival check
    assert other.other_kind(xy) and not right.other_kind(xy)

    def seeker(hold: bool, seen: bool = True) -> Seeker:
        sk = Seeker(spec.instruction, det, w.pose, 90.0, room_extents=recogniser, extents_hold=hold)
        sk.extents = other
        if seen:  # the explorer has frontiers to go to
            sk.explorer.map.update(o.depth, w.pose, 0.0)
        r, c = sk.evidence.cell(xy)  # type: ignore[misc]
        sk.evidence.L[r - 1 : r + 2, c - 1 : c + 2] = 6.0  # a sure estimate at xy
        return sk

    refuting = seeker(hold=False)
    refuting._decide(w.pose, o.depth, 0.0)
    assert refuting.est is None and refuting.evidence.at(xy) < 0.0  # refuted for the episode

    sk = seeker(hold=True)
    sk._decide(w.pose, o.depth, 0.0)
    assert sk.est is None and sk.extent_vetoes >= 1 and len(sk.held) >= 1
    assert sk.evidence.at(xy) == 6.0 and not sk.extents_lifted  # kept, and the search goes on
    assert sk.explorer.frontier is not None
    sk.extents = right  # more views: the room now reads as the named kind
    sk._decide(w.pose, o.depth, 0.1)
    assert not sk.held and sk.extent_releases >= 1
    assert sk.est is not None and float(np.hypot(*(sk.est - xy))) <= 0.3

    blind = seeker(hold=True, seen=False)  # nothing seen: the search finds no frontier
    blind._decide(w.pose, o.depth, 0.0)
    assert blind.extents_lifted and not blind.held and blind.extent_releases >= 1
    assert not blind.other_room(xy)  # lifted: the extents veto nothing more
