"""Stall recovery: a robot that stopped follows its own map's route; a moving one is left alone."""

from __future__ import annotations

import numpy as np

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.recovery import RecoveryConfig, RouteTurn, SlotRecovery, StallRecovery


def walled_map(person: bool = False) -> EgoMap:
    """Goal 4 m ahead behind a wall at x = 1 with a door at y in [1.5, 2.5]; optionally a
    person-high obstacle (fading layer) in the door."""
    egomap = EgoMap(EgoMapConfig(stretch=False))
    egomap.reset(np.array([0.0, 0.0]), np.array([4.0, 0.0]))
    cells = egomap.cell_centres(np.ones_like(egomap.occupancy))
    on_wall = np.abs(cells[:, 0] - 1.0) < 0.1
    door = (cells[:, 1] > 1.5) & (cells[:, 1] < 2.5)
    egomap._add(cells[on_wall & ~door], 3.0, egomap._kept)
    if person:
        egomap._add(cells[on_wall & door], 3.0, egomap._fading)
    return egomap


def test_a_stalled_robot_follows_the_route_and_a_moving_one_does_not() -> None:
    egomap = walled_map()
    pose = np.array([0.0, 0.0, np.pi])  # facing away from the goal
    egomap.waypoint(pose)  # searches the route (round the wall through the door)
    moving, stalled = StallRecovery(), StallRecovery()
    out_moving = out_stalled = None
    for k in range(40):  # 4 s at 0.1 s
        t = 0.1 * k
        out_moving = moving.step(t, pose + np.array([0.5 * t, 0.0, 0.0]), egomap)
        out_stalled = stalled.step(t, pose, egomap)
    assert out_moving is None and moving.triggered == 0
    assert out_stalled is not None and stalled.triggered == 1
    assert out_stalled.shape == (RecoveryConfig().horizon, 3)
    # robot frame facing -x: the route's first stretch (towards the door, +y, then +x) lies
    # behind-right of the robot, and it goes 0.5 m/s · 0.25 s per point
    assert out_stalled[-1, 0] < 0.0 and out_stalled[-1, 1] < 0.0
    steps = np.hypot(*np.diff(out_stalled[:, :2], axis=0).T)
    assert np.allclose(steps[:4], 0.125, atol=0.02)
    # triggered at 3 s, it holds for hold_s (to 5 s), then watches afresh for window_s: a robot
    # still standing there is rescued again at 6 s
    held = [stalled.step(4.0 + 0.1 * k, pose, egomap) is not None for k in range(1, 25)]
    assert all(held[:9]) and not any(held[10:19]) and all(held[19:])
    assert stalled.triggered == 2


def test_no_recovery_beside_a_person_unless_pressed_or_without_a_route() -> None:
    egomap = walled_map(person=True)
    egomap._add(egomap.cell_centres(egomap.fading), -3.0, egomap._fading)  # route first…
    pose = np.array([0.0, 1.5, 0.0])  # …1 m before the door
    egomap.waypoint(pose)
    cells = egomap.cell_centres(np.ones_like(egomap.occupancy))
    door = (np.abs(cells[:, 0] - 1.0) < 0.1) & (cells[:, 1] > 1.5) & (cells[:, 1] < 2.5)
    egomap._add(cells[door], 3.0, egomap._fading)  # a person steps into the door: wait
    rec = StallRecovery()
    outs = [rec.step(0.1 * k, pose, egomap) for k in range(40)]
    assert all(o is None for o in outs) and rec.refused > 0
    # pressed against the wall (0.25 m from it) with a person 1 m away: stuck, not waiting —
    # it steps off the wall (away from it, -x) before following the route
    egomap = walled_map()
    cells = egomap.cell_centres(np.ones_like(egomap.occupancy))
    egomap._add(cells[np.hypot(cells[:, 0], cells[:, 1] + 0.5) < 0.2], 3.0, egomap._fading)
    pressed = np.array([0.7, 0.5, 0.0])
    egomap.waypoint(pressed)
    rec = StallRecovery()
    outs = [rec.step(0.1 * k, pressed, egomap) for k in range(40)]
    out = outs[-1]
    assert out is not None and rec.triggered == 1
    assert out[0, 0] < 0.0 and out[2, 0] < out[0, 0]  # robot frame facing +x: backwards first
    blind = StallRecovery()
    fresh = walled_map()  # no route searched yet
    assert all(blind.step(0.1 * k, pose, fresh) is None for k in range(40))
    assert blind.refused > 0


def test_the_turn_shim_turns_in_place_until_the_waypoint_lies_ahead() -> None:
    shim = RouteTurn()
    cfg = shim.cfg
    pose = np.array([1.0, 2.0, 0.0])
    assert shim.step(pose, np.array([3.0, 2.5])) is None  # ahead: the planner's τ* stands
    assert shim.step(pose, np.array([1.5, 4.0])) is None  # 76° off: not yet behind
    out = shim.step(pose, np.array([0.0, 2.5]))  # 153° to the left
    assert out is not None and shim.turns == 1
    assert out.shape == (cfg.horizon, 3)
    assert np.allclose(out[:, :2], 0.0)  # it stays where it is…
    assert np.allclose(out[:, 2], np.arctan2(0.5, -1.0), atol=1e-5)  # …facing the waypoint
    # hysteresis: having turned to 60° off it keeps turning; within off_rad it hands back
    turned = np.array([1.0, 2.0, np.arctan2(0.5, -1.0) - np.radians(60.0)])
    assert shim.step(turned, np.array([0.0, 2.5])) is not None and shim.turns == 1
    done = np.array([1.0, 2.0, np.arctan2(0.5, -1.0) - 0.5 * cfg.off_rad])
    assert shim.step(done, np.array([0.0, 2.5])) is None
    shim.step(pose, np.array([0.0, 2.5]))
    shim.reset()  # a new episode forgets the turn in progress
    assert shim.step(turned, np.array([0.0, 2.5])) is None and shim.turns == 2


