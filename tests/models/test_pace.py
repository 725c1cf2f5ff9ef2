"""PointNav pace: τ* executed faster along the same path (`retime`, `PlannerConfig.point_pace`,
and `slot_pace` for slot goals)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from tiny_planner import TINY, TINY_CRITIC, obs

from sparkd.models.critic import SafetyCritic, SafetyCriticNet
from sparkd.models.planner import (
    FlowPlanner,
    FlowPlannerNet,
    PointGoal,
    SlotGoal,
    retime,
)


def curve(h: int = 12) -> np.ndarray:
    t = np.arange(1, h + 1, dtype=np.float64)
    return np.stack([0.2 * t, 0.05 * t**2, 0.3 * np.sin(t)], axis=1).astype(np.float32)


def test_pace_one_is_the_trajectory_itself() -> None:
    tau = curve()
    assert np.array_equal(retime(tau, 1.0), tau)


def test_pace_two_reaches_each_point_in_half_the_time_and_then_stays() -> None:
    tau = curve()
    fast = retime(tau, 2.0)
    np.testing.assert_allclose(fast[:6], tau[1::2], atol=1e-6)  # waypoint j = τ at 2j
    np.testing.assert_allclose(fast[6:], np.repeat(tau[-1:], 6, axis=0), atol=1e-6)
    half = retime(tau, 1.5)[0]  # τ at 1.5: halfway between waypoints 1 and 2
    np.testing.assert_allclose(half, (tau[0] + tau[1]) / 2, atol=1e-6)


def test_slower_pace_starts_from_the_robot() -> None:
    tau = curve()
    slow = retime(tau, 0.5)
    np.testing.assert_allclose(slow[0], tau[0] / 2, atol=1e-6)  # between the pose (0) and τ_1
    with pytest.raises(ValueError, match="pace"):
        retime(tau, 0.0)


def test_yaw_is_interpolated_the_short_way_round() -> None:
    tau = np.array([[0.1, 0.0, 3.0], [0.2, 0.0, -3.0]], np.float32)  # +3 → −3 rad: 0.28 rad apart
    mid = retime(tau, 1.5)[0]
    assert abs(mid[2]) > 3.0  # near ±π, not through 0


def test_the_planner_retimes_point_goals_only() -> None:
    torch.manual_seed(0)
    net = FlowPlannerNet(dataclasses.replace(TINY, point_pace=1.5))
    planner = FlowPlanner(net, SafetyCritic(SafetyCriticNet(TINY_CRITIC)))
    rgb, depth = obs()
    point = planner.plan(rgb, depth, PointGoal(np.array([3.0, 1.0])), n_candidates=4, seed=1)
    chosen = point.candidates[point.index]
    np.testing.assert_allclose(point.traj, retime(chosen, 1.5), atol=1e-6)
    assert not np.allclose(point.traj, chosen)
    slots = SlotGoal(np.zeros((TINY.n_slots, TINY.d), np.float32))
    lang = planner.plan(rgb, depth, slots, n_candidates=4, seed=1)
    assert np.array_equal(lang.traj, lang.candidates[lang.index])


def test_a_planner_config_with_a_bad_pace_is_refused() -> None:
    net = FlowPlannerNet(dataclasses.replace(TINY, point_pace=0.0))
    with pytest.raises(ValueError, match="point_pace"):
        FlowPlanner(net)


def test_slot_pace_retimes_slot_goals_only() -> None:
    torch.manual_seed(0)
    net = FlowPlannerNet(dataclasses.replace(TINY, slot_pace=1.3))
    planner = FlowPlanner(net, SafetyCritic(SafetyCriticNet(TINY_CRITIC)))
    rgb, depth = obs()
    slots = SlotGoal(np.zeros((TINY.n_slots, TINY.d), np.float32))
    lang = planner.plan(rgb, depth, slots, n_candidates=4, seed=1)
    np.testing.assert_allclose(lang.traj, retime(lang.candidates[lang.index], 1.3), atol=1e-6)
    point = planner.plan(rgb, depth, PointGoal(np.array([3.0, 1.0])), n_candidates=4, seed=1)
    assert np.array_equal(point.traj, point.candidates[point.index])  # point_pace is 1 here
    none = planner.plan(rgb, depth, None, n_candidates=4, seed=1)
    assert np.array_equal(none.traj, none.candidates[none.index])
    with pytest.raises(ValueError, match="slot_pace"):
        FlowPlanner(FlowPlannerNet(dataclasses.replace(TINY, slot_pace=-1.0)))


def test_retime_of_a_batch_is_each_trajectory_retimed() -> None:
    batch = np.stack([curve(), -curve(), 0.5 * curve()])
    out = retime(batch, 1.3)
    assert out.shape == batch.shape
    for k in range(len(batch)):
        np.testing.assert_array_equal(out[k], retime(batch[k], 1.3))


def test_score_paced_makes_the_critic_judge_the_retimed_candidates() -> None:
    torch.manual_seed(0)
    net = FlowPlannerNet(dataclasses.replace(TINY, point_pace=1.5))
    planner = FlowPlanner(net, SafetyCritic(SafetyCriticNet(TINY_CRITIC)))
    rgb, depth = obs()
    goal = PointGoal(np.array([3.0, 1.0]))
    assert planner.critic is not None
    flow_timed = planner.plan(rgb, depth, goal, n_candidates=6, seed=2)
    np.testing.assert_allclose(
        flow_timed.scores, planner.critic.score(rgb, depth, flow_timed.candidates), atol=1e-5
    )
    planner.score_paced = True
    paced = planner.plan(rgb, depth, goal, n_candidates=6, seed=2)
    np.testing.assert_array_equal(paced.candidates, flow_timed.candidates)  # the same flow draws
    as_executed = planner.critic.score(rgb, depth, retime(paced.candidates, 1.5))
    np.testing.assert_allclose(paced.scores, as_executed, atol=1e-5)
    assert not np.allclose(paced.scores, flow_timed.scores)
    np.testing.assert_allclose(paced.traj, retime(paced.candidates[paced.index], 1.5), atol=1e-6)
    slots = SlotGoal(np.zeros((TINY.n_slots, TINY.d), np.float32))
    lang = planner.plan(rgb, depth, slots, n_candidates=6, seed=2)  # slot pace 1: nothing retimed
    np.testing.assert_allclose(
        lang.scores, planner.critic.score(rgb, depth, lang.candidates), atol=1e-5
    )
