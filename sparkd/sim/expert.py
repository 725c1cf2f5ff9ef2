"""The privileged expert planner: the teacher whose trajectories label the learned planner.

Each call samples a lattice of unicycle candidates over the 3 s horizon — constant speed, turn
rate switching once at mid-horizon (so it can swerve and come back) — and scores them, all
vectorised in numpy, against privileged state: wall clearance from the ESDF, clearance with time
to pedestrians predicted at constant velocity (collision, then personal space, discounted with
prediction age), progress on the geodesic field toward the goal, the final heading against the
geodesic descent direction, and smoothness. The best candidate is returned as a robot-frame
trajectory (H,3); `plan_full` also returns every candidate and its cost.

Pedestrian prediction: constant velocity, except that a walker standing still is predicted to
walk where it wants to go (its ORCA preferred velocity, privileged), so the expert steps out of
its way instead of waiting face to face. Optional knobs (off by default: on val they cost more
SR than they saved collisions) widen the collision test with prediction time, forbid collisions
predicted within `hard_horizon_s`, and add margin around distracted walkers. When the geodesic
to the goal has not shrunk for
`stuck_s`, the expert escapes for `escape_s`: progress counts less and personal space less, so
it backs off, yields, or squeezes past instead of timing out.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sparkd.sim.robot import EsdfLookup, robot_to_world


@dataclass(frozen=True)
class ExpertSettings:
    horizon: int = 12
    waypoint_dt: float = 0.25
    speeds: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)
    turn_rates: int = 9  # levels in [-w_max, w_max], for each half of the horizon
    wall_margin: float = 0.15  # m beyond the body where walls start to cost
    personal_space: float = 1.0  # m, centre distance where pedestrians start to cost
    collision_margin: float = 0.05  # m added to r_robot + r_ped for a predicted collision
    collision_margin_rate: float = 0.0  # m per s of prediction time added to the margin
    distracted_margin: float = 0.0  # m more for walkers that do not see the robot (privileged)
    ped_discount: float = 0.85  # per waypoint: later predictions matter less
    hard_horizon_s: float = 1.0  # predicted collisions this soon cost w_hard
    w_hard: float = 0.0
    stalled_speed: float = 0.2  # m/s: slower walkers are predicted along their intent
    intent_scale: float = 0.6  # fraction of the preferred velocity a stalled walker resumes
    stuck_s: float = 3.0  # no geodesic progress of `stuck_progress_m` for this long → escape
    stuck_progress_m: float = 0.3
    escape_s: float = 2.0
    escape_progress_scale: float = 0.25
    escape_personal_scale: float = 0.3
    w_collision: float = 30.0
    w_personal: float = 1.5
    w_wall: float = 4.0
    w_progress: float = 2.0  # per metre of geodesic progress
    w_heading: float = 0.6
    w_smooth: float = 0.05
    unreachable_penalty_m: float = 3.0


@dataclass(frozen=True)
class ExpertPlan:
    traj: np.ndarray  # (H,3) float32, robot frame
    candidates: np.ndarray  # (N,H,3) float32, robot frame
    costs: np.ndarray  # (N,) float32, lower is better
    best: int


def unicycle_lattice(
    speeds: np.ndarray, turn_rates: np.ndarray, horizon: int, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Robot-frame rollouts (N,H,3) and their controls (N,2,2) = [(v, ω) first half, second half]."""
    half = horizon // 2
    v, w1, w2 = np.meshgrid(speeds, turn_rates, turn_rates, indexing="ij")
    v, w1, w2 = v.ravel(), w1.ravel(), w2.ravel()  # (N,)
    # v = 0: the second turn rate is redundant with the first; keep one row per w1.
    keep = (v > 0) | (w2 == w1)
    v, w1, w2 = v[keep], w1[keep], w2[keep]
    w = np.where(np.arange(horizon)[None, :] < half, w1[:, None], w2[:, None])  # (N,H)
    yaw = np.cumsum(w * dt, axis=1)  # (N,H) heading after each step
    mid = yaw - 0.5 * w * dt
    x = np.cumsum(v[:, None] * dt * np.cos(mid), axis=1)
    y = np.cumsum(v[:, None] * dt * np.sin(mid), axis=1)
    traj = np.stack([x, y, yaw], axis=-1)  # (N,H,3)
    controls = np.stack([np.stack([v, w1], -1), np.stack([v, w2], -1)], axis=1)  # (N,2,2)
    return traj, controls


