"""The seek front-end's two bridges (`bridge_label`, xattn; `bridge_meanpool_label`, meanpool):
both were trained on label answers teacher-forced through the shipped VLM, so the planner follows
what a front-end answer says with either, and `meanpool` vs `stream` under `front_end: seek`
compares the bridges, not two trainings."""

from __future__ import annotations

import numpy as np
import pytest

from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World

ANSWER = (
    "head {} . target red couch not visible . no person near . goal far . the next action is {}"
)


@pytest.fixture(scope="module")
def view() -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """The first frame of val VLN episode 8788, repeated as the VLM's 8 frames."""
    (spec,) = make_episodes("vln", "val", 1, seed_offset=8788)
    obs = World(spec).observe()
    frames = np.repeat(obs.rgb[None], 8, axis=0)
    return obs.rgb, obs.depth, frames, spec.instruction


@pytest.mark.parametrize(
    ("asset", "kind"), [("bridge_label", "xattn"), ("bridge_meanpool_label", "meanpool")]
)
def test_the_planner_turns_the_way_a_front_end_answer_says(view, asset: str, kind: str) -> None:  # type: ignore[no-untyped-def]
    rgb, depth, frames, instruction = view
    reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
    bridge = LatentBridge.load(str(asset_dir(asset)))
    assert bridge.net.cfg.kind == kind
    ends = {}
    for heading, action in (("left", "turn left 30 degrees"), ("right", "turn right 30 degrees")):
        say = ANSWER.format(heading, action)
        hidden = np.stack([s.hidden for s in reasoner.generate(frames, instruction, say=say)])
        slots = bridge(hidden)
        ends[heading] = planner.plan(rgb, depth, SlotGoal(slots), seed=0).traj[-1]
    # robot frame: +y is to the left; the two answers' τ* end on their own sides, apart
    assert ends["left"][1] > ends["right"][1] + 0.5, ends
    wrapped = {h: float(np.angle(np.exp(1j * e[2]))) for h, e in ends.items()}
    assert wrapped["left"] > 0 > wrapped["right"], wrapped  # headings turned to their sides
