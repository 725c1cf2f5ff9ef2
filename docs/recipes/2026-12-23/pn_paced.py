"""python docs/recipes/2026-12-23/pn_paced.py N OFFSET OUT [SPLIT] [paced=1] [wall=M] [variant=fast]

The shipped `s1` (in-process `run_pointnav`: own-map route, stall recovery, critic veto + planner
medoid, pace 1.3 as shipped, idealized) on N PointNav episodes from OFFSET. With paced=1 the critic
scores the candidates retimed by the pace, as they will be executed
(`PlannerConfig.score_paced`), instead of at the flow's own timing. SPLIT defaults to val; test
only for the one-shot measurement after the choice. wall=M: the own map's straight-wall
prior (`EgoMapConfig.wall_prior_m`, seen wall runs ≥ 1 m taken to go on M m into unseen cells).
variant=fast: the shipped fast planner (`planner.variant: fast`) in place of the default one. Writes OUT (per-episode rows + summary).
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
planner = FlowPlanner.load(variant=opt.get("variant", "default"))
if "paced" in opt:
    planner.score_paced = opt["paced"] == "1"
route = EgoMapConfig(wall_prior_m=float(opt.get("wall", 0.0)))
print(f"wall_prior_m={route.wall_prior_m}", flush=True)
print(f"score_paced={planner.score_paced} point_pace={planner.point_pace}", flush=True)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=route, recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
