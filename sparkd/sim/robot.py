"""The simulated robot: a unicycle that tracks robot-frame trajectories with pure pursuit.

A plan (H,3) in the robot frame (x forward, y left, yaw) is anchored in world coordinates at the
pose where it was handed over, so a stale plan keeps being followed where it was meant to go even
though the robot has moved since — this is what makes observation staleness visible in the
benchmark. The body cannot enter occupied space (ESDF clearance < radius) nor overlap a pedestrian:
a blocked move slides along the contact normal or stops. Velocities and turn rates are limited,
and so are their rates of change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RobotSettings:
    radius: float = 0.25
    v_max: float = 1.0  # m/s
    w_max: float = 1.5  # rad/s
    a_max: float = 1.5  # m/s², speed-up and slow-down
    alpha_max: float = 4.0  # rad/s²
    lookahead: float = 0.45  # m, pure-pursuit carrot distance
    waypoint_dt: float = 0.25  # s between plan waypoints (sets the speed profile)
    turn_in_place_rad: float = 1.0  # carrot further off-heading than this → rotate first
    blocked_by_pedestrians: bool = True
    ped_compliance: float = 0.05  # m of body overlap before a pedestrian blocks (a bump registers)


class EsdfLookup:
    """Bilinear look-up of a signed distance field (m) stored on the scene grid.

    Cell (r, c) has its centre at origin + ((c + 0.5)·res, (r + 0.5)·res): rows run along y.
    Outside the grid the field reads as -1 m (blocked).
    """

    def __init__(self, esdf: np.ndarray, origin: np.ndarray, resolution: float) -> None:
        self.esdf = np.asarray(esdf, dtype=np.float32)  # (H,W)
        self.origin = np.asarray(origin, dtype=np.float64).reshape(2)
        self.resolution = float(resolution)

    @classmethod
    def from_scene(cls, scene: object) -> EsdfLookup:
        return cls(scene.esdf, scene.origin, scene.resolution)  # type: ignore[attr-defined]

    def __call__(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=np.float64)
        h, w = self.esdf.shape
        u = (xy[..., 0] - self.origin[0]) / self.resolution - 0.5  # column coordinate
        v = (xy[..., 1] - self.origin[1]) / self.resolution - 0.5  # row coordinate
        c0 = np.floor(u).astype(np.int64)
        r0 = np.floor(v).astype(np.int64)
        fu, fv = u - c0, v - r0
        inside = (c0 >= 0) & (r0 >= 0) & (c0 < w - 1) & (r0 < h - 1)
        c0c, r0c = np.clip(c0, 0, w - 2), np.clip(r0, 0, h - 2)
        e = self.esdf
        val = (
            e[r0c, c0c] * (1 - fu) * (1 - fv)
            + e[r0c, c0c + 1] * fu * (1 - fv)
            + e[r0c + 1, c0c] * (1 - fu) * fv
            + e[r0c + 1, c0c + 1] * fu * fv
        )
        return np.where(inside, val, -1.0)

    def gradient(self, xy: np.ndarray) -> np.ndarray:
        """Central-difference gradient (…,2), pointing away from obstacles."""
        xy = np.asarray(xy, dtype=np.float64)
        h = self.resolution
        ex, ey = np.array([h, 0.0]), np.array([0.0, h])
        gx = (self(xy + ex) - self(xy - ex)) / (2 * h)
        gy = (self(xy + ey) - self(xy - ey)) / (2 * h)
        return np.stack([gx, gy], axis=-1)


def wrap_angle(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def robot_to_world(pose: np.ndarray, traj: np.ndarray) -> np.ndarray:
    """Robot-frame (…,3) x,y,yaw → world frame at `pose` (x, y, yaw)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    out = np.empty_like(np.asarray(traj, dtype=np.float64))
    out[..., 0] = pose[0] + c * traj[..., 0] - s * traj[..., 1]
    out[..., 1] = pose[1] + s * traj[..., 0] + c * traj[..., 1]
    out[..., 2] = pose[2] + traj[..., 2]
    return out


