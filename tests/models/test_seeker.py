"""The seek front-end: the instruction's target, the detector's query, evidence on the world grid,
and the seeker closing the loop through the VLM's teacher-forced stream on a real episode."""

from __future__ import annotations

import numpy as np
import pytest

from sparkd.models import evidence as evmod
from sparkd.models.detector import QueryError, TargetDetector
from sparkd.models.evidence import TargetEvidence
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import target_phrase


@pytest.fixture(scope="module")
def detector() -> TargetDetector:
    return TargetDetector.load()


def test_target_phrase_reads_the_target_of_every_instruction() -> None:
    specs = [s for split in ("train", "val") for s in make_episodes("vln", split, 120)]
    bare = 0
    for s in specs:
        phrase = target_phrase(s.instruction)
        # a bare name is the scene's only object of that name (`_object_phrase`)
        assert phrase in (s.target_object, s.target_object.split()[1]), s.instruction
        bare += phrase != s.target_object
    assert 0 < bare < len(specs)  # both forms occur
    assert target_phrase("Go to the kitchen and make tea.") is None
    assert target_phrase("") is None


def test_query_takes_every_colour_for_a_bare_name(detector: TargetDetector) -> None:
    q = detector.query("green couch")
    assert len(q.colors) == 1 and detector.cfg.colors[q.colors[0]] == "green"
    assert detector.cfg.names[q.name_index] == "couch"
    assert len(detector.query("couch").colors) == len(detector.cfg.colors)
    for bad in ("purple spaceship", "couch green", "", "a green couch"):
        with pytest.raises(QueryError, match="colour"):
            detector.query(bad)


def _frame(depth_at_target: float) -> tuple[np.ndarray, np.ndarray]:
    """A 64×64 depth frame of open space (clipped at 5 m) with a surface in the middle blocks
    at `depth_at_target`, and blocks saying the target is there."""
    depth = np.full((64, 64), 5.0, np.float32)
    depth[24:40, 28:36] = depth_at_target
    blocks = np.zeros((16, 16))
    blocks[6:10, 7:9] = 0.99
    return depth, blocks


def test_evidence_places_the_target_at_its_blocks_depth() -> None:
    ev = TargetEvidence(np.zeros(2), 90.0, pos_weight=5.0)
    pose = np.array([0.0, 0.0, 0.0])  # at the origin, facing +x
    depth, blocks = _frame(3.0)
    sure = [ev.update(pose, depth, 0.99, blocks) for _ in range(3)]
    xy, score = ev.best()
    assert score >= 3.0  # the seeker's GO after a few consistent frames
    assert abs(xy[0] - 3.0) < 0.5 and abs(xy[1]) < 0.5
    assert not any(sure)  # 3 m away: not near enough to stop on
    near_depth, _ = _frame(1.5)
    assert ev.update(pose, near_depth, 0.99, blocks)
    assert not ev.update(pose, near_depth, 0.5, blocks)  # not sure of "visible"


def test_a_refuted_place_gets_no_evidence_again() -> None:
    ev = TargetEvidence(np.zeros(2), 90.0, pos_weight=5.0)
    pose = np.array([0.0, 0.0, 0.0])
    depth, blocks = _frame(3.0)
    for _ in range(3):
        ev.update(pose, depth, 0.99, blocks)
    xy, _ = ev.best()
    ev.refute(xy)
    assert ev.at(xy) <= evmod.REFUTE
    for _ in range(5):
        ev.update(pose, depth, 0.99, blocks)
    assert ev.at(xy) <= evmod.REFUTE
    # a close obstacle without the target lowers its cell
    ev2 = TargetEvidence(np.zeros(2), 90.0, pos_weight=5.0)
    ev2.update(pose, *_frame(2.0)[:1], 0.01, np.zeros((16, 16)))
    assert ev2.at(np.array([2.1, 0.0])) < 0


