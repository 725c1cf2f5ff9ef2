"""The unicycle tracker: limits, pure pursuit of anchored plans, walls and pedestrians block it."""

from __future__ import annotations

import math

import numpy as np

from sparkd.sim.grid import signed_esdf
from sparkd.sim.robot import EsdfLookup, Robot, RobotSettings

DT = 0.05
NO_PEDS = np.zeros((0, 2))


def _room(wall_x: float | None = None) -> EsdfLookup:
    """An 8 m × 8 m room with 0.2 m walls, origin (-4, -4); optionally a wall at x >= wall_x."""
    res = 0.05
    n = 160
    occ = np.zeros((n, n), dtype=bool)
    occ[:4, :], occ[-4:, :], occ[:, :4], occ[:, -4:] = True, True, True, True
    if wall_x is not None:
        xs = -4.0 + (np.arange(n) + 0.5) * res
        occ[:, xs >= wall_x] = True
    return EsdfLookup(signed_esdf(occ, res), np.array([-4.0, -4.0]), res)


def _line(length: float, h: int = 12, y: float = 0.0) -> np.ndarray:
    x = np.linspace(length / h, length, h)
    return np.stack([x, np.full(h, y), np.zeros(h)], axis=1)  # (H,3)


def test_tracks_straight_plan_within_limits() -> None:
    st = RobotSettings()
    robot = Robot(np.array([-3.0, 0.0, 0.0]), st, _room())
    robot.set_plan(_line(3.0))  # 0.25 m per 0.25 s: 1 m/s
    v_prev, w_prev = 0.0, 0.0
    for _ in range(100):
        robot.step(DT, NO_PEDS, 0.3)
        assert abs(robot.v) <= st.v_max + 1e-9 and abs(robot.w) <= st.w_max + 1e-9
        assert abs(robot.v - v_prev) <= st.a_max * DT + 1e-9
        assert abs(robot.w - w_prev) <= st.alpha_max * DT + 1e-9
        v_prev, w_prev = robot.v, robot.w
    assert abs(robot.pose[0] - 0.0) < 0.1 and abs(robot.pose[1]) < 0.02
    assert abs(robot.v) < 0.05  # stopped at the end of the plan


def test_stale_plan_stays_anchored_in_world() -> None:
    robot = Robot(np.array([-3.0, 0.0, 0.0]), RobotSettings(), _room())
    robot.set_plan(_line(3.0))
    # The robot has been displaced since planning: it converges back to the plan's world line.
    robot.pose[:] = [-2.8, 0.4, 0.0]
    for _ in range(100):
        robot.step(DT, NO_PEDS, 0.3)
    assert abs(robot.pose[1]) < 0.05 and abs(robot.pose[0]) < 0.15


def test_turns_toward_plan_behind_it() -> None:
    robot = Robot(np.array([0.0, 0.0, 0.0]), RobotSettings(), _room())
    robot.set_plan(-_line(2.0))  # straight behind
    for _ in range(120):
        robot.step(DT, NO_PEDS, 0.3)
    assert robot.pose[0] < -1.7 and abs(robot.pose[1]) < 0.3


def test_wall_stops_robot_outside_occupied_space() -> None:
    esdf = _room(wall_x=1.0)
    robot = Robot(np.array([0.0, 0.0, 0.0]), RobotSettings(), esdf)
    robot.set_plan(_line(3.0))
    hit = False
    for _ in range(100):
        res = robot.step(DT, NO_PEDS, 0.3)
        hit |= res.wall_contact
        assert float(esdf(robot.pose[:2])) >= 0.25
    # the first blocked cell centre is at x = 1.025; the ESDF is measured between centres
    assert hit and 0.6 < robot.pose[0] <= 1.025 - 0.25 + 1e-6


def test_slides_along_wall_when_hitting_it_obliquely() -> None:
    esdf = _room(wall_x=1.0)
    robot = Robot(np.array([0.2, 0.0, math.radians(45)]), RobotSettings(), esdf)
    for _ in range(40):
        robot.drive(1.0, 0.0, DT, NO_PEDS, 0.3)
    assert robot.pose[0] <= 0.776 and robot.pose[1] > 1.0  # kept moving in y


def test_pedestrian_blocks_robot_body() -> None:
    ped = np.array([[1.0, 0.0]])
    robot = Robot(np.array([-1.0, 0.0, 0.0]), RobotSettings(), _room())
    robot.set_plan(_line(3.0))
    contact = False
    for _ in range(80):
        res = robot.step(DT, ped, 0.3)
        contact |= res.ped_contact
        assert np.linalg.norm(robot.pose[:2] - ped[0]) >= 0.55 - 0.05 - 1e-9  # compliance
    assert contact


def test_stop_plan_brakes() -> None:
    robot = Robot(np.array([0.0, 0.0, 0.0]), RobotSettings(), _room())
    robot.set_plan(_line(3.0))
    for _ in range(30):
        robot.step(DT, NO_PEDS, 0.3)
    assert robot.v > 0.5
    robot.set_plan(None)
    x0 = robot.pose[0]
    for _ in range(30):
        robot.step(DT, NO_PEDS, 0.3)
    assert robot.v == 0.0 and robot.pose[0] - x0 < 0.5
