"""The room recogniser and its evidence on the world grid: the shipped net reads room kinds of
held-out val frames well above chance, the grid places blocks where their depth says, and the
seeker searches toward and refuses estimates outside the named room on a real episode."""

from __future__ import annotations

import numpy as np
import pytest

from sparkd.models import room_evidence as rmod
from sparkd.models.detector import TargetDetector
from sparkd.models.room_evidence import RoomEvidence
from sparkd.models.room_net import ROOM_LABELS, RoomNetConfig, RoomRecogniser
from sparkd.models.seeker import Seeker
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import target_room
from sparkd.sim.world import World
from sparkd.train.room_net import evaluate_room_net, gen_room_data


@pytest.fixture(scope="module")
def recogniser() -> RoomRecogniser:
    return RoomRecogniser.load()


def test_the_shipped_recogniser_reads_rooms_of_val_frames(recogniser: RoomRecogniser) -> None:
    assert recogniser.cfg == RoomNetConfig() and recogniser.cfg.labels == ROOM_LABELS
    d = gen_room_data("val", 6, 20, seed_offset=9700)  # val scenes, never a train one
    p = recogniser.probs(d["rgb"][0], d["depth"][0].astype(np.float32))
    assert p.shape == (16, 16, len(ROOM_LABELS))
    assert np.allclose(p.sum(-1), 1.0, atol=1e-5)
    scores = evaluate_room_net(recogniser, d)
    assert scores["labelled_blocks"] > 5000
    # better than always saying the commonest room by a wide margin (57.8 % over 2400 frames)
    assert scores["block_accuracy"] > scores["majority_accuracy"] + 0.2
    with pytest.raises(ValueError, match="not one of"):
        recogniser.label_index("ballroom")


def _wall(depth_m: float) -> np.ndarray:
    return np.full((64, 64), depth_m, np.float32)  # a surface across the whole view


def _probs(kind: int, p: float = 0.95) -> np.ndarray:
    out = np.full((16, 16, len(ROOM_LABELS)), (1 - p) / (len(ROOM_LABELS) - 1), np.float32)
    out[..., kind] = p
    return out


def test_room_evidence_places_blocks_at_their_depth_and_reads_the_named_room() -> None:
    ev = RoomEvidence(np.zeros(2), 90.0, len(ROOM_LABELS), named=3)
    pose = np.array([0.0, 0.0, 0.0])  # facing +x
    assert ev.distance_to_named(np.zeros(2)) == 0.0  # nothing read yet: no pull
    ev.update(pose, _wall(3.0), _probs(3))
    cells = ev.named_cells()
    assert len(cells) > 0 and np.all(np.abs(cells[:, 0] - 3.0) <= 0.5)
    assert ev.distance_to_named(np.zeros(2)) == pytest.approx(3.0, abs=0.3)
    assert ev.distance_to_named(np.array([3.0, 0.0])) < 0.3
    assert not ev.refutes(np.array([3.0, 0.0]))  # it reads as the named room
    before = ev.S.copy()
    ev.update(pose, _wall(5.0), _probs(5))  # clipped depth: nothing seen, nothing added
    assert np.array_equal(ev.S, before)
    other = RoomEvidence(np.zeros(2), 90.0, len(ROOM_LABELS), named=3)
    other.update(pose, _wall(3.0), _probs(7))
    _, n = other.region(np.array([3.0, 0.0]))
    assert n >= rmod.REGION_N  # one frame's 256 blocks on a 3 m wall's few cells
    assert other.refutes(np.array([3.0, 0.0]))
    other.accept = (3, 7)  # a kind the recogniser confuses with the named one: no veto
    assert not other.refutes(np.array([3.0, 0.0]))
    other.accept = (3,)
    assert not other.refutes(np.array([-3.0, 0.0]))  # behind: never seen
    assert not other.refutes(np.array([99.0, 99.0]))  # off the grid
    with pytest.raises(ValueError, match="named room index"):
        RoomEvidence(np.zeros(2), 90.0, 4, named=4)


def test_the_seeker_reads_rooms_only_for_an_instruction_that_names_one(
    recogniser: RoomRecogniser,
) -> None:
    det = TargetDetector.load()
    specs = make_episodes("vln", "val", 40, seed_offset=9700)
    named = next(s for s in specs if target_room(s.instruction) is not None)
    bare = next(s for s in specs if target_room(s.instruction) is None)
    w = World(bare)
    sk = Seeker(bare.instruction, det, w.pose, 90.0, room_net=recogniser)
    assert sk.rooms is None and sk.explorer.frontier_cost is None
    w = World(named)
    sk = Seeker(named.instruction, det, w.pose, 90.0, room_net=recogniser)
    assert sk.rooms is not None
    assert sk.rooms.named == ROOM_LABELS.index(str(target_room(named.instruction)))
    assert sk.explorer.frontier_cost == sk.rooms.distance_to_named
    for k in range(5):  # real frames of the episode: the recogniser's blocks land on the grid
        o = w.observe()
        assert sk.step(w.pose, o.rgb, o.depth, 0.1 * k)
    assert sk.rooms.S.sum() > 100
    # an estimate the recogniser reads as another room is refused, and counted
    xy = w.pose[:2] + 3.0 * np.array([np.cos(w.pose[2]), np.sin(w.pose[2])])
    far = RoomEvidence(w.pose[:2], 90.0, len(ROOM_LABELS), named=sk.rooms.named)
    far.update(np.asarray(w.pose), _wall(3.0), _probs((sk.rooms.named + 1) % len(ROOM_LABELS)))
    sk.rooms = far
    assert sk.other_room(xy) and sk.room_net_vetoes == 1
    assert not Seeker(named.instruction, det, w.pose, 90.0).other_room(xy)  # off: no veto
