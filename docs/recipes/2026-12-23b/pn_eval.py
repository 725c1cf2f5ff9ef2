"""python docs/recipes/2026-12-23b/pn_eval.py N OFFSET OUT [SPLIT] [variant=fast] [select=random]

The shipped `s1` stack (in-process `run_pointnav`: own-map route, stall recovery, critic veto +
planner medoid, pace 1.3, idealized) on N PointNav episodes from OFFSET, with the shipped planner
`variant` (default / fast) and τ* chosen by `select` (critic, as shipped, or random: the
critic ablation). SPLIT defaults to val; test only for the one-shot measurement after a choice.
Writes OUT (per-episode rows + summary, the format of docs/recipes/2026-12-14/paired_test.py).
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
if set(opt) - {"variant", "select"}:
    raise SystemExit(f"unknown options {sorted(set(opt) - {'variant', 'select'})}")
planner = FlowPlanner.load(variant=opt.get("variant", "default"))
select = opt.get("select", "critic")
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, planner, select=select, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
