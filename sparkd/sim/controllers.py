"""Oracle controllers with privileged map access: `PathFollower` and `OrcaController`.

Both return robot-frame trajectories (H,3) (x forward, y left, yaw; H waypoints every
`waypoint_dt` s) for `World.step`, like the learned planner does, so every method goes through the
same tracker. `PathFollower` (the paper's gray row) tracks the geodesic reference path at full
speed and ignores people. `OrcaController` is the robot as an ORCA agent in its own RVO2 simulator
— walls as obstacles, pedestrians as agents at their current positions and velocities — with its
preferred velocity toward a carrot on the reference path. Controllers hold per-episode state
(progress along the path): make one per episode (`make_controller`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyrvo

from sparkd.sim.robot import world_to_robot


@dataclass(frozen=True)
class ControllerSettings:
    horizon: int = 12  # H waypoints
    waypoint_dt: float = 0.25  # s
    speed: float = 1.0  # m/s along the plan
    orca_carrot_m: float = 1.0  # ORCA preferred velocity aims this far ahead on the path
    orca_time_horizon: float = 5.0
    orca_time_horizon_obst: float = 2.0
    orca_neighbor_dist: float = 10.0
    orca_radius_margin: float = 0.1  # m added to the robot radius in ORCA (it is not holonomic)


class PathProgress:
    """Monotone progress of the robot along a polyline (P,2), with look-ups by arc length."""

    def __init__(self, path: np.ndarray) -> None:
        path = np.asarray(path, dtype=np.float64).reshape(-1, 2)
        if len(path) == 1:
            path = np.vstack([path, path])
        self.path = path
        self.s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        self.progress = 0.0

    @property
    def length(self) -> float:
        return float(self.s[-1])

    def update(self, xy: np.ndarray, window_m: float = 2.0) -> float:
        """Project `xy` onto the path no further back than the last progress, within a window."""
        a, b = self.path[:-1], self.path[1:]
        ab = b - a
        L2 = np.maximum((ab**2).sum(axis=1), 1e-12)
        t = np.clip(((xy - a) * ab).sum(axis=1) / L2, 0.0, 1.0)
        s = self.s[:-1] + t * np.sqrt(L2)
        d = np.linalg.norm(a + t[:, None] * ab - xy, axis=1)
        ok = (s >= self.progress - 1e-9) & (s <= self.progress + window_m)
        if np.any(ok):
            self.progress = float(s[np.flatnonzero(ok)[np.argmin(d[ok])]])
        return self.progress

    def at(self, s: np.ndarray) -> np.ndarray:
        """Points (…,2) at arc lengths `s` (clamped to the path)."""
        s = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        return np.stack(
            [np.interp(s, self.s, self.path[:, 0]), np.interp(s, self.s, self.path[:, 1])], axis=-1
        )


def polyline_to_traj(pose: np.ndarray, pts_world: np.ndarray) -> np.ndarray:
    """World points (H,2) → robot-frame trajectory (H,3) with yaw along the polyline."""
    local = world_to_robot(pose, pts_world)  # (H,2)
    prev = np.vstack([[0.0, 0.0], local[:-1]])
    d = local - prev
    yaw = np.arctan2(d[:, 1], d[:, 0])
    still = np.hypot(d[:, 0], d[:, 1]) < 1e-6
    if np.any(still):  # keep the last heading where the plan does not move
        idx = np.maximum.accumulate(np.where(~still, np.arange(len(yaw)), 0))
        yaw = np.where(still & (idx == 0) & still[0], 0.0, yaw[idx])
    return np.concatenate([local, yaw[:, None]], axis=1).astype(np.float32)


class PathFollower:
    """Pure pursuit along the reference path at full speed; pedestrians are ignored."""

    name = "pathfollower"

    def __init__(self, world: Any, settings: ControllerSettings | None = None) -> None:
        self.settings = settings or ControllerSettings()
        self.progress = PathProgress(world.spec.reference_path)

    def plan(self, world: Any) -> np.ndarray:
        st = self.settings
        pose = world.pose
        s0 = self.progress.update(pose[:2])
        ds = st.speed * st.waypoint_dt
        pts = self.progress.at(s0 + ds * np.arange(1, st.horizon + 1))  # (H,2)
        return polyline_to_traj(pose, pts)


class OrcaController:
    """The robot as an ORCA agent: pedestrians (current velocity) and walls are its neighbours."""

    name = "orca"

    def __init__(self, world: Any, settings: ControllerSettings | None = None) -> None:
        st = self.settings = settings or ControllerSettings()
        self.progress = PathProgress(world.spec.reference_path)
        rr = float(world.robot.settings.radius) + st.orca_radius_margin
        pr = float(world.crowd.settings.radius)
        self._sim = pyrvo.RVOSimulator(
            st.waypoint_dt,
            st.orca_neighbor_dist,
            10,
            st.orca_time_horizon,
            st.orca_time_horizon_obst,
            pr,
            2.0,
        )
        for poly in world.scene.obstacles:
            self._sim.add_obstacle([(float(x), float(y)) for x, y in np.asarray(poly)])
        self._sim.process_obstacles()
        start = world.pose
        self._robot = self._sim.add_agent(
            (float(start[0]), float(start[1])),
            st.orca_neighbor_dist,
            10,
            st.orca_time_horizon,
            st.orca_time_horizon_obst,
            rr,
            st.speed,
            (0.0, 0.0),
        )
        self._peds = [self._sim.add_agent((1e4 + 10.0 * i, 1e4)) for i in range(world.crowd.n)]

    def plan(self, world: Any) -> np.ndarray:
        st = self.settings
        pose = world.pose
        s0 = self.progress.update(pose[:2])
        carrot = self.progress.at(s0 + st.orca_carrot_m)
        to = carrot - pose[:2]
        dist = float(np.linalg.norm(to))
        pref = to / dist * min(st.speed, dist / st.waypoint_dt) if dist > 1e-6 else np.zeros(2)
        sim = self._sim
        vel = np.array([np.cos(pose[2]), np.sin(pose[2])]) * float(world.robot.v)
        sim.set_agent_position(self._robot, (float(pose[0]), float(pose[1])))
        sim.set_agent_velocity(self._robot, (float(vel[0]), float(vel[1])))
        sim.set_agent_pref_velocity(self._robot, (float(pref[0]), float(pref[1])))
        for i, (x, y, vx, vy) in zip(self._peds, world.pedestrian_states(), strict=True):
            sim.set_agent_position(i, (float(x), float(y)))
            sim.set_agent_velocity(i, (float(vx), float(vy)))
            sim.set_agent_pref_velocity(i, (float(vx), float(vy)))
        sim.do_step()
        v = np.array(sim.get_agent_velocity(self._robot).to_tuple())  # (2,) world frame
        t = st.waypoint_dt * np.arange(1, st.horizon + 1)
        pts = pose[:2] + t[:, None] * v  # (H,2) constant-velocity plan
        traj = polyline_to_traj(pose, pts)
        if float(np.linalg.norm(v)) < 1e-3:  # standing still: face the carrot
            traj[:, 2] = float(np.arctan2(to[1], to[0]) - pose[2])
        return traj


def _expert(world: Any, settings: ControllerSettings | None = None) -> Any:
    from sparkd.sim.expert import Expert

    return Expert(world)


ORACLES: dict[str, Callable[..., Any]] = {
    "pathfollower": PathFollower,
    "orca": OrcaController,
    "expert": _expert,
}


def make_controller(name: str, world: Any) -> Any:
    """A fresh controller `name` for the episode of `world` ("did you mean" on a typo)."""
    try:
        return ORACLES[name](world)
    except KeyError:
        import difflib

        near = difflib.get_close_matches(name, ORACLES, n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise ValueError(f"unknown controller {name!r}{hint} (known: {sorted(ORACLES)})") from None
