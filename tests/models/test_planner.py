"""Flow planner + critic: shapes, cached observation encoding, selection, learning."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from tiny_planner import TINY, TINY_CRITIC, obs

from sparkd.models.critic import SafetyCritic, SafetyCriticNet, safety_value
from sparkd.models.obs import goal_features, rgbd_tensor
from sparkd.models.planner import (
    LANG,
    NONE,
    POINT,
    FlowPlanner,
    FlowPlannerNet,
    PointGoal,
    SlotGoal,
)


@pytest.fixture
def planner() -> FlowPlanner:
    torch.manual_seed(0)
    return FlowPlanner(FlowPlannerNet(TINY), SafetyCritic(SafetyCriticNet(TINY_CRITIC)))


@pytest.mark.parametrize(
    "goal",
    [None, PointGoal(np.array([3.0, -1.0])), SlotGoal(np.zeros((8, 32), np.float32))],
    ids=["none", "point", "slots"],
)
def test_plan_returns_nc_candidates(planner: FlowPlanner, goal: object) -> None:
    rgb, depth = obs()
    res = planner.plan(rgb, depth, goal, n_candidates=7, steps=3, seed=1)  # type: ignore[arg-type]
    assert res.candidates.shape == (7, 12, 3) and res.scores.shape == (7,)
    assert res.traj.shape == (12, 3) and res.traj.dtype == np.float32
    np.testing.assert_array_equal(res.traj, res.candidates[res.index])
    assert np.isfinite(res.candidates).all()


def test_critic_selection_is_argmax_and_random_differs(planner: FlowPlanner) -> None:
    rgb, depth = obs()
    res = planner.plan(rgb, depth, None, n_candidates=16, seed=3)
    assert res.index == int(np.argmax(res.scores))
    assert planner.critic is not None
    again = planner.critic.score(rgb, depth, res.candidates)
    np.testing.assert_allclose(again, res.scores, rtol=1e-5, atol=1e-6)
    picks = {planner.plan(rgb, depth, None, seed=s, select="random").index for s in range(12)}
    assert len(picks) > 1  # random selection really varies
    with pytest.raises(ValueError, match="select"):
        planner.plan(rgb, depth, None, select="best")  # type: ignore[arg-type]


def test_filter_rule_vetoes_unsafe_and_takes_the_consensus(planner: FlowPlanner) -> None:
    """critic_rule="filter": τ* is the medoid of the candidates the critic does not veto; if it
    vetoes all, the critic's best."""
    cands = torch.zeros(5, 12, 3)
    cands[:, :, 0] = torch.tensor([0.0, 1.0, 1.1, 1.2, 5.0])[
        :, None
    ]  # 1.1 is the medoid of 1.0–1.2
    scores = torch.tensor([3.0, 0.0, 0.0, 0.0, 2.0])
    planner.safe_threshold = -1.0
    assert planner._filter_select(cands, scores) == 2
    scores = torch.tensor(
        [3.0, -2.0, -2.0, -2.0, 2.0]
    )  # only 0 and 4 are safe: 0 is nearer the rest
    assert planner._filter_select(cands, scores) == 0
    assert planner._filter_select(cands, torch.full((5,), -3.0) + torch.arange(5.0) * 0.1) == 4
    # keep_fraction: only the best-scored share survives the veto, then the consensus decides
    planner.keep_fraction = 0.4  # 2 of 5: candidates 0 (3.0) and 4 (2.0)
    assert planner._filter_select(cands, torch.tensor([3.0, 0.0, 0.0, 0.0, 2.0])) == 0
    assert planner._filter_select(cands, torch.tensor([0.0, 3.0, 0.5, 2.0, 0.0])) in (1, 3)
    planner.keep_fraction = 1.0
    planner.critic_rule = "filter"
    rgb, depth = obs()
    res = planner.plan(rgb, depth, None, n_candidates=8, seed=2)
    assert res.index == planner._filter_select(
        torch.as_tensor(res.candidates), torch.as_tensor(res.scores)
    )