def test_the_robot_executes_the_shims_turn_in_place() -> None:
    """The real world's tracker and robot: a waypoint behind the robot is faced within the time
    a turn at w_max takes (plus spin-up), with the robot where it was."""
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.world import World

    spec = make_episodes("pointnav", "train", 1, seed_offset=3)[0]
    world = World(spec)
    start = world.pose
    behind = start[:2] - 2.0 * np.array([np.cos(start[2]), np.sin(start[2])])
    shim = RouteTurn()
    w_max = world.robot.settings.w_max
    steps = 0
    while steps < 200:
        out = shim.step(world.pose, behind)
        if out is None:
            break
        world.step(out)
        steps += 1
    assert shim.turns == 1 and steps > 0
    assert steps * world.settings.sim.dt <= np.pi / w_max + 1.0
    assert np.hypot(*(world.pose[:2] - start[:2])) < 0.02
    err = np.arctan2(*(behind - world.pose[:2])[::-1]) - world.pose[2]
    assert abs((err + np.pi) % (2 * np.pi) - np.pi) < shim.cfg.off_rad


def test_a_stalled_robot_pressed_against_a_seen_wall_steps_off_it_with_slot_goals() -> None:
    """`SlotRecovery` (no route): pressed against the wall at x = 1 with τ* straight into it,
    the stalled robot steps back off it; along the wall, it keeps τ*'s direction and leaves the
    wall; a moving or an unpressed robot is left alone, and the step ends once clear."""
    egomap = walled_map()
    into = np.zeros((12, 3), np.float32)
    into[:, 0] = np.linspace(0.1, 1.2, 12)  # τ*: straight ahead (+x, into the wall)
    pressed = np.array([0.72, 0.0, 0.0])
    rec, moving = SlotRecovery(), SlotRecovery()
    outs = [rec.step(0.1 * k, pressed, egomap, into) for k in range(40)]
    moved = [
        moving.step(0.1 * k, pressed + np.array([0.0, 0.05 * k, 0.0]), egomap, into)
        for k in range(40)
    ]
    assert all(o is None for o in moved) and moving.triggered == 0
    assert all(o is None for o in outs[:30]) and outs[-1] is not None and rec.triggered == 1
    out = outs[-1]
    assert out.shape == (RecoveryConfig().horizon, 3)
    # 0.375 m off the wall, backwards (away from the nearest wall cell's centre, which lies a
    # little aside)
    assert out[2, 0] < -0.25 and np.isclose(np.hypot(*out[2, :2]), 0.375)
    assert np.allclose(out[3:], out[2])  # then it stands there
    # along the wall (τ* to +y, robot facing +y): τ*'s direction, turned away from the wall
    along = np.zeros((12, 3), np.float32)
    along[:, 0] = np.linspace(0.1, 1.2, 12)
    side = SlotRecovery()
    pose = np.array([0.72, 0.0, np.pi / 2])
    out = [side.step(0.1 * k, pose, egomap, along) for k in range(31)][-1]
    assert out is not None
    world = np.array([-out[2, 1], out[2, 0]])  # robot frame facing +y -> world
    assert world[1] > 0.2 and world[0] < -0.1
    # once clear of the wall (0.6 m from it) the step ends
    assert rec.step(4.1, np.array([0.4, 0.0, 0.0]), egomap, into) is None
    # stalled but not pressed (1 m from the wall): the planner keeps its τ*
    free = SlotRecovery()
    far = np.array([0.0, 0.0, 0.0])
    assert all(free.step(0.1 * k, far, egomap, into) is None for k in range(40))
    assert free.triggered > 0 and free.refused == free.triggered


def test_the_real_robot_pinned_by_its_plan_is_stepped_off_by_the_slot_recovery() -> None:
    """The real world, robot and depth: a robot told to drive straight ahead for 12 s ends
    pressed against what lies ahead (the world's clearance is its radius) and stays there. With
    `SlotRecovery` on its own `slot_map` from then on, it steps off and drives on."""
    from sparkd.models.recovery import slot_map
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.world import World

    spec = make_episodes("vln", "train", 1, seed_offset=0)[0]
    ahead = np.zeros((12, 3), np.float32)
    ahead[:, 0] = np.linspace(0.1, 1.2, 12)  # τ*: 1.2 m straight ahead, every plan
    ends = {}
    for on in (False, True):
        world = World(spec)
        egomap = slot_map(float(world.settings.sim.fov_deg), world.pose)
        rec = SlotRecovery()
        t, traj, pinned = 0.0, ahead, None
        for tick in range(600):  # 30 s
            if tick % 2 == 0:  # plans every 0.1 s, as the planner
                o = world.observe()
                egomap.update(o.depth, world.pose, t)
                traj = ahead.copy()
                if tick == 240:  # 12 s
                    pinned = world.pose
                if on and tick >= 240:
                    off = rec.step(t, world.pose, egomap, traj)
                    traj = traj if off is None else off
            world.step(traj)
            t += world.dt
        assert not world.done
        assert pinned is not None
        radius = world.robot.settings.radius
        assert float(world.esdf(pinned[None, :2])[0]) < radius + 0.01  # pressed at 12 s
        ends[on] = (float(np.hypot(*(world.pose[:2] - pinned[:2]))), rec.triggered)
    assert ends[False][0] < 0.01  # without: it stays where it was pinned
    assert ends[True][0] > 1.0 and ends[True][1] >= 1  # with: stepped off, and on its way
