"""python docs/recipes/2026-12-21/pixel_seek.py PERCEPT N OFFSET OUT [SPLIT] [MIN_PX]

The 2026-12-18h `seek_hint` bound (frontier search on the robot's own map, the instruction's
stated direction as a cue, the target's goal point once it is perceived, a perfect stop within
1 m of it), with the target's perception as one of:

* `geo`: the reasoning labels' geometric test (centre inside the ±45° cone, < 5 m, line of sight
  on the occupancy grid), as 2026-12-18h;
* `px`: what the camera shows: at least MIN_PX pixels (default 6) of the 64×64 frame belong to
  the target (`SceneRenderer.render_with_ids`), at any distance.

At every plan it also logs both tests side by side (pixel count, geometric answer, distance,
bearing) so the two definitions of "the target is visible" can be compared on the visited states.
A diagnostic, not a method: both perceptions are privileged.

Writes OUT (JSON: rows of success, collision, NE, end reason, first-seen s; and `states`: per
plan [episode, px, geo, dist, |bearing| deg, los]).
"""

import importlib.util
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner, PointGoal
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import stated_direction
from sparkd.sim.robot import world_to_robot
from sparkd.sim.world import World
from sparkd.train.data import _bearing, _line_of_sight, find_target
from sparkd.train.evaluate import PLAN_EVERY, _result, episode_line

_spec = importlib.util.spec_from_file_location("vx", "docs/recipes/2026-12-18e/vln_explore.py")
vx = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(vx)  # type: ignore[union-attr]
STATED_RAD = {"ahead": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "behind": math.pi}
ARRIVE_M = 1.0


def target_pixels(world, index: int) -> int:  # type: ignore[no-untyped-def]
    return int((world.surface_ids() == index).sum())


def geo_test(world, target, half_fov: float) -> tuple[bool, float, float, bool]:  # type: ignore[no-untyped-def]
    pose = world.pose
    b = _bearing(pose, target.center)
    dist = float(target.distance_to(pose[:2]))
    stop = float(np.linalg.norm(target.center - pose[:2])) - dist + 0.1
    los = _line_of_sight(world.scene, pose[:2], np.asarray(target.center), stop)
    return abs(b) < half_fov and dist < 5.0 and los, dist, math.degrees(abs(b)), los


def run(spec, planner, percept: str, min_px: int, ep: int, states: list):  # type: ignore[no-untyped-def]
    world = World(spec)
    target = find_target(spec, world.scene)
    index = world.scene.objects.index(target)
    half_fov = math.radians(world.settings.sim.fov_deg) / 2
    ex = vx.Explorer(float(world.settings.sim.fov_deg))
    ex.reset(world.pose[:2])
    d = stated_direction(spec.instruction or "")
    head = float(world.pose[2]) + STATED_RAD[d] if d is not None else None
    route: EgoMap | None = None
    found_t, tick, traj = -1.0, 0, None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            obs = world.observe()
            ex.map.update(np.asarray(obs.depth, np.float32), world.pose, world.time)
            px = target_pixels(world, index)
            geo, dist, bdeg, los = geo_test(world, target, half_fov)
            states.append([ep, px, int(geo), round(dist, 2), round(bdeg, 1), int(los)])
            if route is None and (geo if percept == "geo" else px >= min_px):
                route = EgoMap(EgoMapConfig())
                route.reset(world.pose[:2], world.goal)
                found_t = world.time
            if route is not None:
                route.update(np.asarray(obs.depth, np.float32), world.pose, world.time)
                if float(np.hypot(*(world.pose[:2] - world.goal))) < ARRIVE_M:
                    world.stop()
                    break
                wp = route.waypoint(world.pose)
            else:
                wp = ex.waypoint(world.pose, head)
            traj = planner.plan(
                obs.rgb, obs.depth, PointGoal(world_to_robot(world.pose, wp)), seed=tick
            ).traj
        world.step(traj)
        tick += 1
    return _result(world), found_t


if __name__ == "__main__":
    torch.set_num_threads(1)
    percept, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    split = sys.argv[5] if len(sys.argv) > 5 else "val"
    min_px = int(sys.argv[6]) if len(sys.argv) > 6 else 6
    if percept not in ("geo", "px"):
        raise SystemExit(f"PERCEPT must be geo or px, got {percept!r}")
    planner = FlowPlanner.load()
    rows, states, t0 = {}, [], time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        r, found = run(spec, planner, percept, min_px, off + i, states)
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                              round(found, 1)]  # fmt: skip
        print(
            episode_line(off + i, r),
            "seen_at",
            round(found, 1),
            f"({time.monotonic() - t0:.0f} s)",
            flush=True,
        )
        cols = ["success", "collision", "NE (m)", "end_reason", "first_seen_s"]
        meta = dict(percept=percept, min_px=min_px, split=split, eval_s=round(time.monotonic() - t0, 1),
                    columns=cols, state_columns=["episode", "px", "geo", "dist", "abs_bearing_deg", "los"])  # fmt: skip
        Path(out).write_text(json.dumps(dict(**meta, rows=rows, states=states)))
