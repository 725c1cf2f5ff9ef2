"""Walkers closing in: track person-high blobs of the robot's own depth and pick a candidate that
keeps clear of where they are going.

Every pedestrian contact left in the shipped `s1` (val, docs/models-journal.md 2026-12-18) is a walker
who does not see the robot walking into it, mostly while the robot is slow or standing: the
planner and its critic see one frame (and the one 0.5 s before), so a person walking at it looks
the same as a person standing. A robot navigation stack's answer is a people tracker with a
constant-velocity prediction. Here the blobs are the person-high columns of `EgoMap`'s last
frame (the columns whose nearest obstacle is neither a wall nor low furniture), grouped into
blobs of adjacent columns, associated frame to frame by nearest neighbour; a track's velocity is
the least-squares slope of its positions over the last `history_s`. A track keeps being predicted
for `keep_s` after it leaves the 90° camera, which is where most contacts come from.

`choose` then checks τ* against the predicted walkers over `horizon_s` (the candidates'
waypoints are 0.25 s apart): when τ* passes within `danger_m` of a moving track, the options are
the candidates the critic does not veto and `escapes` (standing, and straight lines in a fan of
headings, the turn in place modelled, none through a seen wall): of those that keep `danger_m`,
the one that gets furthest towards the goal replaces τ*; when none does, the clearest one, if
it gains `gain_m`. No privileged input: the poses, the depth and the candidates are the
robot's own.

With the escapes it is not used: on val they made things clearly worse (SR −16.9 [−28.8, −5.1],
contacts +11.9 [3.4, 22.0] points over 59 episodes; docs/models-journal.md, "Session of 2026-12-18 06:07
UTC"): they lead the robot into people its 90° camera does not see. Without them
(`memory_config`: the flow's own unvetoed candidates are the only options, tracks kept 2 s) it is
the opt-in walker memory of `s1` (`planner.walker_memory`; `run_pointnav(...,
walkers=memory_config())`; docs/models-journal.md, "Session of 2026-12-24 11:31 UTC").

Slot (VLN) goals have no point to make progress towards: `slot_goal(τ*)` stands in for it, the
way τ* itself heads, so the re-pick keeps the clear candidate that goes furthest along the plan
the slots asked for (`planner.slot_walker_memory`, `run_vln(..., walkers=memory_config())`).
Off by default: on 320 paired val VLN episodes +1.9 [−2.8, +6.6] SR and −3.1 [−6.9, +0.6]
contact points, neither significant, then −4.6 [−9.6, +0.0] SR and −0.4 contact points on 240
fresh ones (docs/models-journal.md, "Session of 2026-12-24 16:52 UTC" and "Session of 2026-12-25
07:51 UTC").
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from sparkd.models.egomap import EgoMap


@dataclass(frozen=True)
class WatchConfig:
    gap_m: float = 0.3  # adjacent columns' points farther apart than this: two blobs
    max_width_m: float = 1.0  # a wider blob is not a person (furniture, a wall corner)
    body_m: float = 0.3  # a walker's centre lies this far behind the surface the camera sees
    gate_m: float = 0.6  # a blob this near a track's prediction continues it
    history_s: float = 0.6  # velocity: least squares over this much of the track
    min_span_s: float = 0.3  # …once the track spans this long
    keep_s: float = 1.0  # a track unseen this long is dropped
    min_speed: float = 0.2  # m/s: slower tracks are standing (or furniture)
    max_speed: float = 1.5  # m/s: faster ones are blob artefacts (people walk ≤ 1.3)
    max_rms_m: float = 0.08  # a track's positions must lie this near its fitted line to move
    skip_edge: bool = False  # leave out blobs cut by the image's edge
    horizon_s: float = 2.0  # how far ahead τ* is checked
    danger_m: float = 0.9  # robot centre to walker centre (radii 0.25 + 0.3, and a margin)
    gain_m: float = 0.2  # a replacement must gain this much clearance
    safe_threshold: float = -1.0  # the critic's veto (candidates scored below are unsafe)
    waypoint_dt: float = 0.25  # s between trajectory points (the planner's)
    horizon: int = 12  # points per trajectory (the planner's)
    # escapes beside the flow's candidates: straight lines at these headings (deg, robot frame)
    escape_headings: tuple[float, ...] = (0, 30, -30, 60, -60, 90, -90, 120, -120, 150, -150, 180)
    escape_speeds: tuple[float, ...] = (0.5, 1.0)  # m/s
    escape_stand: bool = True  # standing is an escape (False, with no headings: the flow's own
    # unvetoed candidates are the only options, a re-pick that never leaves the plan's way)
    turn_rate: float = 1.2  # rad/s the robot turns in place before it drives (w_max 1.5)
    wall_m: float = 0.35  # an escape passing this near a seen wall or furniture is left out


def memory_config(keep_s: float = 2.0) -> WatchConfig:
    """The walker memory of `s1` (`planner.walker_memory`): tracks kept `keep_s` after they were
    last seen, used only to re-pick among the flow's own unvetoed candidates (no escapes)."""
    return WatchConfig(escape_headings=(), escape_stand=False, keep_s=keep_s)


