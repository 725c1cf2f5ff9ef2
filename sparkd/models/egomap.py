"""The robot's own map and a route waypoint for the point-goal planner.

The flow planner is reactive: it sees 5 m ahead in a 90° cone and nothing it has seen before, so
a point goal behind a wall pulls it into the wall's pocket and a multi-room episode times out.
`EgoMap` remembers what the robot's depth camera has shown (a log-odds occupancy grid in the
world frame, from the robot's own depth frames and poses — no privileged map), and `waypoint`
returns the point `lookahead_m` down the shortest route to the goal through that map, unknown
cells counting as free (optimistic), which the planner then gets as its point goal. The classic
global-planner / local-planner split of a robot navigation stack, with the learned planner local.

Depth is the 2.5D caster's perpendicular depth; a pixel is an obstacle when it is nearer than the
floor or ceiling plane its row would show. Each image column is one ray: cells it passes are seen
free, its nearest obstacle and `shadow_m` behind it (its body) are seen occupied. Two layers: what
reaches the ceiling or stays below a person's height (walls, furniture) is kept — a ray grazing a
wall barely lowers it; what is person-high fades within seconds unless seen again and is cleared
by any ray through it, so a crowd at a door reroutes the robot only while it is there; when the
people close every way (someone standing in the only door), the route is searched through the
kept layer alone (`people_fallback`) rather than given up for the straight goal. With
`stretch` the planner gets the waypoint's direction at the remaining route length, so the goal
distance it was trained with stays true. The route is searched again every `replan_every`
updates, when the robot leaves it or when a newly seen obstacle blocks it.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import ndimage

from sparkd.sim.geodesic import descend_path, geodesic_field, resample

if TYPE_CHECKING:
    from sparkd.models.layout_prior import LayoutPrior


@dataclass(frozen=True)
class EgoMapConfig:
    resolution: float = 0.1  # m per cell
    margin_m: float = 8.0  # map extent beyond the start-goal box
    fov_deg: float = 90.0
    camera_height: float = 1.0
    ceiling_height: float = 2.5
    depth_max: float = 5.0
    hit: float = 1.0  # log-odds added per observed obstacle
    miss: float = 0.5  # log-odds removed per observed free pass (people, furniture)
    wall_miss: float = 0.1  # the same for walls: a ray grazing a wall must not erase it
    clamp: tuple[float, float] = (-2.0, 3.0)
    wall_top_m: float = 2.2  # an obstacle reaching this high (or the image's top) is a wall
    person_min_m: float = 1.3  # one whose top lies in [this, wall_top_m) may be a person
    transient_decay_s: float = 4.0  # possible people fade unless seen again
    occupied: float = 0.5  # log-odds above which a cell blocks the route
    shadow_m: float = 0.4  # cells this far behind a seen surface count as its body
    inflate_m: float = 0.3  # robot radius + margin
    # when no route exists at `inflate_m` (a narrow door closed by the inflation of a noisy map),
    # search again at this inflation before falling back to the goal point; None = no retry
    fallback_inflate_m: float | None = None
    # when no route exists through both layers (a person standing in the only door), search again
    # through the kept layer alone before the inflation fallback: people move, walls do not
    people_fallback: bool = True
    lookahead_m: float = 2.5
    # the planner's goal: the waypoint's direction at the remaining route length (True), so the
    # goal-distance features it was trained on stay true, or the waypoint itself (False)
    stretch: bool = True
    replan_every: int = 5  # route recomputed every this many updates (and when blocked)
    # a straight-wall prior (0 = off): a kept-layer run at least `wall_prior_min_m` long along a
    # map axis is taken to go on for this many metres into never-observed cells either way, and
    # the route avoids those cells when it can (else it is searched without them), so unseen
    # stretches of a seen wall no longer read as openings
    wall_prior_m: float = 0.0
    wall_prior_min_m: float = 1.0
    # the learned layout prior (`sparkd.models.layout_prior`; 0 = off): a never-observed cell
    # the prior calls wall with probability p (spread by `inflate_m`) costs 1 + layout_cost * p
    # per metre to cross instead of 1, so the route prefers ways seen or expected open and still
    # crosses a predicted wall where it knows no other way
    layout_cost: float = 0.0
    # the same prior as obstacles (None = off): a never-observed cell the prior calls wall with
    # p >= layout_block_p blocks the route when a way round it exists, through both layers and
    # then the kept one; only when the prior leaves no way is the route searched without it. A
    # cost alone would always find a way (through a predicted wall or round the building's
    # outside) and never reach the people fallback
    layout_block_p: float | None = None
    layout_checkpoint: str | None = None  # None: the shipped prior
    # where the route's layout prior comes from: "learned" (the net above) or "wall_lines", a
    # rule for floor plans of full-span straight walls: a straight run at least
    # `wall_prior_min_m` long of wall-high cells (seen reaching `wall_top_m`: walls, not furniture
    # or people) is taken to go on along its axis through never-observed cells, until a cell the
    # robot has observed or `wall_lines_m` (p = WALL_LINE_P on those cells, 0 elsewhere)
    layout_source: str = "learned"
    wall_lines_m: float = 8.0


LAYOUT_SOURCES = ("learned", "wall_lines")
WALL_LINE_P = 0.9


@functools.lru_cache(maxsize=4)
def _layout_prior(path: str | None) -> LayoutPrior:
    from sparkd.models.layout_prior import LayoutPrior

    return LayoutPrior.load(path)


class EgoMap:
    """Occupancy from the robot's own depth and pose; `reset` per episode, then `update`/`waypoint`."""

    def __init__(self, cfg: EgoMapConfig | None = None) -> None:
        self.cfg = cfg or EgoMapConfig()
        c = self.cfg
        if c.layout_source not in LAYOUT_SOURCES:
            raise ValueError(f"layout_source {c.layout_source!r}: expected one of {LAYOUT_SOURCES}")
        self._layout_on = c.layout_cost > 0 or c.layout_block_p is not None
        learned = self._layout_on and c.layout_source == "learned"
        self._prior = _layout_prior(c.layout_checkpoint) if learned else None
        self._kept = np.zeros((1, 1), np.float32)  # walls and low furniture: kept
        self._tall = np.zeros((1, 1), np.float32)  # of them, wall-high ones (the wall lines)
        self._fading = np.zeros((1, 1), np.float32)  # person-high obstacles: fade
        self._lines: tuple[tuple[int, int, tuple[int, ...]], np.ndarray] | None = None
        self._stamp: float | None = None
        self._origin = np.zeros(2)
        self._goal = np.zeros(2)
        self._route: np.ndarray | None = None
        self._since_route = 0
        self.replans = 0
        self.unreachable = 0  # route searches that found no way (the direct goal is used)
        # the last frame's person-high columns: image column index and the world x, y of the
        # surface point the column's ray hit (what `sparkd.models.walkers` tracks)
        self.people_cols = np.zeros(0, np.int64)
        self.people_xy = np.zeros((0, 2))
        self.column_depth = np.zeros(0)  # (W,) the nearest obstacle's depth per column (inf: none)

    def reset(self, start_xy: np.ndarray, goal_xy: np.ndarray) -> None:
        c = self.cfg
        lo = np.minimum(start_xy, goal_xy) - c.margin_m
        hi = np.maximum(start_xy, goal_xy) + c.margin_m
        shape = np.ceil((hi - lo) / c.resolution).astype(int)
        self._origin = lo.astype(np.float64)
        self._goal = np.asarray(goal_xy, np.float64)
        self._kept = np.zeros((int(shape[1]), int(shape[0])), np.float32)
        self._fading = np.zeros_like(self._kept)
        self._tall = np.zeros_like(self._kept)
        self._stamp = None
        self._route = None
        self._since_route = 0

    def contains(self, xy: np.ndarray) -> bool:
        """Does the world point `xy` lie on the map's grid?"""
        return bool(self._cells(np.asarray(xy, np.float64)[None])[2][0])

    def set_goal(self, goal_xy: np.ndarray) -> None:
        """Route to `goal_xy` from now on (the map is kept; the route is searched again)."""
        self._goal = np.asarray(goal_xy, np.float64)
        self._route = None

    @property
    def occupancy(self) -> np.ndarray:
        """bool (H, W): cells the robot has seen occupied (either layer)."""
        return self.kept | self.fading

    @property
    def known(self) -> np.ndarray:
        """bool (H, W): cells any ray has reached (seen free or occupied, either layer)."""
        return (self._kept != 0) | (self._fading != 0)

    @property
    def origin(self) -> np.ndarray:
        """(2,) world x, y of cell (0, 0)'s lower-left corner."""
        return self._origin.copy()

    @property
    def kept(self) -> np.ndarray:
        """bool (H, W): occupied in the kept layer (walls, furniture)."""
        return self._kept > self.cfg.occupied

    @property
    def fading(self) -> np.ndarray:
        """bool (H, W): occupied in the fading layer (person-high obstacles)."""
        return self._fading > self.cfg.occupied

    def cell_centres(self, mask: np.ndarray) -> np.ndarray:
        """(N, 2) world x, y of the cells where `mask` (H, W) is True."""
        ys, xs = np.nonzero(mask)
        return self._origin + (np.stack([xs, ys], 1) + 0.5) * self.cfg.resolution

    def clear_line(self, a: np.ndarray, b: np.ndarray) -> bool:
        """True when no kept-layer cell (wall, furniture) lies on the segment a -> b (world xy);
        cells off the map count as clear."""
        a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
        n = max(int(np.ceil(np.hypot(*(b - a)) / (0.5 * self.cfg.resolution))), 1)
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        r, c, ok = self._cells(a[None] * (1 - t) + b[None] * t)
        return not bool(self.kept[r[ok], c[ok]].any())

    def wall_distance(self, xy: np.ndarray) -> np.ndarray:
        """(N,) m from world points xy (N, 2) to the nearest kept-layer cell (walls, furniture);
        inf without any, and for points off the map."""
        kept = self.kept
        out = np.full(len(xy), np.inf)
        if not kept.any():
            return out
        dist = ndimage.distance_transform_edt(~kept) * self.cfg.resolution
        r, col, ok = self._cells(np.asarray(xy, np.float64))
        out[ok] = dist[r[ok], col[ok]]
        return out

    def _cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        c = np.floor((xy - self._origin) / self.cfg.resolution).astype(np.int64)
        h, w = self._kept.shape
        ok = (c[:, 0] >= 0) & (c[:, 0] < w) & (c[:, 1] >= 0) & (c[:, 1] < h)
        return c[:, 1], c[:, 0], ok

    def update(self, depth: np.ndarray, pose: np.ndarray, stamp: float) -> None:
        """Fold one depth frame (H, W) m, seen from pose (x, y, yaw) at clock time `stamp` (s)."""
        c = self.cfg
        if self._stamp is not None and stamp > self._stamp:
            self._fading *= np.float32(np.exp(-(stamp - self._stamp) / c.transient_decay_s))
        self._stamp = stamp
        d = np.asarray(depth, np.float32)
        h, w = d.shape
        f = (w / 2) / np.tan(np.radians(c.fov_deg) / 2)
        u = (w / 2 - (np.arange(w) + 0.5)) / f  # > 0: left
        dv = (np.arange(h) + 0.5) - h / 2  # > 0: below the horizon
        with np.errstate(divide="ignore"):
            plane = np.where(
                dv > 0, c.camera_height * f / dv, (c.ceiling_height - c.camera_height) * f / -dv
            )
        plane = np.minimum(plane, c.depth_max)[:, None]  # (H, 1)
        obstacle = (d < 0.92 * plane) & (d < c.depth_max - 0.05)
        near = np.where(obstacle, d, np.inf).min(axis=0)  # (W,) nearest obstacle per column
        hit = np.isfinite(near)
        # how high the nearest obstacle reaches: its pixels are those within a band of its depth
        band = obstacle & (np.abs(d - near[None, :]) < 0.1 + 0.05 * near[None, :])
        z = c.camera_height - dv[:, None] * d / f  # (H, W) height of each pixel's surface
        top = np.where(band, z, -np.inf).max(axis=0)
        # the image's top row cuts a wall nearer than ~1.2 m, and a person nearer than ~0.7 m
        # (1.7 m tall); only past that can a cut-off obstacle be told to be a wall
        # static: walls and furniture too low to be a person; the rest may walk away
        tall = hit & ((top >= c.wall_top_m) | (band[0] & (near >= 0.75)))
        wall = tall | (hit & (top < c.person_min_m))
        reach = np.where(hit, near, c.depth_max - 0.5)  # forward distance seen free
        step = 0.5 * c.resolution
        n = int(np.ceil((c.depth_max + 0.5) / step))
        t = np.arange(n) * step  # forward samples
        cs, sn = np.cos(pose[2]), np.sin(pose[2])
        fwd = t[None, :] * np.ones((w, 1))
        free = fwd < (reach[:, None] - c.resolution)
        lat = fwd * u[:, None]
        wx = pose[0] + cs * fwd - sn * lat
        wy = pose[1] + sn * fwd + cs * lat
        seen_free = np.stack([wx[free], wy[free]], 1)
        self._add(seen_free, -c.miss, self._fading)
        self._add(seen_free, -c.wall_miss, self._kept)
        # the surface and the cells behind it (an obstacle has a body; without it, the unseen
        # inside of a desk or the wall behind it reads free and the route goes through)
        behind = np.arange(0.0, c.shadow_m + 1e-9, c.resolution)
        r = np.where(hit, near, 0.0)[:, None] + behind[None, :]  # (W, B) forward distances
        ex = pose[0] + cs * r - sn * r * u[:, None]
        ey = pose[1] + sn * r + cs * r * u[:, None]
        self._add(np.stack([ex[wall].ravel(), ey[wall].ravel()], 1), c.hit, self._kept)
        if c.layout_source == "wall_lines" and self._layout_on:
            self._add(seen_free, -c.wall_miss, self._tall)
            self._add(np.stack([ex[tall].ravel(), ey[tall].ravel()], 1), c.hit, self._tall)
        low = hit & ~wall
        self._add(np.stack([ex[low].ravel(), ey[low].ravel()], 1), c.hit, self._fading)
        self.people_cols = np.nonzero(low)[0]
        self.people_xy = np.stack([ex[low, 0], ey[low, 0]], 1)
        self.column_depth = near
        self._since_route += 1

    def _add(self, xy: np.ndarray, value: float, grid: np.ndarray) -> None:
        """Add `value` once to every cell of `grid` that points xy (N, 2) fall in."""
        if not len(xy):
            return
        r, col, ok = self._cells(xy)
        flat = np.unique(r[ok] * grid.shape[1] + col[ok])
        v = grid.reshape(-1)
        v[flat] = np.clip(v[flat] + value, *self.cfg.clamp)

    def _free(self, pose_xy: np.ndarray, inflate_m: float, occ: np.ndarray) -> np.ndarray:
        c = self.cfg
        if not occ.any():
            return np.ones_like(occ)
        clear = ndimage.distance_transform_edt(~occ) * c.resolution > inflate_m
        # the robot's own and the goal's surroundings stay passable (it stands there; the goal
        # may sit next to furniture closer than the inflation)
        k = max(1, round(inflate_m / c.resolution))
        for p in (pose_xy, self._goal):
            r, col, ok = self._cells(np.asarray(p, np.float64)[None])
            if ok[0]:
                win = np.s_[max(r[0] - k, 0) : r[0] + k + 1, max(col[0] - k, 0) : col[0] + k + 1]
                clear[win] |= ~occ[win]
        return clear

    @property
    def wall_extension(self) -> np.ndarray:
        """bool (H, W): never-observed cells on the continuation of a long straight kept run
        (the `wall_prior_m` prior); all False when the prior is off."""
        c = self.cfg
        out = np.zeros(self._kept.shape, bool)
        if c.wall_prior_m <= 0:
            return out
        kept = self.kept
        unknown = (self._kept == 0) & (self._fading == 0)
        n_min = max(2, round(c.wall_prior_min_m / c.resolution))
        n_ext = max(1, round(c.wall_prior_m / c.resolution))
        for shape in ((1, n_min), (n_min, 1)):  # runs along x, then along y
            runs = ndimage.binary_opening(kept, structure=np.ones(shape, bool))
            if runs.any():
                grow = (1, 2 * n_ext + 1) if shape[0] == 1 else (2 * n_ext + 1, 1)
                out |= ndimage.binary_dilation(runs, structure=np.ones(grow, bool))
        return out & unknown

    def route(self, pose_xy: np.ndarray) -> np.ndarray | None:
        """(P, 2) shortest route from pose_xy to the goal through the map, or None."""
        c = self.cfg
        tries = [(self.occupancy, c.inflate_m)]
        if c.wall_prior_m > 0:
            tries.insert(0, (self.occupancy | self.wall_extension, c.inflate_m))
        if c.people_fallback:
            tries.append((self.kept, c.inflate_m))
        if c.fallback_inflate_m is not None:
            tries.append((self.kept if c.people_fallback else self.occupancy, c.fallback_inflate_m))
        if c.layout_block_p is not None:
            block = self.layout_blocked()
            layers = [self.occupancy] + ([self.kept] if c.people_fallback else [])
            tries = [(occ | block, c.inflate_m) for occ in layers] + tries
        wall_p = self.layout_wall_probability() if c.layout_cost > 0 else None
        speed = None if wall_p is None else 1.0 / (1.0 + c.layout_cost * wall_p)
        for occ, inflate in tries:
            free = self._free(pose_xy, inflate, occ)
            field = geodesic_field(free, self._origin, c.resolution, self._goal, speed=speed)
            # the string is pulled only through cells the prior does not call wall
            sight = free if wall_p is None else free & (wall_p < 0.5)
            try:
                return descend_path(
                    field, sight, self._origin, c.resolution, pose_xy, self._goal, 0.25
                )
            except ValueError:
                continue
        return None

    def _layout_probability(self) -> np.ndarray | None:
        """float32 (H, W): the layout prior's raw P(wall), or None with the prior off."""
        if not self._layout_on:
            return None
        if self.cfg.layout_source == "wall_lines":
            return WALL_LINE_P * self.wall_lines.astype(np.float32)  # type: ignore[no-any-return]
        assert self._prior is not None
        return self._prior.wall_probability(self.kept, self.known)

    @property
    def wall_lines(self) -> np.ndarray:
        """bool (H, W): never-observed cells on the straight continuation of a wall-high run at
        least `wall_prior_min_m` long, up to `wall_lines_m` and no further than the first
        observed cell (the "wall_lines" layout source; wall-high cells are only mapped with it)."""
        c = self.cfg
        tall = self._tall > c.occupied
        unknown = ~self.known
        # the route and the frontier search ask several times per update: grown once per state
        key = (hash(np.packbits(tall).tobytes()), hash(np.packbits(unknown).tobytes()), tall.shape)
        if self._lines is not None and self._lines[0] == key:
            return self._lines[1]
        n_min = max(2, round(c.wall_prior_min_m / c.resolution))
        n_ext = max(1, round(c.wall_lines_m / c.resolution))
        out = np.zeros(tall.shape, bool)
        for axis in (1, 0):  # runs along x (columns), then along y (rows)
            shape = (1, n_min) if axis == 1 else (n_min, 1)
            runs = ndimage.binary_opening(tall, structure=np.ones(shape, bool))
            if not runs.any():
                continue
            for step in (1, -1):  # grown cell by cell through never-observed cells only
                grown = runs.copy()
                front = runs
                for _ in range(n_ext):
                    front = np.roll(front, step, axis=axis) & unknown & ~grown
                    if step == 1:
                        (front[:, 0] if axis == 1 else front[0])[...] = False
                    else:
                        (front[:, -1] if axis == 1 else front[-1])[...] = False
                    if not front.any():
                        break
                    grown |= front
                out |= grown & unknown
        out.flags.writeable = False  # shared by the callers of this state
        self._lines = (key, out)
        return out

    def layout_wall_probability(self) -> np.ndarray:
        """float32 (H, W): the layout prior's P(wall) on never-observed cells, spread over
        `inflate_m` as the route's obstacles are (0 on observed cells; all 0 without a prior)."""
        raw = self._layout_probability()
        if raw is None:
            return np.zeros(self._kept.shape, np.float32)
        p = raw.copy()
        p[self.known] = 0.0
        k = max(1, round(self.cfg.inflate_m / self.cfg.resolution))
        return ndimage.maximum_filter(p, size=2 * k + 1)  # type: ignore[no-any-return]

    def layout_blocked(self) -> np.ndarray:
        """bool (H, W): never-observed cells the layout prior calls wall with p >= `layout_block_p`
        (all False without a prior or with the block off)."""
        c = self.cfg
        raw = self._layout_probability()
        if raw is None or c.layout_block_p is None:
            return np.zeros(self._kept.shape, bool)
        return (raw >= c.layout_block_p) & ~self.known  # type: ignore[no-any-return]

    def waypoint(self, pose: np.ndarray) -> np.ndarray:
        """World (2,): the point `lookahead_m` along the route (the goal itself when nearer)."""
        c = self.cfg
        xy = np.asarray(pose[:2], np.float64)
        if (
            self._route is None
            or self._since_route >= c.replan_every
            or self._off_route(xy)
            or self._route_blocked()
        ):
            self._route = self.route(xy)
            self._since_route = 0
            self.replans += 1
            if self._route is None:
                self.unreachable += 1
        if self._route is None:
            return self._goal.copy()
        # the route point nearest the robot, then lookahead along the route from there
        route = self._route
        i = int(np.argmin(np.hypot(*(route - xy).T)))
        seg = np.hypot(*np.diff(route[i:], axis=0).T)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        k = min(i + int(np.searchsorted(s, c.lookahead_m)), len(route) - 1)
        wp = route[k].copy()
        if c.stretch:
            v = wp - xy
            n = float(np.hypot(*v))
            if n > 1e-6:
                wp = xy + v / n * max(n, float(s[-1]) + float(np.hypot(*(route[i] - xy))))
        return wp

    def route_ahead(self, pose: np.ndarray, spacing: float, n: int) -> np.ndarray | None:
        """World (n, 2): points every `spacing` m along the last searched route from the point
        nearest the robot (the last repeated past the goal); None when there is no route."""
        if self._route is None:
            return None
        route = self._route
        xy = np.asarray(pose[:2], np.float64)
        i = int(np.argmin(np.hypot(*(route - xy).T)))
        ahead = resample(np.vstack([xy[None], route[i:]]), spacing)[1:]
        if not len(ahead):
            ahead = route[-1:]
        idx = np.minimum(np.arange(n), len(ahead) - 1)
        return ahead[idx]

    def _route_blocked(self) -> bool:
        """True when a cell the cached route passes over has since been seen occupied."""
        assert self._route is not None
        pts = resample(self._route, 0.5 * self.cfg.resolution)
        r, col, ok = self._cells(pts)
        return bool(self.occupancy[r[ok], col[ok]].any())

    def _off_route(self, xy: np.ndarray) -> bool:
        assert self._route is not None
        return float(np.min(np.hypot(*(self._route - xy).T))) > 1.0