class Expert:
    """Sampling-based privileged planner for one episode (caches the goal field's derivatives)."""

    name = "expert"

    def __init__(self, world: Any, settings: ExpertSettings | None = None) -> None:
        st = self.settings = settings or ExpertSettings()
        rs = world.robot.settings
        self.robot_radius = float(rs.radius)
        rates = np.linspace(-rs.w_max, rs.w_max, st.turn_rates)
        speeds = np.array([s for s in st.speeds if s <= rs.v_max + 1e-9])
        self._lattice, self._controls = unicycle_lattice(speeds, rates, st.horizon, st.waypoint_dt)
        scene = world.scene
        self._origin = np.asarray(scene.origin, dtype=np.float64)
        self._res = float(scene.resolution)
        field = np.asarray(world.goal_field, dtype=np.float64)
        finite = np.isfinite(field)
        fill = (field[finite].max() if finite.any() else 0.0) + st.unreachable_penalty_m
        self._geo = np.where(finite, field, fill)  # (H,W)
        gy, gx = np.gradient(self._geo, self._res)
        self._descent = np.arctan2(-gy, -gx)  # (H,W) direction of steepest geodesic descent
        self._esdf = EsdfLookup(scene.esdf, self._origin, self._res)
        self._geo_at = EsdfLookup(self._geo.astype(np.float32), self._origin, self._res)
        self._reach = float(np.abs(self._lattice[:, -1, :2]).max())  # m, farthest candidate end
        self._prev_w = 0.0
        self._history: list[tuple[float, float]] = []  # (world time, geodesic to goal)
        self._escape_until = -1.0

    def _escaping(self, now: float, g_now: float) -> bool:
        """Stuck detection on the geodesic to the goal; True while an escape lasts."""
        st = self.settings
        self._history.append((now, g_now))
        while len(self._history) > 1 and self._history[1][0] <= now - st.stuck_s:
            self._history.pop(0)
        t0, g0 = self._history[0]
        stuck = now - t0 >= st.stuck_s - 1e-9 and g0 - g_now < st.stuck_progress_m
        if now >= self._escape_until and stuck:
            self._escape_until = now + st.escape_s
            self._history = [(now + st.escape_s, g_now)]
        return now < self._escape_until

    def _predicted_velocities(self, world: Any, peds: np.ndarray) -> np.ndarray:
        vel = peds[:, 2:].copy()  # (P,2)
        pref = getattr(world.crowd, "preferred", None)
        if pref is not None and len(pref) == len(vel):
            stalled = np.linalg.norm(vel, axis=1) < self.settings.stalled_speed
            vel[stalled] = self.settings.intent_scale * np.asarray(pref)[stalled]
        return vel

    def plan(self, world: Any) -> np.ndarray:
        return self.plan_full(world).traj

    def plan_full(self, world: Any) -> ExpertPlan:
        st = self.settings
        pose = world.pose
        cand = self._lattice  # (N,H,3) robot frame
        pts = robot_to_world(pose, cand)  # (N,H,3) world frame
        xy = pts[..., :2]
        # walls
        clear = self._esdf(xy) - 0.5 * self._res - self.robot_radius  # (N,H)
        wall = st.w_wall * np.clip((st.wall_margin - clear) / st.wall_margin, 0.0, None).sum(1)
        wall += 1e3 * (clear < 0).sum(1)
        # pedestrians at constant velocity
        peds = world.pedestrian_states().copy()  # (P,4)
        if len(peds):
            peds[:, 2:] = self._predicted_velocities(world, peds)
        g_now = float(self._geo_at(pose[:2]))
        escaping = self._escaping(float(getattr(world, "time", 0.0)), g_now)
        w_progress = st.w_progress * (st.escape_progress_scale if escaping else 1.0)
        w_personal = st.w_personal * (st.escape_personal_scale if escaping else 1.0)
        t = st.waypoint_dt * np.arange(1, st.horizon + 1)  # (H,)
        # only pedestrians that can come within personal space of some candidate matter
        reach = self._reach + st.personal_space + t[-1] * np.linalg.norm(peds[:, 2:], axis=1)
        near = np.linalg.norm(peds[:, :2] - pose[:2], axis=1) < reach
        blind = np.asarray(getattr(world.crowd, "distracted", np.zeros(len(near), bool)))
        extra = np.where(blind[near], st.distracted_margin, 0.0) if len(blind) == len(near) else 0.0
        peds = peds[near]
        ped_cost = np.zeros(len(cand))
        if len(peds):
            pred = peds[None, :, :2] + t[:, None, None] * peds[None, :, 2:]  # (H,P,2)
            d = np.linalg.norm(xy[:, :, None, :] - pred[None], axis=-1)  # (N,H,P)
            disc = st.ped_discount ** np.arange(st.horizon)  # (H,)
            contact = self.robot_radius + float(world.crowd.settings.radius)
            margin = st.collision_margin + st.collision_margin_rate * t  # (H,)
            reach_m = contact + margin[:, None] + np.broadcast_to(extra, (len(peds),))[None, :]
            hit = (d < reach_m[None]).any(-1)  # (N,H)
            ps = np.clip(st.personal_space - d, 0.0, None) / st.personal_space
            per_step = st.w_collision * hit + w_personal * (ps**2).sum(-1)  # (N,H)
            ped_cost = (per_step * disc).sum(1)
            ped_cost += st.w_hard * (hit & (t <= st.hard_horizon_s + 1e-9)[None, :]).any(1)
        # progress and heading on the geodesic field
        g_end = self._geo_at(xy[:, -1])  # (N,)
        progress = w_progress * (g_end - g_now)
        head_err = np.angle(np.exp(1j * (pts[:, -1, 2] - self._sample_angle(xy[:, -1]))))
        heading = st.w_heading * (1.0 - np.cos(head_err)) * (g_end > 0.5)
        # smoothness: turning, switching and changing the previous decision
        c = self._controls
        smooth = st.w_smooth * (
            np.abs(c[:, 0, 1])
            + np.abs(c[:, 1, 1] - c[:, 0, 1])
            + 2 * np.abs(c[:, 0, 1] - self._prev_w)
        )
        cost = wall + ped_cost + progress + heading + smooth  # (N,)
        best = int(np.argmin(cost))
        self._prev_w = float(c[best, 0, 1])
        return ExpertPlan(
            traj=cand[best].astype(np.float32),
            candidates=cand.astype(np.float32),
            costs=cost.astype(np.float32),
            best=best,
        )

    def _sample_angle(self, xy: np.ndarray) -> np.ndarray:
        """Descent direction at `xy` (nearest cell; angles do not interpolate linearly)."""
        rc = np.floor((xy - self._origin) / self._res).astype(np.int64)[..., ::-1]
        h, w = self._descent.shape
        r = np.clip(rc[..., 0], 0, h - 1)
        cc = np.clip(rc[..., 1], 0, w - 1)
        return self._descent[r, cc]
