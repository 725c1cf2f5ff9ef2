"""Pedestrian crowd: patrols moved by ORCA (RVO2 through `pyrvo`) among the scene's walls.

Each pedestrian walks its `PatrolSpec` waypoints back and forth (ping-pong). Consecutive waypoints
that do not see each other are joined by the scene's shortest path, so the preferred velocity —
toward a carrot on the route, turned by a small, slowly varying, seeded heading noise — never
points into a wall. Walls and objects are RVO2 obstacles (`scene.obstacles`), and the robot is an
agent the pedestrians see: its position and velocity are overwritten each step from the robot's
actual motion, so pedestrians react to it but ORCA never moves it — except the "distracted" ones
(each with probability `distracted_share`, drawn from the episode seed): they are stepped in a second RVO2
simulator without the robot agent, so they avoid walls and each other but walk into the robot
(a phone in hand). As a safety net against
numerical corner cases, a pedestrian whose step would bring its centre closer than
`min_wall_clearance` to occupied space (ESDF) is held where it was for that step.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyrvo

from sparkd.sim.robot import EsdfLookup


@dataclass(frozen=True)
class CrowdSettings:
    """CrowdNav-style ORCA defaults plus the patrol-following parameters."""

    radius: float = 0.3
    neighbor_dist: float = 10.0
    max_neighbors: int = 10
    time_horizon: float = 5.0
    time_horizon_obst: float = 5.0
    max_speed_factor: float = 1.25  # ORCA max speed = factor · patrol speed (room to evade)
    carrot_dist: float = 0.4  # m, advance along the route once the carrot is this close
    route_spacing: float = 0.25  # m, resampling of shortest-path routes
    heading_noise_rad: float = 0.12  # std of the stationary heading noise
    noise_tau_s: float = 2.0  # correlation time of the heading noise
    min_wall_clearance: float = 0.15  # m, ESDF safety net for pedestrian centres
    see_robot: bool = True
    robot_radius_seen: float = 0.25  # radius of the robot agent in the pedestrians' ORCA
    distracted_share: float = 0.0  # share of pedestrians that do not see the robot


def _segment_clear(esdf: EsdfLookup, a: np.ndarray, b: np.ndarray, clearance: float) -> bool:
    n = max(int(np.linalg.norm(b - a) / 0.05), 1) + 1
    pts = a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)  # (n,2)
    return bool(np.all(esdf(pts) >= clearance))


def _resample(path: np.ndarray, spacing: float) -> np.ndarray:
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= spacing:
        return path[[0, -1]]
    q = np.append(np.arange(0.0, s[-1], spacing), s[-1])
    return np.stack([np.interp(q, s, path[:, 0]), np.interp(q, s, path[:, 1])], axis=1)


def patrol_route(
    scene: Any, waypoints: np.ndarray, esdf: EsdfLookup, settings: CrowdSettings
) -> np.ndarray:
    """One leg of a patrol as a polyline (R,2) through all waypoints, around walls."""
    wps = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    pieces = [wps[:1]]
    for a, b in itertools.pairwise(wps):
        if _segment_clear(esdf, a, b, settings.radius * 0.9):
            pieces.append(b[None])
            continue
        try:
            path = np.asarray(scene.shortest_path(a, b), dtype=np.float64).reshape(-1, 2)
        except ValueError:
            # patrols are built on the walkers' own grid (`Scene.walker_path`, which
            # `sparkd.sim.patrols` uses), and a leg can lie outside the robot's traversable
            # space that `shortest_path` plans in (train seed 8133): route it as it was built
            try:
                path = np.asarray(scene.walker_path(a, b, settings.radius + 0.05))
            except ValueError:
                path = np.stack([a, b])  # walked straight; ORCA keeps the walker off the wall
            path = path.reshape(-1, 2).astype(np.float64)
        if len(path) < 2:
            pieces.append(b[None])
            continue
        pieces.append(_resample(path, settings.route_spacing)[1:])
    return np.vstack(pieces)


class Crowd:
    """An ORCA crowd following patrols; step it with the robot's actual motion."""

    def __init__(
        self,
        scene: Any,
        patrols: Sequence[Any],
        settings: CrowdSettings,
        seed: int,
        robot_xy: np.ndarray,
        dt: float = 0.05,
    ) -> None:
        st = self.settings = settings
        self.esdf = EsdfLookup.from_scene(scene)
        self._rng = np.random.default_rng([int(seed), 0x9ED])
        self._sim = self._new_sim(scene, dt)
        self.routes: list[np.ndarray] = []
        self.speeds = np.array([float(p.speed) for p in patrols], dtype=np.float64)  # (P,)
        for p, speed in zip(patrols, self.speeds, strict=True):
            route = patrol_route(scene, np.asarray(p.waypoints), self.esdf, st)
            start = route[0]
            self._sim.add_agent(
                (float(start[0]), float(start[1])),
                st.neighbor_dist,
                st.max_neighbors,
                st.time_horizon,
                st.time_horizon_obst,
                st.radius,
                float(speed) * st.max_speed_factor,
                (0.0, 0.0),
            )
            self.routes.append(route)
        self.n = len(self.routes)
        # who does not see the robot: its own stream, so the share leaves the other draws alone
        draw = np.random.default_rng([int(seed), 0xD15]).random(self.n)  # (P,) one per walker
        self.distracted = (draw < st.distracted_share) & st.see_robot  # (P,)
        self._blind: Any = None  # the crowd without the robot, for the distracted ones
        if self.distracted.any():
            self._blind = self._new_sim(scene, dt)
            for i in range(self.n):
                self._blind.add_agent(
                    self._sim.get_agent_position(i).to_tuple(),
                    st.neighbor_dist,
                    st.max_neighbors,
                    st.time_horizon,
                    st.time_horizon_obst,
                    st.radius,
                    float(self.speeds[i]) * st.max_speed_factor,
                    (0.0, 0.0),
                )
        self._target = np.ones(self.n, dtype=np.int64)  # index of the carrot on each route
        self._dir = np.ones(self.n, dtype=np.int64)  # +1 forward along the route, -1 back
        self._noise = self._rng.normal(0.0, st.heading_noise_rad, self.n)  # (P,)
        self.positions = np.array([r[0] for r in self.routes], dtype=np.float64).reshape(-1, 2)
        self.velocities = np.zeros((self.n, 2))
        self.preferred = np.zeros((self.n, 2))  # (P,2) last preferred velocity (intent)
        self._robot_id = -1
        if st.see_robot:
            self._robot_id = self._sim.add_agent(
                (float(robot_xy[0]), float(robot_xy[1])),
                st.neighbor_dist,
                st.max_neighbors,
                st.time_horizon,
                st.time_horizon_obst,
                st.robot_radius_seen,
                2.0,
                (0.0, 0.0),
            )

    def _new_sim(self, scene: Any, dt: float) -> Any:
        st = self.settings
        sim = pyrvo.RVOSimulator(
            float(dt),
            st.neighbor_dist,
            st.max_neighbors,
            st.time_horizon,
            st.time_horizon_obst,
            st.radius,
            1.0,
        )
        for poly in scene.obstacles:
            pts = [(float(x), float(y)) for x, y in np.asarray(poly, dtype=np.float64)]
            if len(pts) >= 2:
                sim.add_obstacle(pts)
        sim.process_obstacles()
        return sim

    def states(self) -> np.ndarray:
        """(P,4) x, y, vx, vy."""
        return np.hstack([self.positions, self.velocities])

    def _advance_targets(self) -> np.ndarray:
        """Move each carrot along its route (ping-pong) and return the carrots (P,2)."""
        carrots = np.empty((self.n, 2))
        for i, route in enumerate(self.routes):
            if len(route) < 2:
                carrots[i] = route[0]
                continue
            for _ in range(len(route)):
                if (
                    np.linalg.norm(route[self._target[i]] - self.positions[i])
                    > self.settings.carrot_dist
                ):
                    break
                nxt = self._target[i] + self._dir[i]
                if nxt < 0 or nxt >= len(route):
                    self._dir[i] = -self._dir[i]
                    nxt = self._target[i] + self._dir[i]
                self._target[i] = nxt
            carrots[i] = route[self._target[i]]
        return carrots

    def step(self, dt: float, robot_xy: np.ndarray, robot_vel: np.ndarray) -> None:
        """Advance the crowd by `dt` seconds; the robot is at `robot_xy` moving at `robot_vel`."""
        if self.n == 0:
            return
        st = self.settings
        if abs(self._sim.get_time_step() - dt) > 1e-12:
            self._sim.set_time_step(float(dt))
            if self._blind is not None:
                self._blind.set_time_step(float(dt))
        decay = math.exp(-dt / st.noise_tau_s)
        self._noise = self._noise * decay + self._rng.normal(
            0.0, st.heading_noise_rad * math.sqrt(1.0 - decay * decay), self.n
        )
        to = self._advance_targets() - self.positions  # (P,2)
        dist = np.maximum(np.linalg.norm(to, axis=1), 1e-9)
        heading = np.arctan2(to[:, 1], to[:, 0]) + self._noise
        speed = np.minimum(self.speeds, dist / dt)
        pref = np.stack([np.cos(heading), np.sin(heading)], axis=1) * speed[:, None]  # (P,2)
        self.preferred = pref
        sim = self._sim
        for i in range(self.n):
            sim.set_agent_pref_velocity(i, (float(pref[i, 0]), float(pref[i, 1])))
        if self._robot_id >= 0:
            rp = (float(robot_xy[0]), float(robot_xy[1]))
            rv = (float(robot_vel[0]), float(robot_vel[1]))
            sim.set_agent_position(self._robot_id, rp)
            sim.set_agent_velocity(self._robot_id, rv)
            sim.set_agent_pref_velocity(self._robot_id, rv)
        blind = self._blind
        if blind is not None:  # same state, no robot
            for i in range(self.n):
                blind.set_agent_position(i, sim.get_agent_position(i).to_tuple())
                blind.set_agent_velocity(i, sim.get_agent_velocity(i).to_tuple())
                blind.set_agent_pref_velocity(i, (float(pref[i, 0]), float(pref[i, 1])))
            blind.do_step()
        sim.do_step()
        new = np.array([sim.get_agent_position(i).to_tuple() for i in range(self.n)])  # (P,2)
        vel = np.array([sim.get_agent_velocity(i).to_tuple() for i in range(self.n)])
        if blind is not None:
            for i in np.flatnonzero(self.distracted):
                new[i] = blind.get_agent_position(int(i)).to_tuple()
                vel[i] = blind.get_agent_velocity(int(i)).to_tuple()
                sim.set_agent_position(int(i), (float(new[i, 0]), float(new[i, 1])))
                sim.set_agent_velocity(int(i), (float(vel[i, 0]), float(vel[i, 1])))
        clear_new = self.esdf(new)
        bad = (clear_new < st.min_wall_clearance) & (clear_new < self.esdf(self.positions))
        for i in np.flatnonzero(bad):
            new[i] = self.positions[i]
            vel[i] = 0.0
            sim.set_agent_position(int(i), (float(new[i, 0]), float(new[i, 1])))
            sim.set_agent_velocity(int(i), (0.0, 0.0))
        self.positions = new
        self.velocities = vel
