"""python docs/recipes/2026-12-17/pn_eval.py N OFFSET OUT [SPLIT] [planner=PATH] [nc=K] [steps=J]

The shipped `s1` (own-map route, stall recovery, people fallback, critic veto + planner medoid;
in-process `run_pointnav`, idealized) on N PointNav episodes of SPLIT (default val) from seed
offset OFFSET, with the planner checkpoint PATH instead of the shipped one (a motion-aware
planner gets the previous depth frame and odometry the loop already keeps for the critic).
nc / steps: flow candidates and Euler steps per plan instead of 16 / 5 (a cheaper planner).
Writes the per-episode file OUT (`save_rows`); test only for one-shot measurements.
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
planner = FlowPlanner.load(opt.get("planner") or None)
if "nc" in opt or "steps" in opt:
    base_plan = planner.plan
    kw = {"n_candidates": int(opt.get("nc", 16)), "steps": int(opt.get("steps", 5))}
    planner.plan = lambda *a, **k: base_plan(*a, **{**k, **kw})  # type: ignore[method-assign]
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