def world_to_robot(pose: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """World (…,2) points → robot frame at `pose`."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    d = np.asarray(pts, dtype=np.float64) - pose[:2]
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


@dataclass
class MoveResult:
    wall_contact: bool
    ped_contact: bool
    velocity: np.ndarray  # (2,) actual world-frame velocity of this step


class Robot:
    """Unicycle state (pose, v, ω) with an anchored plan and a pure-pursuit tracker."""

    def __init__(self, pose: np.ndarray, settings: RobotSettings, esdf: EsdfLookup) -> None:
        self.settings = settings
        self.esdf = esdf
        self.pose = np.asarray(pose, dtype=np.float64).copy()  # (3,) x, y, yaw
        self.v = 0.0
        self.w = 0.0
        self._path: np.ndarray | None = None  # (K,2) world polyline of the plan
        self._speeds: np.ndarray | None = None  # (K-1,) reference speed per segment
        self._s: np.ndarray | None = None  # (K,) cumulative arc length
        self._final_yaw = 0.0
        self._progress = 0.0

    def set_plan(self, traj: np.ndarray | None) -> None:
        """Anchor a robot-frame plan (H,3) at the current pose; None = stop."""
        if traj is None:
            self._path = None
            return
        traj = np.asarray(traj, dtype=np.float64).reshape(-1, 3)
        world = robot_to_world(self.pose, traj)  # (H,3)
        path = np.vstack([self.pose[None, :2], world[:, :2]])  # (H+1,2)
        seg = np.linalg.norm(np.diff(path, axis=0), axis=1)  # (H,)
        self._path = path
        self._speeds = np.minimum(seg / self.settings.waypoint_dt, self.settings.v_max)
        self._s = np.concatenate([[0.0], np.cumsum(seg)])
        self._final_yaw = float(world[-1, 2])
        self._progress = 0.0

    def _project(self) -> tuple[float, int]:
        """Arc length of the robot's projection on the plan (monotone) and its segment index."""
        assert self._path is not None and self._s is not None
        a, b = self._path[:-1], self._path[1:]
        ab = b - a
        L2 = np.maximum((ab**2).sum(axis=1), 1e-12)
        t = np.clip(((self.pose[:2] - a) * ab).sum(axis=1) / L2, 0.0, 1.0)
        proj = a + t[:, None] * ab
        d = np.linalg.norm(proj - self.pose[:2], axis=1)
        s = self._s[:-1] + t * np.sqrt(L2)
        d = np.where(s + 1e-9 >= self._progress - 0.05, d, np.inf)  # never jump back
        i = int(np.argmin(d))
        self._progress = max(self._progress, float(s[i]))
        return self._progress, i

    def command(self) -> tuple[float, float]:
        """Pure-pursuit (v, ω) toward the carrot on the anchored plan."""
        st = self.settings
        if self._path is None or self._s is None or self._speeds is None:
            return 0.0, 0.0
        s, seg = self._project()
        remaining = float(self._s[-1]) - s
        if remaining < 0.05:
            err = wrap_angle(self._final_yaw - self.pose[2])
            return 0.0, float(np.clip(2.0 * err, -st.w_max, st.w_max)) if abs(err) > 0.03 else 0.0
        s_look = min(s + st.lookahead, float(self._s[-1]))
        j = int(np.clip(np.searchsorted(self._s, s_look) - 1, 0, len(self._s) - 2))
        seg_len = max(float(self._s[j + 1] - self._s[j]), 1e-9)
        f = (s_look - float(self._s[j])) / seg_len
        carrot = self._path[j] + f * (self._path[j + 1] - self._path[j])
        local = world_to_robot(self.pose, carrot)
        alpha = math.atan2(local[1], local[0])
        ld = max(math.hypot(local[0], local[1]), 1e-6)
        v_ref = max(float(self._speeds[seg]), 0.0)
        v_ref = min(v_ref, math.sqrt(2.0 * st.a_max * remaining))
        if abs(alpha) > st.turn_in_place_rad:
            return 0.0, math.copysign(st.w_max, alpha)
        kappa = 2.0 * math.sin(alpha) / ld
        v = v_ref * max(math.cos(alpha), 0.0)
        if abs(v * kappa) > st.w_max:
            v = st.w_max / abs(kappa)
        return v, v * kappa

    def step(self, dt: float, peds_xy: np.ndarray, ped_radius: float) -> MoveResult:
        """Track the plan for one tick of `dt` seconds with acceleration limits."""
        v_des, w_des = self.command()
        st = self.settings
        self.v += float(np.clip(v_des - self.v, -st.a_max * dt, st.a_max * dt))
        self.w += float(np.clip(w_des - self.w, -st.alpha_max * dt, st.alpha_max * dt))
        return self.drive(self.v, self.w, dt, peds_xy, ped_radius)

    def drive(
        self, v: float, w: float, dt: float, peds_xy: np.ndarray, ped_radius: float
    ) -> MoveResult:
        """Apply (v, ω) for `dt` with collision handling; updates the pose and returns contacts."""
        st = self.settings
        v = float(np.clip(v, -st.v_max, st.v_max))
        w = float(np.clip(w, -st.w_max, st.w_max))
        yaw_mid = self.pose[2] + 0.5 * w * dt
        disp = v * dt * np.array([math.cos(yaw_mid), math.sin(yaw_mid)])
        moved, wall, ped = self._resolve(disp, np.asarray(peds_xy, dtype=np.float64), ped_radius)
        self.pose[:2] += moved
        self.pose[2] = wrap_angle(self.pose[2] + w * dt)
        if wall or ped:
            self.v = float(np.dot(moved, [math.cos(yaw_mid), math.sin(yaw_mid)]) / dt)
        return MoveResult(wall, ped, moved / dt)

    def _violations(
        self, xy: np.ndarray, peds: np.ndarray, ped_radius: float
    ) -> list[tuple[np.ndarray, str]]:
        """Contact normals (pointing away from what is hit) of constraints that `xy` violates more
        than the current position does (so a robot that starts in contact can always back out)."""
        out: list[tuple[np.ndarray, str]] = []
        # Same rule as the scene's traversable space (ESDF between cell centres > radius).
        r = self.settings.radius
        here = self.pose[:2]
        e_new, e_old = float(self.esdf(xy)), float(self.esdf(here))
        if e_new < r and e_new < e_old:
            g = self.esdf.gradient(here)
            n = float(np.linalg.norm(g))
            out.append(
                (g / n if n > 1e-9 else -(xy - here) / max(np.linalg.norm(xy - here), 1e-9), "wall")
            )
        if self.settings.blocked_by_pedestrians and len(peds):
            contact = self.settings.radius + ped_radius - self.settings.ped_compliance
            d_new = np.linalg.norm(peds - xy, axis=1)
            d_old = np.linalg.norm(peds - here, axis=1)
            for k in np.flatnonzero((d_new < contact) & (d_new < d_old)):
                nrm = here - peds[k]
                out.append((nrm / max(np.linalg.norm(nrm), 1e-9), "ped"))
        return out

    def _resolve(
        self, disp: np.ndarray, peds: np.ndarray, ped_radius: float
    ) -> tuple[np.ndarray, bool, bool]:
        """Displacement after sliding along violated constraints; (moved, wall hit, ped hit)."""
        hits = self._violations(self.pose[:2] + disp, peds, ped_radius)
        if not hits:
            return disp, False, False
        wall = any(k == "wall" for _, k in hits)
        ped = any(k == "ped" for _, k in hits)
        slid = disp.copy()
        for n, _ in hits:
            into = float(np.dot(slid, n))
            if into < 0:
                slid = slid - into * n
        tries = [slid, 0.5 * slid]
        for n, _ in hits:  # at corners: along the contact tangent, in the direction of travel
            t = np.array([-n[1], n[0]])
            tries.append(t * float(np.dot(disp, t)))
        for cand in tries:
            if float(np.dot(cand, cand)) > 1e-12 and not self._violations(
                self.pose[:2] + cand, peds, ped_radius
            ):
                return cand, wall, ped
        return np.zeros(2), wall, ped
