"""Stall recovery for the point-goal planner: follow the own-map route when the robot stops
(`StallRecovery`; `SlotRecovery` is its step off an obstacle for slot goals, which have no route).

The learned planner keeps its distance from obstacles, so in front of a passage narrower than it
likes (a gap between a table and a wall, a door beside a cabinet) or with the route behind it
and furniture in front, it stalls: every candidate is a short hesitant arc, and the episode times
out with the robot standing still. The classic navigation stack's answer is a recovery
behaviour; here it is the route the robot's own map (`EgoMap`) already has: when the robot has
moved less than `min_progress_m` in the last `window_s`, τ* is replaced for `hold_s` by a
trajectory along that route at `speed` (the robot's tracker turns in place first when the route
lies behind); a robot pressed against a seen obstacle (a body in contact cannot slide along
it) first steps off it. It is not used without a route, nor while a person-high obstacle of the
map lies within `person_clear_m` of a robot that is not pressed against anything (it may be
waiting for someone to pass). No privileged input: the poses and the map are the robot's own.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from sparkd.models.egomap import EgoMap, EgoMapConfig


@dataclass(frozen=True)
class RecoveryConfig:
    window_s: float = 3.0  # stall: moved less than min_progress_m over this long
    min_progress_m: float = 0.3
    hold_s: float = 2.0  # once triggered, the route is followed this long
    speed: float = 0.5  # m/s along the route
    # no recovery with a person-high map cell this near the robot (it may be waiting for someone
    # to pass) unless the robot is pressed against an obstacle (then it is stuck, not waiting)
    person_clear_m: float = 2.0
    escape_m: float = 0.45  # a seen obstacle this near: first step away from it…
    escape_len_m: float = 0.375  # …this far, then along the route
    waypoint_dt: float = 0.25  # s between trajectory points (the planner's)
    horizon: int = 12  # points per trajectory (the planner's)


class _StallWatch:
    """What both recoveries share: the stall test over the robot's own poses and the seen
    obstacle it is pressed against."""

    def __init__(self, cfg: RecoveryConfig | None = None) -> None:
        self.cfg = cfg or RecoveryConfig()
        self._poses: deque[tuple[float, float, float]] = deque()
        self._until = -np.inf
        self.triggered = 0  # stalls detected (all episodes), rescued or not
        self.refused = 0  # of them, not rescued or cut short: no route, or a person near

    def reset(self) -> None:
        self._poses.clear()
        self._until = -np.inf

    def _stalled(self, t: float) -> bool:
        c = self.cfg
        while len(self._poses) > 1 and self._poses[1][0] <= t - c.window_s + 1e-9:
            self._poses.popleft()
        t0, x0, y0 = self._poses[0]
        if t - t0 < c.window_s - 1e-9:
            return False  # not watched long enough
        _, x1, y1 = self._poses[-1]
        return bool(np.hypot(x1 - x0, y1 - y0) < c.min_progress_m)

    def _watch(self, t: float, pose: np.ndarray) -> bool | None:
        """Record the pose; None while no recovery runs, True when one starts now (a stall was
        detected), False while one started earlier holds (up to `hold_s`)."""
        self._poses.append((float(t), float(pose[0]), float(pose[1])))
        if t < self._until - 1e-9:
            return False
        if not self._stalled(t):
            return None
        self._until = t + self.cfg.hold_s
        self._poses.clear()  # watch afresh once the recovery ends
        self._poses.append((float(t), float(pose[0]), float(pose[1])))
        self.triggered += 1
        return True

    def _away(self, pose: np.ndarray, egomap: EgoMap) -> np.ndarray | None:
        """Unit vector from the nearest seen obstacle within `escape_m` to the robot, or None."""
        occ = egomap.cell_centres(egomap.occupancy)
        if not len(occ):
            return None
        v = np.asarray(pose[:2], np.float64)[None] - occ
        d = np.hypot(*v.T)
        i = int(np.argmin(d))
        if d[i] > self.cfg.escape_m or d[i] < 1e-6:
            return None
        return np.asarray(v[i] / d[i])


class StallRecovery(_StallWatch):
    """Per episode: `reset`, then `step(time, pose, egomap)` each plan → (H, 3) override or None."""

    def step(self, t: float, pose: np.ndarray, egomap: EgoMap) -> np.ndarray | None:
        """The trajectory to execute instead of τ* (robot frame, (H, 3)), or None."""
        c = self.cfg
        if self._watch(t, pose) is None:
            return None
        step = c.speed * c.waypoint_dt
        path = egomap.route_ahead(pose, step, c.horizon)
        away = self._away(pose, egomap)
        if path is None or (away is None and self._person_near(pose, egomap)):
            self._until = -np.inf
            self.refused += 1
            return None
        if away is not None:
            # pressed against something (a body in contact cannot slide along it): step off
            # it first, turned towards the route but never into the obstacle, then the route
            xy = np.asarray(pose[:2], np.float64)
            want = path[min(2, len(path) - 1)] - xy
            d = _step_off(want, away)
            k = max(1, round(c.escape_len_m / step))
            esc = xy[None] + d[None] * step * np.arange(1, k + 1)[:, None]
            rest = egomap.route_ahead(np.append(esc[-1], 0.0), step, c.horizon - k)
            path = np.vstack([esc, rest if rest is not None else esc[-1:]])[: c.horizon]
        return _to_robot_frame(pose, path)

    def _person_near(self, pose: np.ndarray, egomap: EgoMap) -> bool:
        people = egomap.cell_centres(egomap.fading)
        if not len(people):
            return False
        d = np.hypot(*(people - np.asarray(pose[:2], np.float64)[None]).T)
        return bool(d.min() < self.cfg.person_clear_m)


def slot_map(fov_deg: float, pose: np.ndarray) -> EgoMap:
    """`SlotRecovery`'s own map for one episode: the robot's depth only, no goal, 16 m round the
    start (as the seek front-end's explorer)."""
    egomap = EgoMap(EgoMapConfig(fov_deg=fov_deg, margin_m=16.0))
    xy = np.asarray(pose[:2], np.float64)
    egomap.reset(xy, xy)
    return egomap


class SlotRecovery(_StallWatch):
    """The recovery for slot (VLN) goals, which have no route: step off what the robot is
    pressed against.

    In the seek front-end's timeouts the robot also stands pinned at furniture: the answer says
    "head left" towards a frontier behind a chair the robot touches, every τ* starts into the
    chair, and the body (a unicycle that cannot slide along it) stays where it is for the rest of
    the episode (docs/models-journal.md, 2026-12-24 08:43 UTC). Here, when the robot has moved less than
    `min_progress_m` in `window_s` and a seen obstacle of its own map lies within `escape_m`, τ*
    is replaced by a straight step of `escape_len_m` off it: along τ*'s own direction where that
    does not lead into the obstacle, turned away from it where it does (as `StallRecovery`'s
    escape). It ends once the robot is clear of `escape_m` or after `hold_s`. A stalled robot that
    is not pressed against anything is left to the planner (it may be waiting for someone to
    pass; counted in `refused`). Per episode: `reset`, then `step(time, pose, egomap, plan)`."""

    def step(
        self, t: float, pose: np.ndarray, egomap: EgoMap, plan: np.ndarray
    ) -> np.ndarray | None:
        """The trajectory to execute instead of τ* (`plan`, robot frame (H, 3)), or None."""
        c = self.cfg
        fresh = self._watch(t, pose)
        if fresh is None:
            return None
        away = self._away(pose, egomap)
        if away is None:  # clear of what it was pressed against, or never pressed
            self._until = -np.inf
            self.refused += int(fresh)
            return None
        yaw = float(pose[2])
        p = np.asarray(plan, np.float64)[min(2, len(plan) - 1), :2]
        if float(np.hypot(*p)) < 1e-3:
            p = np.array([1.0, 0.0])  # a standing τ*: its own heading
        cy, sy = np.cos(yaw), np.sin(yaw)
        d = _step_off(np.array([cy * p[0] - sy * p[1], sy * p[0] + cy * p[1]]), away)
        step = c.speed * c.waypoint_dt
        k = max(1, round(c.escape_len_m / step))
        xy = np.asarray(pose[:2], np.float64)
        esc = _to_robot_frame(pose, xy[None] + d[None] * step * np.arange(1, k + 1)[:, None])
        return np.vstack([esc, np.repeat(esc[-1:], max(0, c.horizon - k), 0)])[: c.horizon]


@dataclass(frozen=True)
class TurnConfig:
    on_rad: float = float(np.pi / 2)  # the route's waypoint further off-heading than this…
    off_rad: float = float(np.pi / 6)  # …turn in place until it is within this
    horizon: int = 12  # points per trajectory (the planner's)


class RouteTurn:
    """A rotation shim (as Nav2's `RotationShimController`): with the route's waypoint behind the
    robot, τ* is replaced by a turn in place towards it, until it lies ahead again.

    The learned planner, given a point goal behind it, proposes short hesitant arcs: the robot
    creeps at 0.1–0.3 m/s for seconds while it comes round, too fast to count as a stall. A turn
    in place takes at most π / w_max (2 s) and sweeps no area a circular robot does not already
    cover. Per episode: `reset`, then `step(pose, waypoint)` each plan → (H, 3) override or None.
    """

    def __init__(self, cfg: TurnConfig | None = None) -> None:
        self.cfg = cfg or TurnConfig()
        self._turning = False
        self.turns = 0  # turns started (all episodes)

    def reset(self) -> None:
        self._turning = False

    def step(self, pose: np.ndarray, waypoint: np.ndarray) -> np.ndarray | None:
        c = self.cfg
        dx, dy = float(waypoint[0] - pose[0]), float(waypoint[1] - pose[1])
        if np.hypot(dx, dy) < 1e-6:
            self._turning = False
            return None
        err = float((np.arctan2(dy, dx) - pose[2] + np.pi) % (2 * np.pi) - np.pi)
        if not self._turning and abs(err) > c.on_rad:
            self._turning = True
            self.turns += 1
        elif self._turning and abs(err) < c.off_rad:
            self._turning = False
        if not self._turning:
            return None
        traj = np.zeros((c.horizon, 3), np.float32)  # stay put, face the waypoint
        traj[:, 2] = err
        return traj


def _step_off(want: np.ndarray, away: np.ndarray) -> np.ndarray:
    """The unit direction of a step off an obstacle: `want` (world, any length) without its part
    into the obstacle, plus half of `away` (the unit vector from the obstacle to the robot)."""
    want = want / max(float(np.hypot(*want)), 1e-9)
    d = want - min(0.0, float(want @ away)) * away + 0.5 * away
    return np.asarray(d / max(float(np.hypot(*d)), 1e-9))


def _to_robot_frame(pose: np.ndarray, path: np.ndarray) -> np.ndarray:
    """World (H, 2) points → robot-frame (H, 3) x, y, yaw (yaw along the path)."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    d = path - pose[None, :2]
    xy = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], 1)
    step = np.diff(np.vstack([np.zeros((1, 2)), xy]), axis=0)
    yaw = np.arctan2(step[:, 1], step[:, 0])
    return np.concatenate([xy, yaw[:, None]], 1).astype(np.float32)
