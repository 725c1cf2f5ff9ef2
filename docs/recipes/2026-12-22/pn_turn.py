"""python docs/recipes/2026-12-22/pn_turn.py N OFFSET OUT [SPLIT] [turn=ON_DEG,OFF_DEG]

The shipped `s1` (in-process `run_pointnav`: own-map route, stall recovery, critic veto + planner
medoid, pace as shipped, idealized) on N PointNav episodes from OFFSET, with or without the
rotation shim (`sparkd.models.recovery.RouteTurn`; turn=1 = its defaults). SPLIT defaults to val;
test only for one-shot measurements. Writes OUT (per-episode rows + summary).
"""

import json
import math
import sys
import time

import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig, TurnConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rest = sys.argv[4:]
split = rest.pop(0) if rest and "=" not in rest[0] else "val"
opt = dict(a.split("=", 1) for a in rest)
turn = None
if "turn" in opt:
    vals = [math.radians(float(v)) for v in opt["turn"].split(",")] if opt["turn"] != "1" else []
    turn = TurnConfig(*vals)
planner = FlowPlanner.load()
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), turn=turn)
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
