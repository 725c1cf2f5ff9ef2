"""Frontier exploration on the robot's own map, biased toward a stated direction.

The map (`EgoMap`, from the robot's own depth and pose) knows nothing of the episode's goal. The
explorer routes to the frontier (known free cell next to unknown space) that is nearest along the
map, plus `HEAD_WEIGHT_M` metres per radian off the instruction's stated direction when it has
one. It re-picks every `REPICK_EVERY` calls, and sooner once the frontier is reached or explored;
with nothing left to explore it turns to look behind. Constants as in the 2026-12-18e recipe
(`docs/recipes/2026-12-18e/vln_explore.py`), whose measured figures this module reproduces.

Opt-in costs (all off by default): the robot's heading (`turn_weight_m`), the distance from the
start (`away_weight`), a caller's hook (`frontier_cost`), the wall lines (`wall_lines`), a bonus
for a frontier's length (`gain`, capped at `GAIN_CAP_M`) and a hold on the current frontier at a
re-pick (`hold_m`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy import ndimage

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.sim.geodesic import geodesic_field

HEAD_WEIGHT_M = 0.5  # frontier cost: metres of route per radian off the stated direction
REPICK_EVERY = 30  # calls (3 s at 10 Hz); sooner when the frontier is reached or explored
MIN_CLUSTER = 3  # frontier cells
MIN_DIST_M = 1.0  # frontiers nearer than this along the map are not picked
WALL_COST = 10.0  # `wall_lines`: the route's cost factor on predicted wall cells (as s1's val arms)
GAIN_CAP_M = 3.0  # `gain`: a frontier's length earns at most this many metres off its cost
GOAL_MIN_M = 3.0  # the waypoint is put at least this far along its direction (the planner slows
# down for a near goal, and a frontier is a place to pass, not to stop at)


class Explorer:
    """Frontier waypoints on the robot's own map (`self.map`, updated by the caller)."""

    def __init__(
        self,
        fov_deg: float,
        turn_weight_m: float = 0.0,
        away_weight: float = 0.0,
        frontier_cost: Callable[[np.ndarray], float] | None = None,
        wall_lines: bool = False,
        gain: float = 0.0,
        hold_m: float = 0.0,
    ) -> None:
        """`turn_weight_m`: frontier cost, metres per radian between the robot's heading and the
        frontier's bearing (0: the robot's heading does not count); `away_weight`: a frontier
        costs this many metres less per metre it lies from the episode's start (in [0, 1): the
        target is rarely in the start's room); `frontier_cost`: metres added to a frontier's
        cost from its world xy (e.g. its distance to a room of the named kind; None: nothing);
        `wall_lines`: the map predicts unseen stretches of seen straight walls (`EgoMapConfig`'s
        "wall_lines" layout source, as obstacles and as a route cost); a frontier whose only
        unknown neighbours are such cells is not one, and frontier distances go round them when
        a way round exists; `gain`: a frontier costs this many metres less per metre of its
        cluster's length (at most `GAIN_CAP_M`): a wide opening into unknown space before a gap
        behind furniture; `hold_m`: at a re-pick the current frontier is kept unless another
        costs this many metres less (0: the cheapest is taken each time)."""
        if turn_weight_m < 0.0:
            raise ValueError(f"turn_weight_m must be >= 0, got {turn_weight_m}")
        if not 0.0 <= away_weight < 1.0:
            raise ValueError(f"away_weight must be in [0, 1), got {away_weight}")
        if gain < 0.0:
            raise ValueError(f"gain must be >= 0, got {gain}")
        if hold_m < 0.0:
            raise ValueError(f"hold_m must be >= 0, got {hold_m}")
        self.gain = gain
        self.hold_m = hold_m
        self.turn_weight_m = turn_weight_m
        self.away_weight = away_weight
        self.frontier_cost = frontier_cost
        self.start = np.zeros(2)
        self.wall_lines = wall_lines
        lines = {"layout_source": "wall_lines", "layout_block_p": 0.5, "layout_cost": WALL_COST}
        self.map = EgoMap(
            EgoMapConfig(fov_deg=fov_deg, margin_m=16.0, **(lines if wall_lines else {}))
        )
        self.frontier: np.ndarray | None = None
        self.since = 0
        self.picks = 0

    def reset(self, xy: np.ndarray) -> None:
        self.map.reset(xy, xy)
        self.frontier, self.since = None, 0
        self.start = np.asarray(xy, np.float64).copy()

    def waypoint(self, pose: np.ndarray, head_world: float | None) -> np.ndarray:
        """The next world xy to head for from `pose`; `head_world` the stated direction (rad)."""
        xy = np.asarray(pose[:2], np.float64)
        self.since += 1
        if (
            self.frontier is None
            or self.since >= REPICK_EVERY
            or float(np.hypot(*(self.frontier - xy))) < 1.5
            or self._explored()
        ):
            new = self._pick(xy, head_world, float(pose[2]))
            self.since = 0
            if new is None:  # nothing left to explore nearby: turn to look behind
                self.frontier = None
                return xy + GOAL_MIN_M * np.array(
                    [math.cos(pose[2] + 2.0), math.sin(pose[2] + 2.0)]
                )
            if self.frontier is None or float(np.hypot(*(new - self.frontier))) > 0.5:
                self.map.set_goal(new)
                self.picks += 1
            self.frontier = new
        wp = self.map.waypoint(pose)
        v = wp - xy
        d = float(np.hypot(*v))
        return xy + v / d * max(d, GOAL_MIN_M) if d > 1e-6 else wp

    def _explored(self) -> bool:
        """True when no unknown cell is left within 0.5 m of the current frontier."""
        assert self.frontier is not None
        m = self.map
        r, c, ok = m._cells(self.frontier[None])
        if not ok[0]:
            return True
        k = 5
        win = np.s_[max(r[0] - k, 0) : r[0] + k + 1, max(c[0] - k, 0) : c[0] + k + 1]
        return not bool(((m._kept[win] == 0) & (m._fading[win] == 0)).any())

    def _pick(self, xy: np.ndarray, head_world: float | None, yaw: float) -> np.ndarray | None:
        m = self.map
        occ = m.occupancy
        known_free = (m._kept < 0) & ~occ
        unknown = (m._kept == 0) & (m._fading == 0)
        lines = m.layout_blocked() if self.wall_lines else None
        if lines is not None:
            unknown &= ~lines
        front = known_free & ndimage.binary_dilation(unknown)
        lab, n = ndimage.label(front, structure=np.ones((3, 3)))
        if n == 0:
            return None
        free = m._free(xy, m.cfg.inflate_m, occ)
        field = geodesic_field(free, m._origin, m.cfg.resolution, xy)
        if lines is not None and lines.any():
            round_lines = geodesic_field(free & ~lines, m._origin, m.cfg.resolution, xy)
            # where the lines cut a frontier off, its distance through them is kept
            field = np.where(np.isfinite(round_lines), round_lines, field)
        cands: list[tuple[float, np.ndarray]] = []
        sizes = ndimage.sum(front, lab, np.arange(1, n + 1))
        for k in np.nonzero(sizes >= MIN_CLUSTER)[0]:
            cells = lab == k + 1
            d = np.where(cells, field, np.inf)
            i = int(np.argmin(d))
            dist = float(d.flat[i])
            if not np.isfinite(dist) or dist < MIN_DIST_M:
                continue
            r, c = np.unravel_index(i, d.shape)
            p = m._origin + (np.array([c, r]) + 0.5) * m.cfg.resolution
            cost = dist
            if head_world is not None:
                b = math.atan2(p[1] - xy[1], p[0] - xy[0]) - head_world
                cost += HEAD_WEIGHT_M * abs((b + math.pi) % (2 * math.pi) - math.pi)
            if self.away_weight > 0.0:
                cost -= self.away_weight * float(np.hypot(*(p - self.start)))
            if self.turn_weight_m > 0.0:
                b = math.atan2(p[1] - xy[1], p[0] - xy[0]) - yaw
                cost += self.turn_weight_m * abs((b + math.pi) % (2 * math.pi) - math.pi)
            if self.frontier_cost is not None:
                cost += float(self.frontier_cost(p))
            if self.gain > 0.0:
                cost -= min(self.gain * float(sizes[k]) * m.cfg.resolution, GAIN_CAP_M)
            cands.append((cost, p))
        if not cands:
            return None
        best_cost, best = min(cands, key=lambda cp: cp[0])
        if self.hold_m > 0.0 and self.frontier is not None:
            gap = [float(np.hypot(*(p - self.frontier))) for _, p in cands]
            j = int(np.argmin(gap))
            if gap[j] <= 1.0 and cands[j][0] <= best_cost + self.hold_m:
                return cands[j][1]  # the current frontier (where it lies now) is kept
        return best
