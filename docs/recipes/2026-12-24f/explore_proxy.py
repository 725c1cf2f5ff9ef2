"""python docs/recipes/2026-12-24f/explore_proxy.py RULE N OFFSET OUT [SPLIT]

A fast screen of frontier rules for the seek front-end's search, meant for the TRAIN split only
(rules are screened here, then judged once in closed loop on val). No models: perfect
perception of the target (inside the ±45° cone, < 5 m, line of sight, as
docs/recipes/2026-12-18h/vln_seek_bound.py), a perfect stop (within 1 m of the goal once the
target was seen), and instead of the flow planner a follower that drives the own map's route at
0.5 m/s (the planner's usual speed). Contacts do not end the episode (people still occlude and
block). Until the target is seen, the `Explorer` with RULE picks the frontier:

* `shipped`: the shipped `Explorer` (nearest frontier along the map, + the stated direction);
* `hold`: the current frontier is kept at a re-pick unless another costs HOLD_M (2 m) less;
* `gain`: a frontier's cost is lowered by GAIN (0.5) m per metre of its cluster's length (its
  cells × 0.25 m), capped at GAIN_CAP_M (3 m): a wide opening into unknown space beats a gap;
* `hold_gain`: both.

Writes OUT (JSON rows: success, first-seen s or -1, end s) and prints a summary.
"""

import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy import ndimage

import sparkd.models.explorer as exm
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.sim.controllers import polyline_to_traj
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import stated_direction
from sparkd.sim.world import World, WorldSettings
from sparkd.train.data import _bearing, _line_of_sight, find_target

STATED_RAD = {"ahead": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "behind": math.pi}
ARRIVE_M = 1.0
SPEED = 0.5
HOLD_M = 2.0
GAIN = 0.5
GAIN_CAP_M = 3.0
PLAN_EVERY = 2


class RuleExplorer(exm.Explorer):
    def __init__(self, fov_deg: float, hold: bool, gain: bool) -> None:
        super().__init__(fov_deg)
        self.hold, self.gain = hold, gain

    def _pick(self, xy, head_world, yaw):  # type: ignore[no-untyped-def]
        m = self.map
        occ = m.occupancy
        known_free = (m._kept < 0) & ~occ
        unknown = (m._kept == 0) & (m._fading == 0)
        front = known_free & ndimage.binary_dilation(unknown)
        lab, n = ndimage.label(front, structure=np.ones((3, 3)))
        if n == 0:
            return None
        free = m._free(xy, m.cfg.inflate_m, occ)
        field = exm.geodesic_field(free, m._origin, m.cfg.resolution, xy)
        sizes = ndimage.sum(front, lab, np.arange(1, n + 1))
        cands = []
        for k in np.nonzero(sizes >= exm.MIN_CLUSTER)[0]:
            cells = lab == k + 1
            d = np.where(cells, field, np.inf)
            i = int(np.argmin(d))
            dist = float(d.flat[i])
            if not np.isfinite(dist) or dist < exm.MIN_DIST_M:
                continue
            r, c = np.unravel_index(i, d.shape)
            p = m._origin + (np.array([c, r]) + 0.5) * m.cfg.resolution
            cost = dist
            if head_world is not None:
                b = math.atan2(p[1] - xy[1], p[0] - xy[0]) - head_world
                cost += exm.HEAD_WEIGHT_M * abs((b + math.pi) % (2 * math.pi) - math.pi)
            if self.gain:
                cost -= min(GAIN * float(sizes[k]) * m.cfg.resolution, GAIN_CAP_M)
            cands.append((cost, p))
        if not cands:
            return None
        cost, best = min(cands, key=lambda x: x[0])
        if self.hold and self.frontier is not None:
            cur = [cc for cc, p in cands if float(np.hypot(*(p - self.frontier))) <= 1.0]
            if cur and min(cur) <= cost + HOLD_M:
                j = int(np.argmin([float(np.hypot(*(p - self.frontier))) for _, p in cands]))
                return cands[j][1]
        return best


