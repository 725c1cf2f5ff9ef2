"""WalkerWatch: person-high blobs of the robot's own depth tracked, and τ* kept clear of them."""

from __future__ import annotations

import numpy as np
from depth_frames import F, frame

from sparkd.models.egomap import EgoMap
from sparkd.models.walkers import WalkerWatch, WatchConfig, memory_config, slot_goal


def person(depth: float, lateral: float = 0.0, width: float = 0.5) -> tuple[int, int, float, float]:
    """Columns of a 1.7 m tall person `depth` m ahead, `lateral` m to the left (as `frame` takes)."""
    centre = 32 - lateral * F / depth
    half = 0.5 * width * F / depth
    return (round(centre - half), round(centre + half) - 1, depth, 1.7)


def watched(frames: list[np.ndarray], pose: np.ndarray, dt: float = 0.1) -> WalkerWatch:
    egomap, watch = EgoMap(), WalkerWatch()
    egomap.reset(pose[:2], pose[:2] + np.array([8.0, 0.0]))
    for k, d in enumerate(frames):
        egomap.update(d, pose, k * dt)
        watch.update(egomap, pose[:2], k * dt)
    return watch


def test_a_walker_coming_at_the_robot_is_tracked_with_its_velocity() -> None:
    pose = np.array([1.0, 2.0, np.pi / 2])  # facing +y
    watch = watched([frame([person(4.0 - 0.05 * k)]) for k in range(10)], pose)  # 0.5 m/s
    (mover,) = watch.movers()
    assert np.allclose(mover.velocity, [0.0, -0.5], atol=0.1)  # towards the robot, world frame
    assert abs(mover.xy[0] - 1.0) < 0.15 and abs(mover.xy[1] - (2.0 + 3.55 + 0.3)) < 0.2


def test_a_standing_person_and_a_wall_are_not_movers() -> None:
    pose = np.array([0.0, 0.0, 0.0])
    still = watched([frame([person(2.0, 1.0), (0, 10, 3.0, 2.5)]) for _ in range(10)], pose)
    assert len(still.tracks) == 1  # the person; the wall is not person-high
    assert still.movers() == []


def test_a_walker_out_of_view_is_predicted_then_forgotten() -> None:
    pose = np.array([0.0, 0.0, 0.0])
    frames = [frame([person(3.0 - 0.05 * k)]) for k in range(8)] + [frame([])] * 2
    watch = watched(frames, pose)
    (mover,) = watch.movers()
    at = mover.predict(1.0)  # 0.3 s after it was last seen, still coming on
    assert at[0] < mover.xy[0] - 0.1
    egomap = EgoMap()
    egomap.reset(pose[:2], np.array([8.0, 0.0]))
    egomap.update(frame([]), pose, 0.0)
    watch.update(egomap, pose[:2], 0.7 + watch.cfg.keep_s + 0.05)
    assert watch.tracks == []


def straight_and_aside() -> np.ndarray:
    """Robot-frame candidates (3, 12, 3) at 0.25 s per point: ahead, left, and far right."""
    t = (np.arange(12) + 1) * 0.25
    ahead = np.stack([0.5 * t, 0 * t, 0 * t], 1)
    left = np.stack([0.1 * t, 0.5 * t, 0 * t + 1.3], 1)
    right = np.stack([0.1 * t, -0.8 * t, 0 * t - 1.3], 1)
    return np.stack([ahead, left, right]).astype(np.float32)


def test_tau_star_into_a_walker_is_replaced_by_a_clear_option() -> None:
    pose = np.array([0.0, 0.0, 0.0])
    watch = watched([frame([person(3.0 - 0.05 * k)]) for k in range(10)], pose)  # 0.5 m/s at it
    cands = straight_and_aside()
    clear = watch.clearance(cands, pose, 0.9)
    assert clear[0] < watch.cfg.danger_m  # straight on meets the walker
    assert clear[2] > clear[1] > clear[0]
    goal = np.array([5.0, 0.0])
    got = watch.choose(cands[0], cands, np.zeros(3), pose, 0.9, goal)
    assert got is not None and watch.dangers == 1 and watch.replaced == 1
    assert float(watch.clearance(got[None], pose, 0.9)[0]) >= watch.cfg.danger_m
    # with no walker moving, τ* stays
    still = watched([frame([person(2.0)]) for _ in range(10)], pose)
    assert still.choose(cands[0], cands, np.zeros(3), pose, 0.9, goal) is None
    assert still.dangers == 0


def test_a_vetoed_candidate_is_not_an_option() -> None:
    pose = np.array([0.0, 0.0, 0.0])
    watch = watched([frame([person(3.0 - 0.05 * k)]) for k in range(10)], pose)
    cands = straight_and_aside()
    watch.cfg = WatchConfig(escape_headings=())  # standing is the only escape
    goal = np.array([5.0, 0.0])
    # the critic vetoes the far-right candidate: the left one it is
    got = watch.choose(cands[0], cands, np.array([0.0, 0.0, -2.0]), pose, 0.9, goal)
    assert got is not None and np.allclose(got, cands[1])
    # every candidate runs into the walker alike: the one escape left, standing, is chosen
    same = cands[:1].repeat(3, axis=0)
    got = watch.choose(same[0], same, np.zeros(3), pose, 0.9, goal)
    assert got is not None and np.allclose(got, 0.0)


