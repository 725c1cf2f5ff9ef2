"""The slot intent probe and the planner's turn in place for slot goals (sparkd.models.intent)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.intent import IntentConfig, IntentProbe, SlotTurn, SlotTurnConfig
from sparkd.models.reasoning import HEADINGS
from sparkd.models.vlm import VlmReasoner
from sparkd.train import intent as train_intent


@pytest.fixture(scope="module")
def parts() -> tuple[VlmReasoner, LatentBridge, IntentProbe]:
    return (
        VlmReasoner.load(),
        LatentBridge.load(str(asset_dir("bridge_label"))),
        IntentProbe.load(asset_dir("intent_label")),
    )


def slots_of(
    reasoner: VlmReasoner, bridge: LatentBridge, text: str, k: int | None = None
) -> np.ndarray:
    frames = np.zeros((reasoner.cfg.n_frames, 64, 64, 3), np.uint8)
    instr = "Walk to the white table in the kitchen."
    hidden = np.stack([s.hidden for s in reasoner.generate(frames, instr, say=text)])
    return bridge(hidden[: k or len(hidden)])


ANSWER = (
    "head {} . target white table not visible . no person near . goal far . the next action is {}"
)


def test_the_shipped_probe_reads_the_heading_of_label_answers(parts) -> None:  # type: ignore[no-untyped-def]
    reasoner, bridge, probe = parts
    cases = {
        "back": "turn left 45 degrees",
        "sharp left": "turn left 45 degrees",
        "sharp right": "turn right 45 degrees",
        "ahead": "move forward 75 cm",
        "left": "turn left 30 degrees",
    }
    for heading, action in cases.items():
        got, p = probe.predict(slots_of(reasoner, bridge, ANSWER.format(heading, action)))
        assert got == heading and p > 0.5, (heading, got, p)


def test_the_shim_turns_on_a_sure_back_or_sharp_intent_and_hands_back(parts) -> None:  # type: ignore[no-untyped-def]
    reasoner, bridge, probe = parts
    shim = SlotTurn(probe)
    ahead = slots_of(reasoner, bridge, ANSWER.format("ahead", "move forward 75 cm"))
    right = slots_of(reasoner, bridge, ANSWER.format("sharp right", "turn right 45 degrees"))
    back = slots_of(reasoner, bridge, ANSWER.format("back", "turn left 45 degrees"))
    assert shim.step(ahead) is None and shim.turns == 0
    out = shim.step(right)
    assert out is not None and shim.turns == 1 and out.shape == (shim.cfg.horizon, 3)
    assert np.allclose(out[:, :2], 0.0) and np.all(out[:, 2] < 0)  # in place, to the right
    out = shim.step(back)  # "back" keeps the side of the turn in progress
    assert out is not None and np.all(out[:, 2] < -np.radians(120)) and shim.turns == 1
    assert shim.step(ahead) is None  # the intent lies ahead again: the planner's τ* stands
    shim.reset()
    out = shim.step(back)  # a new episode's "back" with no sharp intent before: to the left
    assert out is not None and np.all(out[:, 2] > 0) and shim.turns == 2


def test_a_back_only_shim_leaves_sharp_intents_to_the_planner_but_is_steered_by_them(parts) -> None:  # type: ignore[no-untyped-def]
    reasoner, bridge, probe = parts
    shim = SlotTurn(probe, SlotTurnConfig(on=("back",)))
    right = slots_of(reasoner, bridge, ANSWER.format("sharp right", "turn right 45 degrees"))
    back = slots_of(reasoner, bridge, ANSWER.format("back", "turn left 45 degrees"))
    left = slots_of(reasoner, bridge, ANSWER.format("left", "turn left 30 degrees"))
    assert shim.step(right) is None and shim.turns == 0  # sharp: the planner's τ* stands
    out = shim.step(back)  # "back" takes the side of the last sharp intent: right
    assert out is not None and np.all(out[:, 2] < -np.radians(120)) and shim.turns == 1
    out = shim.step(right)  # mid-turn, a sharp intent keeps it turning, to its side
    assert out is not None and np.all(out[:, 2] < 0) and shim.turns == 1
    assert shim.step(left) is None  # "left": the planner takes over


def test_the_robot_executes_the_slot_turn_in_place(parts) -> None:  # type: ignore[no-untyped-def]
    """The real world's tracker: a "head back" intent turns the robot on the spot."""
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.world import World

    reasoner, bridge, probe = parts
    world = World(make_episodes("vln", "train", 1, seed_offset=3)[0])
    start = world.pose
    shim = SlotTurn(probe)
    back = slots_of(reasoner, bridge, ANSWER.format("back", "turn left 45 degrees"))
    for _ in range(10):  # one second
        out = shim.step(back)
        assert out is not None
        world.step(out)
    assert np.hypot(*(world.pose[:2] - start[:2])) < 0.02
    turned = (world.pose[2] - start[2] + np.pi) % (2 * np.pi) - np.pi
    assert turned > 0.5  # to the left, by more than 0.5 rad in a second


def test_the_probe_refuses_slots_of_another_shape() -> None:
    probe = IntentProbe(IntentConfig())
    with pytest.raises(ValueError, match="slots must be"):
        probe.predict(np.zeros((4, 128), np.float32))


def test_a_few_training_steps_lower_the_loss_and_the_checkpoint_round_trips(tmp_path) -> None:  # type: ignore[no-untyped-def]
    reasoner = VlmReasoner.load()
    bridge = LatentBridge.load(str(asset_dir("bridge_label")))
    data = train_intent.make_data(4, 3, reasoner, bridge)
    assert data["slots"].shape[0] == len(data["heading"]) > 0
    assert set(np.unique(data["heading"])) <= set(range(len(HEADINGS)))
    probe, meta = train_intent.train(data, held_out=1, steps=60, batch=64)
    assert meta["final_loss"] < meta["first_loss"]
    probe.save(tmp_path / "p", train_meta=meta)
    back = IntentProbe.load(tmp_path / "p")
    x = torch.from_numpy(data["slots"][:5])
    assert torch.allclose(back(x), probe(x), atol=1e-2)  # fp16 on disk
