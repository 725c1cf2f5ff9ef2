"""python docs/recipes/2026-12-24/pn_layout.py N OFFSET OUT [SPLIT] [layout=COST] [block=P] [ckpt=DIR] [source=S]

The shipped `s1` (in-process `run_pointnav` with the fast planner: own-map route, stall recovery,
critic veto + planner medoid, idealized) on N PointNav episodes from OFFSET, with the learned
layout prior's route cost `EgoMapConfig.layout_cost = COST` (0, the default: off) from the
checkpoint DIR (default: the shipped `sparkd/assets/layout_prior`). block=P (added 2026-12-24 04:10 UTC): the prior as obstacles instead,
`EgoMapConfig.layout_block_p = P` (never-observed cells with p >= P block the route when a way
round them exists). source=wall_lines (added 2026-12-24 04:22 UTC): the prior is
the wall-lines rule (`EgoMapConfig.layout_source`) instead of the learned net. SPLIT defaults to val; test
only for the one-shot measurement after the choice. Writes OUT (per-episode rows + summary).
"""

import json
import sys
import time

import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rest = sys.argv[4:]
split = rest.pop(0) if rest and "=" not in rest[0] else "val"
opt = dict(a.split("=", 1) for a in rest)
planner = FlowPlanner.load(variant="fast")
block = float(opt["block"]) if "block" in opt else None
route = EgoMapConfig(
    layout_cost=float(opt.get("layout", 0.0)),
    layout_block_p=block,
    layout_checkpoint=opt.get("ckpt"),
    layout_source=opt.get("source", "learned"),
)
print(
    f"layout_cost={route.layout_cost} layout_block_p={route.layout_block_p} "
    f"layout_source={route.layout_source} "
    f"layout_checkpoint={route.layout_checkpoint}",
    flush=True,
)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=route, recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
