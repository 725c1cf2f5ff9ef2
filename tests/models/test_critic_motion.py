"""The motion-aware critic: previous frame + odometry in, and it learns what one frame cannot show."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch

from sparkd.models.critic import CriticConfig, SafetyCritic
from sparkd.models.obs import MotionHistory, ego_motion
from sparkd.models.planner import FlowPlanner, FlowPlannerNet, PlannerConfig, PointGoal
from sparkd.train.critic import previous_index, train_critic

TINY_M = CriticConfig(d=16, enc_channels=(4, 4, 8, 16), n_layers=1, n_heads=2, motion=True)


def test_ego_motion_is_the_old_pose_in_the_new_robot_frame() -> None:
    # now at (1, 0) facing +y: the old position (0, 0) lies 1 m to its left, heading -90°
    e = ego_motion(np.array([1.0, 0.0, math.pi / 2]), np.array([0.0, 0.0, 0.0]))
    assert np.allclose(e, [0.0, 1.0, -math.pi / 2], atol=1e-9)


def test_motion_history_returns_the_frame_half_a_second_old() -> None:
    h = MotionHistory(gap_s=0.5)
    for i in range(8):
        h.push(0.1 * i, np.full((4, 4), float(i)), np.array([0.1 * i, 0.0, 0.0]))
        depth, ego = h.previous(0.1 * i, np.array([0.1 * i, 0.0, 0.0]))
        if i < 5:
            assert depth is None and ego is None
        else:
            assert depth is not None and ego is not None
            assert float(depth[0, 0]) == i - 5  # the newest frame at least 0.5 s old
            assert np.allclose(ego, [-0.5, 0.0, 0.0], atol=1e-6)
    h.push(0.0, np.zeros((4, 4)), np.zeros(3))  # time went back: a new episode
    assert h.previous(0.4, np.zeros(3)) == (None, None)


def test_previous_index_stays_in_episode_and_needs_the_half_second_step() -> None:
    d = {"episode": np.array([0, 0, 0, 1, 1]), "t": np.array([0, 10, 30, 0, 10])}
    assert previous_index(d).tolist() == [0, 0, 2, 3, 3]


def _approach_data(n: int, seed: int) -> dict[str, np.ndarray]:
    """Episodes of two frames 0.5 s apart. The current frame always shows an obstacle at ~1 m;
    only the earlier frame tells whether it was far (it is approaching: the slow candidates are
    the safe ones) or already there (standing: the fast ones are). Candidates go straight, so
    the labels do not depend on left/right mirroring."""
    rng = np.random.default_rng(seed)
    approaching = rng.random(n) < 0.5
    depth = rng.uniform(1.0, 1.2, (2 * n, 64, 64)).astype(np.float16)
    depth[0::2] += np.where(approaching, 3.0, 0.0)[:, None, None].astype(np.float16)
    ts = np.linspace(0.25, 3.0, 12)
    fast = np.stack([ts, 0 * ts, 0 * ts], -1)
    cand = np.stack([fast, 0.3 * fast, 0.9 * fast, 0.27 * fast])  # (4, H, 3)
    fast_safe = np.array([1.0, -1.0, 1.0, -1.0])
    value = np.where(np.repeat(approaching, 2)[:, None], -fast_safe, fast_safe)
    value[0::2] = 0.0  # the earlier frames carry no label: only the current ones are scored
    return {
        "rgb": rng.integers(0, 255, (2 * n, 64, 64, 3), dtype=np.uint8),
        "depth": depth,
        "pose": np.zeros((2 * n, 3), np.float32),
        "cand": np.broadcast_to(cand, (2 * n, *cand.shape)).astype(np.float16),
        "value": value.astype(np.float32),
        "t": np.tile([0, 10], n).astype(np.int32),
        "episode": np.repeat(np.arange(n), 2).astype(np.int32),
    }


@pytest.mark.parametrize("motion", [True, False])
def test_critic_uses_the_previous_frame(tmp_path: Path, motion: bool) -> None:
    torch.manual_seed(0)
    cfg = CriticConfig(d=16, enc_channels=(4, 4, 8, 16), n_layers=1, n_heads=2, motion=motion)
    train, val = _approach_data(48, 0), _approach_data(16, 1)
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # tiny tensors: threads only add overhead
    try:
        meta = train_critic(train, tmp_path / "c", steps=150, batch=8, lr=3e-3, cfg=cfg, val=val)
    finally:
        torch.set_num_threads(threads)
    q = meta["val"]
    # Half the validation rows are the unlabelled earlier frames (value 0 for every candidate),
    # so a perfect pick scores 0.5 on average and a blind one about 0.
    if motion:
        assert q["picked_value"] > 0.35
    else:
        assert q["picked_value"] < 0.25  # one frame cannot tell approaching from standing


def test_planner_passes_motion_to_the_critic() -> None:
    torch.manual_seed(0)
    net = FlowPlannerNet(PlannerConfig(d=16, enc_channels=(4, 8, 8, 16), n_layers=1, n_heads=2))
    from sparkd.models.critic import SafetyCriticNet

    planner = FlowPlanner(net, SafetyCritic(SafetyCriticNet(TINY_M)))
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, (64, 64, 3), dtype=np.uint8)
    depth = rng.uniform(0.5, 5.0, (64, 64)).astype(np.float32)
    goal = PointGoal(np.array([3.0, 0.0]))
    plain = planner.plan(rgb, depth, goal, seed=3)
    moved = planner.plan(
        rgb, depth, goal, seed=3, prev_depth=depth * 0.5, ego=np.array([-0.4, 0.1, 0.2])
    )
    assert np.array_equal(plain.candidates, moved.candidates)  # same samples...
    assert not np.allclose(plain.scores, moved.scores)  # ...scored with the motion input


def test_trajectory_terms_are_the_obstacle_free_safety_value() -> None:
    from sparkd.models.critic import SafetyCriticNet, safety_value, trajectory_terms

    rng = np.random.default_rng(0)
    ts = np.linspace(0.25, 3.0, 12)
    trajs = np.stack(
        [
            np.stack([ts * v, np.sin(ts) * w, np.arctan(w * np.cos(ts))], -1)
            for v, w in rng.uniform(0, 1, (6, 2))
        ]
    ).astype(np.float32)
    far = np.full(trajs.shape[:2], 100.0)  # no wall near, no pedestrian: only the trajectory terms
    expected = safety_value(trajs, far, np.zeros((0, 4)), np.zeros(2))
    got = trajectory_terms(torch.as_tensor(trajs)).numpy()
    np.testing.assert_allclose(got, expected, atol=1e-5)
    assert got.std() > 0.05  # the terms really vary between these trajectories

    torch.manual_seed(0)
    cfg = CriticConfig(
        d=16, enc_channels=(4, 4, 8, 16), n_layers=1, n_heads=2, analytic_traj_terms=True
    )
    net = SafetyCriticNet(cfg).eval()
    z = net.encode(torch.rand(1, 4, 64, 64)).expand(6, -1, -1)
    with torch.no_grad():
        total = net.score(z, torch.as_tensor(trajs))
        learned = net.learned_score(z, torch.as_tensor(trajs))
    np.testing.assert_allclose(total.numpy(), learned.numpy() + got, atol=1e-5)