def test_the_walker_memory_only_re_picks_among_the_flows_unvetoed_candidates() -> None:
    """`memory_config` (`planner.walker_memory`): no escapes, not even standing. A walker seen
    coming at the robot and then out of view is still avoided within `keep_s`; when no unvetoed
    candidate keeps clear, the clearest one replaces τ* only if it gains `gain_m`."""
    pose = np.array([0.0, 0.0, 0.0])
    frames = [frame([person(3.0 - 0.05 * k)]) for k in range(10)] + [frame([])] * 5
    watch = watched(frames, pose)
    watch.cfg = memory_config(keep_s=2.0)
    assert len(watch.escapes(pose)[0]) == 0
    cands = straight_and_aside()
    goal = np.array([5.0, 0.0])
    t = 1.4  # the walker was last seen 0.5 s ago, out of view since
    assert float(watch.clearance(cands[:1], pose, t)[0]) < watch.cfg.danger_m
    got = watch.choose(cands[0], cands, np.array([0.0, 0.0, -2.0]), pose, t, goal)
    assert got is not None and np.allclose(got, cands[1])  # the left one; far right is vetoed
    # every candidate runs into the walker alike: nothing gains, τ* stays (no standing)
    same = cands[:1].repeat(3, axis=0)
    assert watch.choose(same[0], same, np.zeros(3), pose, t, goal) is None
    # all vetoed: nothing to re-pick
    assert watch.choose(cands[0], cands, np.full(3, -2.0), pose, t, goal) is None
    # no critic (`select="random"`, the `s1_random` ablation): every candidate is an option
    got = watch.choose(cands[0], cands, None, pose, t, goal)
    assert got is not None and np.allclose(got, cands[1])
    # still remembered 1.5 s after it was last seen (the memory is 2 s), forgotten after that
    egomap = EgoMap()
    egomap.reset(pose[:2], np.array([8.0, 0.0]))
    egomap.update(frame([]), pose, 2.4)
    watch.update(egomap, pose[:2], 2.4)
    assert len(watch.movers()) == 1
    assert watch.choose(cands[0], cands, np.zeros(3), pose, 2.4, goal) is not None
    egomap.update(frame([]), pose, 3.5)
    watch.update(egomap, pose[:2], 3.5)
    assert (
        watch.tracks == [] and watch.choose(cands[0], cands, np.zeros(3), pose, 3.5, goal) is None
    )


def test_a_slot_plan_is_re_picked_along_its_own_way() -> None:
    """Slot goals have no point to go to: `slot_goal` is τ*'s end (straight ahead when τ* barely
    moves), so of the clear candidates the one nearest τ*'s way replaces it: the left one for a
    τ* bearing left into the walker, the right one for a τ* bearing right."""
    pose = np.array([0.0, 0.0, 0.0])
    watch = watched([frame([person(3.0 - 0.05 * k)]) for k in range(10)], pose)  # 0.5 m/s at it
    watch.cfg = memory_config()
    cands = straight_and_aside()
    t = (np.arange(12) + 1) * 0.25
    for side, want in ((0.1, 1), (-0.1, 2)):
        tau = np.stack([0.5 * t, side * t, 0 * t], 1).astype(np.float32)
        assert float(watch.clearance(tau[None], pose, 0.9)[0]) < watch.cfg.danger_m
        assert np.allclose(slot_goal(tau), tau[-1, :2])
        got = watch.choose(tau, cands, np.zeros(3), pose, 0.9, slot_goal(tau))
        assert got is not None and np.allclose(got, cands[want])
    assert np.allclose(slot_goal(np.zeros((12, 3))), [1.0, 0.0])  # standing: ahead


def test_escapes_keep_off_seen_walls_and_model_the_turn() -> None:
    pose = np.array([0.0, 0.0, 0.0])
    egomap = EgoMap()
    egomap.reset(pose[:2], np.array([8.0, 0.0]))
    egomap.update(frame([(0, 63, 1.0, 2.5)]), pose, 0.0)  # a wall 1 m ahead, across the view
    watch = WalkerWatch()
    open_, _ = watch.escapes(pose)
    walled, driven = watch.escapes(pose, egomap)
    assert len(walled) < len(open_)
    pts = walled[..., :2].reshape(-1, 2)
    facing = np.abs(pts[:, 1]) <= 1.0  # the wall seen spans y in [-1, 1] at x = 1
    assert (pts[facing, 0] < 1.0 - watch.cfg.wall_m + 0.1).all()  # none drives into it
    assert len(walled) > 1  # but some pass beside its ends or turn away
    # a turn costs time: the one straight behind has not moved in its first second
    back = int(np.argmin(np.abs(np.abs(walled[:, -1, 2]) - np.pi)))
    assert np.allclose(driven[back, :3], 0.0)
