"""Shipped checkpoints (sparkd/assets) load by default and run end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest

from sparkd.models.checkpoint import ASSETS

ALL = (
    "planner", "planner_fast", "critic", "vlm", "bridge", "bridge_meanpool", "layout_prior",
)  # fmt: skip


def shipped(name: str) -> bool:
    return (ASSETS / name / "model.safetensors").exists()


def test_assets_within_budget_and_documented() -> None:
    total = 0
    for name in ALL:
        if not shipped(name):
            continue
        d = ASSETS / name
        total += sum(f.stat().st_size for f in d.iterdir() if f.suffix in (".safetensors", ".json"))
        json.loads((d / "config.json").read_text())
        meta = json.loads((d / "train.json").read_text())
        assert meta, f"{name} has empty training metadata"
        assert not list(d.glob("*.state.safetensors")), "training state must not ship"
    assert total <= 25 * 2**20


@pytest.mark.parametrize("variant", ["wide", "fast"])
def test_shipped_planner_runs(variant: str) -> None:
    from sparkd.models.planner import VARIANTS, FlowPlanner, PointGoal

    assert shipped(VARIANTS[variant]), f"the {VARIANTS[variant]} checkpoint is not shipped"
    p = FlowPlanner.load(variant=variant)
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, (64, 64, 3), dtype=np.uint8)
    depth = np.full((64, 64), 4.0, np.float32)
    res = p.plan(rgb, depth, PointGoal(np.array([4.0, 0.0])))
    assert res.candidates.shape == (16, 12, 3)
    assert res.traj[-1, 0] > 0.3  # an open view and a goal ahead: it moves forward


def test_the_fast_planner_shares_c_t_and_samples_like_the_wide_one() -> None:
    import torch

    from sparkd.models.planner import FlowPlanner, PointGoal
    from sparkd.train.distill import SHARED_PREFIXES

    default, fast = FlowPlanner.load(), FlowPlanner.load(variant="fast")
    assert default.cfg.vf_width is None  # FlowPlanner.load() is the wide one, the teacher
    assert fast.cfg.vf_width is not None and fast.cfg.vf_width < default.cfg.d
    shared = {k: v for k, v in default.net.state_dict().items() if k.startswith(SHARED_PREFIXES)}
    fast_state = fast.net.state_dict()
    assert shared and all(torch.equal(fast_state[k], v) for k, v in shared.items())
    rng = np.random.default_rng(1)
    rgb = rng.integers(0, 255, (64, 64, 3), dtype=np.uint8)
    depth = np.full((64, 64), 4.0, np.float32)
    goal = PointGoal(np.array([3.0, 1.0]))
    a, b = (p.plan(rgb, depth, goal, seed=3) for p in (default, fast))
    gap = np.linalg.norm(a.candidates[:, -1, :2] - b.candidates[:, -1, :2], axis=-1)
    assert float(gap.mean()) < 0.3  # the same noise ends within a few tens of cm (m)


@pytest.mark.skipif(
    not all(shipped(n) for n in ("vlm", "bridge", "planner")), reason="no VLN stack"
)
def test_shipped_vln_stack_runs() -> None:
    from sparkd.models.bridge import LatentBridge
    from sparkd.models.planner import FlowPlanner, SlotGoal
    from sparkd.models.vlm import VlmReasoner

    r, b, p = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
    frames = np.random.default_rng(0).integers(0, 255, (8, 64, 64, 3), dtype=np.uint8)
    steps = list(r.generate(frames, "Walk towards the brown desk in the office area.", 40))
    assert steps[-1].final and len(steps) >= 8
    hidden = np.stack([s.hidden for s in steps])
    assert hidden.shape[1:] == (len(r.stream_layers), r.hidden_dim)
    slots = b(hidden)
    assert slots.shape == p.slot_shape
    res = p.plan(frames[-1], np.full((64, 64), 3.0, np.float32), SlotGoal(slots))
    assert np.isfinite(res.traj).all()


@pytest.mark.skipif(
    not all(shipped(n) for n in ("vlm", "bridge", "planner")), reason="no VLN stack"
)
def test_shipped_vln_stack_heads_toward_the_named_object_in_view() -> None:
    """Instruction sensitivity of the shipped trio on 12 VAL (scene, pose) pairs with both
    objects in view: τ* must head toward the object the instruction names, not the other one, in
    ≥ 75 % of the 24 runs (chance: 50 %; the shipped set gets 22/24 here, 86.7 % on 150 val
    pairs). A checkpoint that ignores the instruction fails this."""
    from sparkd.models.bridge import LatentBridge
    from sparkd.models.planner import FlowPlanner
    from sparkd.models.vlm import VlmReasoner
    from sparkd.train.contrast import generate_pairs
    from sparkd.train.evaluate import visible_direction_check

    pairs = generate_pairs(12, split="val", seed_offset=0, seed=5, for_eval=True)
    res = visible_direction_check(
        pairs, VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
    )
    assert res["pairs"] == 12
    assert res["toward_target_pct"] >= 75.0, res
