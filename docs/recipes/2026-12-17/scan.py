"""Shipped s1 on val with a look-around at the start: turn in place `deg` degrees before moving."""

import json
import math
import sys
import time

import numpy as np
import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
opt = dict(a.split("=", 1) for a in sys.argv[4:])
deg = float(opt.get("deg", 270))
split = opt.get("split", "val")
planner = FlowPlanner.load(None, None)
specs = make_episodes("pointnav", split, n, seed_offset=off)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(specs):
    st = dict(turned=0.0, last=None, done=deg <= 0)

    def hook(world, obs, res, tick, st=st):
        if st["done"]:
            return None
        yaw = float(world.pose[2])
        if st["last"] is not None:
            st["turned"] += abs((yaw - st["last"] + math.pi) % (2 * math.pi) - math.pi)
        st["last"] = yaw
        left = math.radians(deg) - st["turned"]
        if left <= 0.05:
            st["done"] = True
            return None
        tr = np.zeros((12, 3), np.float32)
        tr[:, 2] = min(1.5, left)
        return tr

    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=hook)
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
print(
    json.dumps(
        save_rows(
            out, rows, split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1)
        )
    ),
    flush=True,
)