def test_mode_rule_lets_the_critic_choose_only_near_the_planners_mode(
    planner: FlowPlanner,
) -> None:
    cands = torch.zeros(5, 12, 3)
    cands[:, :, 0] = torch.tensor([1.0, 1.1, 1.2, 4.0, 5.0])[:, None]  # mode near 1.1
    scores = torch.tensor([0.0, 1.0, 2.0, 9.0, 8.0])  # the outliers score best
    planner.keep_fraction = 0.6  # 3 of 5 nearest the mode: 0, 1, 2
    assert planner._mode_select(cands, scores) == 2
    planner.keep_fraction = 1.0  # everything kept: the critic's argmax
    assert planner._mode_select(cands, scores) == 3
    planner.critic_rule, planner.keep_fraction = "mode", 0.5
    rgb, depth = obs()
    res = planner.plan(rgb, depth, None, n_candidates=8, seed=2)
    assert res.index == planner._mode_select(
        torch.as_tensor(res.candidates), torch.as_tensor(res.scores)
    )


def test_plan_is_deterministic_per_seed(planner: FlowPlanner) -> None:
    rgb, depth = obs()
    a = planner.plan(rgb, depth, None, seed=5).candidates
    b = planner.plan(rgb, depth, None, seed=5).candidates
    c = planner.plan(rgb, depth, None, seed=6).candidates
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_observation_encoded_once_per_plan(planner: FlowPlanner) -> None:
    calls = []
    h = planner.net.encoder.register_forward_hook(lambda *_: calls.append(1))
    rgb, depth = obs()
    planner.plan(rgb, depth, PointGoal(np.array([2.0, 0.0])), steps=5)
    h.remove()
    assert len(calls) == 1


def test_slot_goal_shape_is_checked(planner: FlowPlanner) -> None:
    rgb, depth = obs()
    with pytest.raises(ValueError, match="slots shape"):
        planner.plan(rgb, depth, SlotGoal(np.zeros((4, 32), np.float32)))


def test_goal_tokens_mask_by_modality() -> None:
    net = FlowPlannerNet(TINY)
    mod = torch.tensor([NONE, POINT, LANG])
    tok, mask = net.goal_tokens(mod, goal_features(torch.ones(3, 2)), torch.randn(3, 8, 32))
    assert tok.shape == (3, 8, 32)
    assert mask.tolist()[0] == [False] + [True] * 7
    assert mask.tolist()[1] == [False] + [True] * 7
    assert mask.tolist()[2] == [False] * 8


def test_flow_loss_falls_and_goal_steers_samples() -> None:
    """Two point goals (left / right) map to two trajectory families; after a few steps the
    sampled trajectories bend toward their goal."""
    torch.manual_seed(0)
    net = FlowPlannerNet(TINY)
    rgb, depth = obs()
    x = rgbd_tensor(np.repeat(rgb[None], 32, 0), np.repeat(depth[None], 32, 0))
    side = torch.tensor([1.0, -1.0]).repeat(16)  # (32,)
    t = torch.linspace(0.25, 3.0, 12)
    traj = torch.stack(
        [t.expand(32, -1), side[:, None] * 0.4 * t, side[:, None].expand(-1, 12) * 0.5], -1
    )
    goal = goal_features(torch.stack([torch.full((32,), 3.0), 2.0 * side], -1))
    opt = torch.optim.Adam(net.parameters(), lr=3e-3)
    losses = []
    for _ in range(150):
        loss = net.loss(x, traj, torch.full((32,), POINT), point=goal)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss.detach()))
    assert np.mean(losses[-10:]) < 0.5 * np.mean(losses[:10])
    p = FlowPlanner(net, None)
    left = p.plan(rgb, depth, PointGoal(np.array([3.0, 2.0])), seed=0).candidates
    right = p.plan(rgb, depth, PointGoal(np.array([3.0, -2.0])), seed=0).candidates
    assert left[:, -1, 1].mean() > 0.3 and right[:, -1, 1].mean() < -0.3


def test_safety_value_prefers_clear_smooth_paths() -> None:
    t = np.linspace(0.25, 3.0, 12)
    straight = np.stack([t, 0 * t, 0 * t], -1)
    b = np.stack([straight, straight])  # (2, H, 3)
    esdf = np.full((2, 12), 2.0)
    esdf[1, 6:] = 0.1  # second trajectory runs into a wall
    v = safety_value(b, esdf, np.zeros((0, 4)), np.zeros(2))
    assert v[0] > v[1]
    ped = np.array([[1.5, 0.0, 0.0, 0.0]])  # pedestrian standing on the path
    v2 = safety_value(b[:1], esdf[:1], ped, np.zeros(2))
    assert v2[0] < v[0]
