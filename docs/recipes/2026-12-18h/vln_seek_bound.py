"""python docs/recipes/2026-12-18h/vln_seek_bound.py MODE N OFFSET OUT [SPLIT]

A bound for VLN in this world without layout knowledge: no VLM; **perfect perception** of the
target (the labels' sense, checked at every plan: inside the ±45° camera cone, < 5 m, line of
sight) and a **perfect stop** (the episode ends as soon as the robot is within 1 m of the goal
point, once the target has been seen). Until the target is seen, the shipped planner follows a
frontier search on the robot's own map (the 2026-12-18e `Explorer`: nearest frontier along the
map, `EgoMap` from the robot's own depth and pose; the map is not told the goal). Once seen, it
follows its own-map route to the goal point beside the object (what a perceived object gives).

MODE: `seek` (no heading cue), or `seek_hint` (the frontier cost adds 0.5 m per radian off the
direction the instruction states, if it states one, fixed in the world frame at the start pose:
information the instruction does carry). A diagnostic, not a method.

Writes OUT (JSON rows: success, collision, NE, end reason, seconds until first seen or -1).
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

_spec = importlib.util.spec_from_file_location(
    "vln_explore", "docs/recipes/2026-12-18e/vln_explore.py"
)
vx = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(vx)  # type: ignore[union-attr]
STATED_RAD = {"ahead": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "behind": math.pi}
ARRIVE_M = 1.0


def seen(world, target, half_fov: float) -> bool:  # type: ignore[no-untyped-def]
    pose = world.pose
    b = _bearing(pose, target.center)
    dist = float(target.distance_to(pose[:2]))
    if abs(b) >= half_fov or dist >= 5.0:
        return False
    stop = float(np.linalg.norm(target.center - pose[:2])) - dist + 0.1
    return _line_of_sight(world.scene, pose[:2], np.asarray(target.center), stop)


def run_seek(spec, planner, hint: bool):  # type: ignore[no-untyped-def]
    world = World(spec)
    target = find_target(spec, world.scene)
    half_fov = math.radians(world.settings.sim.fov_deg) / 2
    ex = vx.Explorer(float(world.settings.sim.fov_deg))
    ex.reset(world.pose[:2])
    head = None
    d = stated_direction(spec.instruction or "")
    if hint and d is not None:
        head = float(world.pose[2]) + STATED_RAD[d]
    route: EgoMap | None = None
    found_t = -1.0
    tick, traj = 0, None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            obs = world.observe()
            ex.map.update(np.asarray(obs.depth, np.float32), world.pose, world.time)
            if route is None and seen(world, target, half_fov):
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
            g = world_to_robot(world.pose, wp)
            traj = planner.plan(obs.rgb, obs.depth, PointGoal(g), seed=tick).traj
        world.step(traj)
        tick += 1
    return _result(world), found_t


if __name__ == "__main__":
    torch.set_num_threads(1)
    mode, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    split = sys.argv[5] if len(sys.argv) > 5 else "val"
    if mode not in ("seek", "seek_hint"):
        raise SystemExit(f"MODE must be seek or seek_hint, got {mode!r}")
    planner = FlowPlanner.load()
    rows, t0 = {}, time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        r, found = run_seek(spec, planner, hint=mode == "seek_hint")
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                              round(found, 1)]  # fmt: skip
        print(episode_line(off + i, r), "seen_at", round(found, 1), flush=True)
        cols = ["success", "collision", "NE (m)", "end_reason", "first_seen_s"]
        meta = dict(mode=mode, split=split, eval_s=round(time.monotonic() - t0, 1), columns=cols)
        Path(out).write_text(json.dumps(dict(**meta, rows=rows), indent=1))