FORWARD = np.array([1.0, 0.0])  # `slot_goal` of a τ* that barely moves: straight ahead
MOVES_M = 0.1  # …shorter than this from the robot


def slot_goal(executed: np.ndarray) -> np.ndarray:
    """The robot-frame point a slot plan's re-pick makes progress towards: the end of τ*
    (`executed`, (H, ≥ 2) as it will be executed), or straight ahead when τ* ends within
    `MOVES_M` of the robot (standing, turning in place)."""
    end = np.asarray(executed, np.float64)[-1, :2]
    return end if float(np.hypot(*end)) >= MOVES_M else FORWARD.copy()


@dataclass
class Track:
    xy: np.ndarray  # (2,) last seen centre, world
    seen: float  # clock time last seen
    history: deque[tuple[float, np.ndarray]] = field(default_factory=deque)
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def predict(self, t: float) -> np.ndarray:
        return self.xy + self.velocity * (t - self.seen)


class WalkerWatch:
    """`reset` per episode, `update` after each `EgoMap.update`, then `choose` per plan."""

    def __init__(self, cfg: WatchConfig | None = None) -> None:
        self.cfg = cfg or WatchConfig()
        self.tracks: list[Track] = []
        self.replaced = 0  # plans whose τ* was replaced
        self.dangers = 0  # plans whose τ* passed too near a walker

    def reset(self) -> None:
        self.tracks = []

    def blobs(self, egomap: EgoMap, eye: np.ndarray) -> list[np.ndarray]:
        """Walker centres (world) of the person-high columns of `egomap`'s last frame, seen from
        `eye` (x, y). A blob partly hidden behind something nearer (and, with `skip_edge`, one
        cut by the image's edge) is left out: its centre would move as the view changes, a
        walker that is not there."""
        c = self.cfg
        cols, xy, near = egomap.people_cols, egomap.people_xy, egomap.column_depth
        out: list[np.ndarray] = []
        if not len(cols):
            return out
        step = np.hypot(*np.diff(xy, axis=0).T) if len(xy) > 1 else np.zeros(0)
        cut = np.nonzero((np.diff(cols) != 1) | (step > c.gap_m))[0] + 1
        for part in np.split(np.arange(len(cols)), cut):
            pts = xy[part]
            first, last = int(cols[part[0]]), int(cols[part[-1]])
            if c.skip_edge and (first == 0 or last == len(near) - 1):
                continue
            depth = float(near[cols[part]].min())
            side = [near[i] for i in (first - 1, last + 1) if 0 <= i < len(near)]
            if side and min(side) < depth - c.gap_m:
                continue
            if float(np.hypot(*(pts[-1] - pts[0]))) > c.max_width_m:
                continue
            surface = pts.mean(axis=0)
            ray = surface - eye
            n = float(np.hypot(*ray))
            out.append(surface + (ray / n * c.body_m if n > 1e-6 else 0.0))
        return out

    def update(self, egomap: EgoMap, eye: np.ndarray, t: float) -> None:
        """Fold in the blobs of `egomap`'s last frame (call after each `EgoMap.update`)."""
        c = self.cfg
        self.tracks = [k for k in self.tracks if t - k.seen <= c.keep_s]
        free = list(range(len(self.tracks)))
        for centre in self.blobs(egomap, eye):
            best, dist = -1, c.gate_m
            for i in free:
                d = float(np.hypot(*(self.tracks[i].predict(t) - centre)))
                if d < dist:
                    best, dist = i, d
            if best < 0:
                track = Track(centre, t)
                track.history.append((t, centre))
                self.tracks.append(track)
                continue
            free.remove(best)
            track = self.tracks[best]
            track.xy, track.seen = centre, t
            track.history.append((t, centre))
            while track.history and t - track.history[0][0] > c.history_s:
                track.history.popleft()
            ts = np.array([h[0] for h in track.history])
            if ts[-1] - ts[0] >= c.min_span_s:
                ps = np.stack([h[1] for h in track.history])
                dt = ts - ts.mean()
                vel = (dt[:, None] * (ps - ps.mean(axis=0))).sum(0) / (dt @ dt)
                fit = ps.mean(axis=0) + dt[:, None] * vel[None]
                rms = float(np.sqrt(((ps - fit) ** 2).sum(1).mean()))
                # a blob whose centre jumps about (a partial view, two things merged) is not a
                # walker on a straight line: no velocity
                track.velocity = vel if rms <= c.max_rms_m else np.zeros(2)

    def movers(self) -> list[Track]:
        """Tracks walking at a person's speed (faster ones are artefacts of the blobs)."""
        c = self.cfg
        return [
            k for k in self.tracks if c.min_speed <= float(np.hypot(*k.velocity)) <= c.max_speed
        ]

    def clearance(self, trajs: np.ndarray, pose: np.ndarray, t: float) -> np.ndarray:
        """(N,) least distance of each robot-frame trajectory (N, H, ≥ 2: x, y[, yaw]) planned
        at `pose` and time t to the moving tracks' predictions over the horizon (inf without
        movers)."""
        c = self.cfg
        movers = self.movers()
        n = trajs.shape[0]
        if not movers:
            return np.full(n, np.inf)
        k = max(1, min(trajs.shape[1], round(c.horizon_s / c.waypoint_dt)))
        times = np.concatenate([[0.0], (np.arange(k) + 1) * c.waypoint_dt])  # (K+1,)
        cs, sn = np.cos(pose[2]), np.sin(pose[2])
        local = np.concatenate([np.zeros((n, 1, 2)), trajs[:, :k, :2]], axis=1)  # (N, K+1, 2)
        wx = pose[0] + cs * local[..., 0] - sn * local[..., 1]
        wy = pose[1] + sn * local[..., 0] + cs * local[..., 1]
        robot = np.stack([wx, wy], -1)  # (N, K+1, 2)
        walkers = np.stack([[m.predict(t + s) for s in times] for m in movers])  # (M, K+1, 2)
        d = np.linalg.norm(robot[:, None] - walkers[None], axis=-1)  # (N, M, K+1)
        return d.min(axis=(1, 2))  # type: ignore[no-any-return]

    def escapes(
        self, pose: np.ndarray, egomap: EgoMap | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Robot-frame escape trajectories (E, H, 3) — standing, and straight lines in
        `escape_headings` directions at `escape_speeds` — with their positions as the unicycle
        would drive them (E, H, 2: it turns in place first, at `turn_rate`), the ones that pass
        within `wall_m` of a seen wall or furniture (`egomap`'s kept layer) left out."""
        c = self.cfg
        h = c.horizon
        t = (np.arange(h) + 1) * c.waypoint_dt  # (H,)
        trajs = [np.zeros((h, 3))] if c.escape_stand else []
        driven = [np.zeros((h, 2))] if c.escape_stand else []
        for deg in c.escape_headings:
            th = np.radians(deg)
            d = np.array([np.cos(th), np.sin(th)])
            late = np.maximum(0.0, t - abs(th) / c.turn_rate)
            for v in c.escape_speeds:
                line = (v * t)[:, None] * d[None]
                trajs.append(np.concatenate([line, np.full((h, 1), th)], 1))
                driven.append((v * late)[:, None] * d[None])
        if not trajs:
            return np.zeros((0, h, 3), np.float32), np.zeros((0, h, 2))
        tr, dr = np.stack(trajs), np.stack(driven)
        if egomap is not None:
            cs, sn = np.cos(pose[2]), np.sin(pose[2])
            wx = pose[0] + cs * tr[..., 0] - sn * tr[..., 1]
            wy = pose[1] + sn * tr[..., 0] + cs * tr[..., 1]
            near = egomap.wall_distance(np.stack([wx, wy], -1).reshape(-1, 2)).reshape(wx.shape)
            ok = near.min(axis=1) >= c.wall_m
            tr, dr = tr[ok], dr[ok]
        return tr.astype(np.float32), dr

    def choose(
        self,
        executed: np.ndarray,
        trajs: np.ndarray,
        scores: np.ndarray | None,
        pose: np.ndarray,
        t: float,
        goal: np.ndarray,
        egomap: EgoMap | None = None,
    ) -> np.ndarray | None:
        """The robot-frame trajectory to run instead of `executed` (τ* as it would be executed),
        or None to keep τ*. `trajs`/`scores`: the flow's candidates (as they would be executed)
        and the critic's scores (None: no critic, as `select="random"`: every candidate is an
        option); `goal`: the planner's robot-frame point goal. When τ* passes
        within `danger_m` of a walker, the options are the unvetoed candidates and the escapes:
        of those that keep `danger_m`, the one that gets furthest towards the goal; when none
        does, the clearest one, if it gains `gain_m`."""
        c = self.cfg
        own = float(self.clearance(executed[None], pose, t)[0])
        if own >= c.danger_m:
            return None
        self.dangers += 1
        flow = trajs if scores is None else trajs[scores >= c.safe_threshold]
        esc, driven = self.escapes(pose, egomap)
        options = np.concatenate([flow, esc]) if len(esc) else flow
        if not len(options):
            return None
        clear = self.clearance(flow, pose, t)
        if len(esc):
            clear = np.concatenate([clear, self.clearance(driven, pose, t)])
        k = max(1, min(options.shape[1], round(c.horizon_s / c.waypoint_dt))) - 1
        ends = np.concatenate([flow[:, k, :2], driven[:, k]]) if len(esc) else flow[:, k, :2]
        n = float(np.hypot(*goal))
        progress = ends @ (goal / n) if n > 1e-6 else np.zeros(len(options))
        safe = clear >= c.danger_m
        if safe.any():
            best = int(np.argmax(np.where(safe, progress, -np.inf)))
        else:
            best = int(np.argmax(clear))
            if float(clear[best]) < own + c.gain_m:
                return None
        self.replaced += 1
        return np.asarray(options[best], np.float32)