def test_the_seeker_finds_and_stops_at_the_named_target(detector: TargetDetector) -> None:
    """Val episode 8788 (its instruction names a colour): the front-end's answers, teacher-forced
    through the shipped VLM and carried by the label bridge's slots alone, bring the robot to the
    target, where a "stop" answer ends the episode; every cycle's text is the front-end's."""
    from sparkd.models.bridge import LatentBridge
    from sparkd.models.checkpoint import asset_dir
    from sparkd.models.planner import FlowPlanner
    from sparkd.models.vlm import VlmReasoner
    from sparkd.train.evaluate import run_vln

    (spec,) = make_episodes("vln", "val", 1, seed_offset=8788)
    texts: list[str] = []
    result, agree = run_vln(
        spec,
        VlmReasoner.load(),
        LatentBridge.load(str(asset_dir("bridge_label"))),
        FlowPlanner.load(),
        detector=detector,
        on_cycle=lambda t, text, n: texts.append(text),
    )
    assert result.success and result.end_reason == "stop"
    assert all(t.startswith("head ") for t in texts)
    assert texts[-1].split()[:2] == ["head", "stop"]
    assert sum(t.split()[:2] == ["head", "stop"] for t in texts) == 1
    assert agree != agree  # nan: the early-intent check is the VLM's own answers'


def test_the_turn_clamp_names_no_heading_further_off(detector: TargetDetector) -> None:
    """A waypoint behind the robot is said as "back" as it lies, as "sharp" with the answer's
    heading clamped to 100°, and as "left"/"right" at 40°; ahead stays ahead; a clamp outside
    (0, 180] is refused."""
    from sparkd.models.seeker import Seeker

    (spec,) = make_episodes("vln", "val", 1, seed_offset=8788)
    pose = np.array([1.0, 2.0, 0.5])
    behind_left = pose[:2] + 3.0 * np.array([np.cos(0.5 + 2.9), np.sin(0.5 + 2.9)])
    ahead = pose[:2] + 3.0 * np.array([np.cos(0.5), np.sin(0.5)])
    heads = {}
    for clamp in (None, 100.0, 40.0):
        s = Seeker(spec.instruction, detector, pose, 90.0, turn_clamp_deg=clamp)
        s.wp = behind_left
        heads[clamp] = s.answer(pose).split(" . ")[0]
        s.wp = ahead
        assert s.answer(pose).startswith("head ahead")
    assert heads == {None: "head back", 100.0: "head sharp left", 40.0: "head left"}
    for bad in (0.0, -10.0, 200.0):
        with pytest.raises(ValueError, match="turn_clamp_deg"):
            Seeker(spec.instruction, detector, pose, 90.0, turn_clamp_deg=bad)


@pytest.mark.parametrize("memory", [False, True])
def test_route_memory_starts_the_estimates_route_on_what_the_explorer_mapped(
    detector: TargetDetector, memory: bool
) -> None:
    """A wall the explorer's map holds between the robot and a new estimate: with
    `route_memory` the estimate's route map is a copy that holds it too (and the route goes round
    it); without, a new map that has seen nothing, whose route runs straight through. The copy
    is the route's own: updating it leaves the explorer's map as it was."""
    from sparkd.models.seeker import Seeker

    (spec,) = make_episodes("vln", "val", 1, seed_offset=8788)
    pose = np.array([0.0, 0.0, 0.0])
    s = Seeker(spec.instruction, detector, pose, 90.0, route_memory=memory)
    m = s.explorer.map
    xy = m.cell_centres(np.ones_like(m.kept))
    wall = (np.abs(xy[:, 0] - 2.0) < 0.15) & (np.abs(xy[:, 1]) < 2.0)
    m._kept.reshape(-1)[wall] = 5.0
    goal = np.array([4.0, 0.0])
    route_map = s._route_map(pose, goal)
    assert route_map is not m
    assert bool(route_map.kept.any()) == memory
    route = route_map.route(pose[:2])
    assert route is not None and np.allclose(route[-1], goal, atol=0.2)
    detour = float(np.abs(route[:, 1]).max())
    assert (detour > 1.5) if memory else (detour < 0.3)
    route_map._kept[...] = 0.0
    assert int(m.kept.sum()) == int(wall.sum())
