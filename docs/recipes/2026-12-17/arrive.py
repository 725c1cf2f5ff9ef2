"""Per val episode: arrival time (first within 1 m of the goal), mean speed, path, for s1 and the expert."""

import json
import sys

import numpy as np
import torch

import sparkd.train.evaluate as ev
from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import run_pointnav

torch.set_num_threads(1)
n, off, who = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
planner = FlowPlanner.load(None, None) if who == "s1" else None
specs = make_episodes("pointnav", "val", n, seed_offset=off)
out = []
orig = ev._result
cap = {}


def grab(world):
    cap["tr"] = world.trace()
    return orig(world)


ev._result = grab
for i, spec in enumerate(specs):
    if who == "s1":
        r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    else:
        r = run_pointnav(spec, None, controller="expert")
    tr = cap["tr"]
    d = np.linalg.norm(tr.robot_xy - tr.goal, axis=1)
    hit = np.flatnonzero(d < 1.0)
    t_arr = float(hit[0] * tr.dt) if len(hit) else None
    sp = np.linalg.norm(np.diff(tr.robot_xy, axis=0), axis=1) / tr.dt
    row = dict(
        ep=off + i,
        success=bool(r.success),
        col=bool(r.collision),
        end=r.end_reason,
        t_arr=t_arr,
        budget=spec.max_steps * tr.dt,
        geo=float(spec.geodesic_m),
        path=float(tr.path_length),
        v=float(sp.mean()),
        moving_v=float(sp[sp > 0.1].mean()) if (sp > 0.1).any() else 0.0,
    )
    out.append(row)
    print(json.dumps(row), flush=True)
json.dump(out, open(f"/tmp/diag/arr_{who}_{off}.json", "w"))
