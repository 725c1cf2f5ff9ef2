"""The motion-aware planner: widened from a trained one it plans exactly as before, and trained
on two-frame episodes it learns what only the previous frame shows."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from sparkd.models.planner import FlowPlanner, FlowPlannerNet, PlannerConfig, PointGoal, with_motion
from sparkd.train.planner import concat, train_planner

TINY = PlannerConfig(d=16, enc_channels=(4, 8, 8, 16), n_layers=1, n_heads=2)


def test_widened_planner_plans_exactly_as_its_source() -> None:
    torch.manual_seed(0)
    src = FlowPlannerNet(TINY)
    for p in src.parameters():  # not the zero-initialised output layer of a fresh net
        p.data.normal_(0.0, 0.1)
    wide = with_motion(src)
    assert wide.cfg.motion and not src.cfg.motion
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, (64, 64, 3), dtype=np.uint8)
    depth = rng.uniform(0.5, 5.0, (64, 64))
    goal = PointGoal(np.array([3.0, 1.0]))
    a = FlowPlanner(src).plan(rgb, depth, goal, seed=3).candidates
    b = (
        FlowPlanner(wide)
        .plan(rgb, depth, goal, seed=3, prev_depth=rng.uniform(0.5, 5.0, (64, 64)), ego=np.ones(3))
        .candidates
    )
    np.testing.assert_allclose(a, b, atol=1e-5)
    assert np.abs(a).max() > 0.1  # the comparison is not between two zero outputs
    with pytest.raises(ValueError, match="already"):
        with_motion(wide)


def _approach_data(n: int, seed: int) -> dict[str, np.ndarray]:
    """Episodes of two frames 0.5 s apart. The current frame always shows an obstacle at ~1 m;
    only the earlier frame tells whether it was far (it is approaching: the expert slows to a
    crawl) or already there (standing: the expert drives on at full speed). Trajectories go
    straight, so mirroring does not change the label."""
    rng = np.random.default_rng(seed)
    approaching = rng.random(n) < 0.5
    depth = rng.uniform(1.0, 1.2, (2 * n, 64, 64)).astype(np.float16)
    depth[0::2] += np.where(approaching, 3.0, 0.0)[:, None, None].astype(np.float16)
    ts = np.linspace(0.25, 3.0, 12)
    fast = np.stack([ts, 0 * ts, 0 * ts], -1)
    speed = np.where(np.repeat(approaching, 2), 0.15, 1.0)
    return {
        "rgb": np.full((2 * n, 64, 64, 3), 128, np.uint8),
        "depth": depth,
        "pose": np.zeros((2 * n, 3), np.float32),
        "goal": np.tile([3.0, 0.0], (2 * n, 1)).astype(np.float32),
        "traj": (speed[:, None, None] * fast[None]).astype(np.float32),
        "t": np.tile([0, 10], n).astype(np.int32),
        "episode": np.repeat(np.arange(n), 2).astype(np.int32),
    }


def _gap(planner: FlowPlanner) -> float:
    """Mean final x of the plans for a walker standing at 1 m minus one approaching."""
    near = np.full((64, 64), 1.1)
    rgb = np.full((64, 64, 3), 128, np.uint8)
    ends = {}
    for name, prev in (("standing", near), ("approaching", near + 3.0)):
        c = planner.plan(
            rgb, near, PointGoal(np.array([3.0, 0.0])), seed=1, prev_depth=prev, ego=np.zeros(3)
        ).candidates
        ends[name] = float(c[:, -1, 0].mean())
    return ends["standing"] - ends["approaching"]


@pytest.mark.parametrize("motion", [True, False])
def test_planner_uses_the_previous_frame(tmp_path: Path, motion: bool) -> None:
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        meta = train_planner(
            _approach_data(48, 0),
            tmp_path / "p",
            steps=200,
            batch=16,
            lr=3e-3,
            cfg=TINY,
            motion=motion,
        )
    finally:
        torch.set_num_threads(threads)
    assert meta["final_loss"] < meta["first_loss"]
    gap = _gap(FlowPlanner.load(str(tmp_path / "p")))
    if motion:
        assert gap > 1.0  # full speed ends ~3 m out, a crawl ~0.45 m
    else:
        assert abs(gap) < 0.3  # one frame cannot tell the two apart


def test_motion_training_needs_poses_and_episodes(tmp_path: Path) -> None:
    d = _approach_data(4, 0)
    del d["pose"]
    with pytest.raises(ValueError, match="pose"):
        train_planner(d, tmp_path / "p", steps=1, cfg=TINY, motion=True)


def test_concat_keeps_episodes_of_different_files_apart() -> None:
    a, b = _approach_data(2, 0), _approach_data(3, 1)
    out = concat([a, b])
    assert out["episode"].tolist() == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]
    assert len(out["pose"]) == 10
