"""python docs/recipes/2026-12-14/pointnav_route.py MODE N OFFSET OUT [SPLIT]

In-process PointNav closed loop (`sparkd.train.evaluate.run_pointnav`, idealized) of the shipped
planner + critic. MODE: `route` (s1: waypoint on the robot's own-map route, EgoMapConfig
defaults), `route_random` (the same, τ* a random candidate), `direct` (goal point straight, the
s1 of 2026-12-13), `pathfollower` (privileged oracle). SPLIT defaults to val; test only for the
one-shot measurement. Writes per-episode [success, collision, NE, end_reason, stuck_s].
"""

import json
import sys
import time

import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
mode, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
split = sys.argv[5] if len(sys.argv) > 5 else "val"
planner = FlowPlanner.load()
specs = make_episodes("pointnav", split, n, seed_offset=off)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(specs):
    if mode == "pathfollower":
        r = run_pointnav(spec, None, controller="pathfollower")
    else:
        # the map of 2026-12-14 (before the people fallback), as the committed test files
        route = EgoMapConfig(people_fallback=False) if mode.startswith("route") else None
        select = "random" if mode.endswith("random") else "critic"
        r = run_pointnav(spec, planner, select=select, route=route)
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(mode=mode, split=split, offset=off, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
