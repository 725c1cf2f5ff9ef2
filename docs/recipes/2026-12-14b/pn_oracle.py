"""python docs/recipes/2026-12-14b/pn_oracle.py RULE N OFFSET OUT   (VAL only: a diagnostic)

The shipped s1 loop (`run_pointnav` with the own-map route) with τ* chosen by the PRIVILEGED
safety value (the critic's training target) among the planner's own 16 candidates: RULE `filter`
= the shipped rule with perfect scores (veto < -1, then the planner's medoid), `argmax` = eq. 18
with perfect scores. Says how much a critic that matched its target would be worth.
"""

import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner, PlanResult
from sparkd.sim.episodes import make_episodes
from sparkd.train.data import candidate_values
from sparkd.train.evaluate import run_pointnav, summarize

torch.set_num_threads(1)
rule, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
planner = FlowPlanner.load()


def choose(world: Any, obs: Any, res: PlanResult, tick: int) -> np.ndarray:
    v = torch.as_tensor(candidate_values(world, res.candidates))
    c = torch.as_tensor(res.candidates)
    k = int(torch.argmax(v)) if rule == "argmax" else planner._filter_select(c, v)
    return res.candidates[k]


rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", "val", n, seed_offset=off)):
    # the map of the 2026-12-14 sessions (before the people fallback), as the logged figures
    r = run_pointnav(
        spec, planner, select="random", route=EgoMapConfig(people_fallback=False), on_plan=choose
    )
    rows.append(r)
    print(
        off + i,
        int(r.success),
        int(r.collision),
        round(r.geodesic_end, 2),
        r.end_reason,
        flush=True,
    )
res = summarize(rows)
res.update(rule=rule, oracle=True, split="val", offset=off, eval_s=round(time.monotonic() - t0, 1))
res["per_ep"] = [
    [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason, r.stuck_s]
    for r in rows
]
Path(out).write_text(json.dumps(res, indent=1))
print(json.dumps({k: v for k, v in res.items() if k != "per_ep"}), flush=True)
