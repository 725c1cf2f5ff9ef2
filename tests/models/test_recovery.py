"""Stall recovery: a robot that stopped follows its own map's route; a moving one is left alone."""

from __future__ import annotations

import numpy as np

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.recovery import RecoveryConfig, StallRecovery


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