def seen(world, target, half_fov):  # type: ignore[no-untyped-def]
    pose = world.pose
    b = _bearing(pose, target.center)
    dist = float(target.distance_to(pose[:2]))
    if abs(b) >= half_fov or dist >= 5.0:
        return False
    stop = float(np.linalg.norm(target.center - pose[:2])) - dist + 0.1
    return _line_of_sight(world.scene, pose[:2], np.asarray(target.center), stop)


def drive(pose, m: EgoMap | None, wp):  # type: ignore[no-untyped-def]
    """A trajectory along the map's route (0.5 m/s, 0.25 s points), else straight to `wp`."""
    route = m._route if m is not None else None
    xy = pose[:2]
    if route is not None and len(route) >= 2:
        i = int(np.argmin(np.hypot(*(route - xy).T)))
        pts = np.vstack([xy, route[i:]])
    else:
        pts = np.vstack([xy, wp])
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    want = SPEED * 0.25 * np.arange(1, 9)
    want = np.minimum(want, s[-1]) if s[-1] > 1e-6 else want * 0
    p = np.stack([np.interp(want, s, pts[:, 0]), np.interp(want, s, pts[:, 1])], axis=1)
    if s[-1] < 1e-6:  # turn on the spot
        p = xy + 0.01 * np.stack([np.cos(pose[2] + 0.5), np.sin(pose[2] + 0.5)])[None] * np.arange(1, 9)[:, None]
    return polyline_to_traj(pose, p)


def run(spec, rule: str):  # type: ignore[no-untyped-def]
    world = World(spec, WorldSettings(collision_ends_episode=False))
    target = find_target(spec, world.scene)
    half_fov = math.radians(world.settings.sim.fov_deg) / 2
    ex = (exm.Explorer(float(world.settings.sim.fov_deg)) if rule == "shipped"
          else RuleExplorer(float(world.settings.sim.fov_deg), "hold" in rule, "gain" in rule))
    ex.reset(world.pose[:2])
    d = stated_direction(spec.instruction or "")
    head = float(world.pose[2]) + STATED_RAD[d] if d is not None else None
    route, found, tick, traj = None, -1.0, 0, None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            obs = world.observe()
            dep = np.asarray(obs.depth, np.float32)
            ex.map.update(dep, world.pose, world.time)
            if route is None and seen(world, target, half_fov):
                route = EgoMap(EgoMapConfig())
                route.reset(world.pose[:2], world.goal)
                found = world.time
            if route is not None:
                route.update(dep, world.pose, world.time)
                if float(np.hypot(*(world.pose[:2] - world.goal))) < ARRIVE_M:
                    world.stop()
                    break
                wp = route.waypoint(world.pose)
                traj = drive(world.pose, route, wp)
            else:
                wp = ex.waypoint(world.pose, head)
                traj = drive(world.pose, ex.map if ex.frontier is not None else None, wp)
        world.step(traj)
        tick += 1
    ok = float(np.hypot(*(world.pose[:2] - world.goal))) < ARRIVE_M and found >= 0
    return int(ok), round(found, 1), round(world.time, 1)


if __name__ == "__main__":
    rule, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    split = sys.argv[5] if len(sys.argv) > 5 else "train"
    if rule not in ("shipped", "hold", "gain", "hold_gain"):
        raise SystemExit(f"unknown RULE {rule!r}")
    rows, t0 = {}, time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        rows[str(off + i)] = run(spec, rule)
        print(off + i, *rows[str(off + i)], f"{time.monotonic() - t0:.0f}s", flush=True)
        Path(out).write_text(json.dumps(dict(rule=rule, split=split, rows=rows)))
    sr = np.mean([r[0] for r in rows.values()])
    seen_share = np.mean([r[1] >= 0 for r in rows.values()])
    print(f"{rule}: success {100 * sr:.1f} %  seen {100 * seen_share:.1f} %  ({n} episodes)")
