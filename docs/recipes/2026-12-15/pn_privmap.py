"""python docs/recipes/2026-12-15/pn_privmap.py N OFFSET OUT [SPLIT]

Diagnostic bound, not a method: the shipped s1 (own-map route, stall recovery, people fallback,
critic veto; in-process `run_pointnav`, idealized) whose map starts with the scene's true
walls and furniture painted into its kept layer (privileged), so the route never explores a dead
end. The gap between this and the shipped s1 on the same VAL episodes is what exploration
costs; what it still fails is the local planner's (contacts, slow driving). Writes per-episode
[success, collision, NE, end_reason, stuck_s] like `pn_eval.py`.
"""

import json
import sys
import time

import torch

import sparkd.train.evaluate as ev
from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World

sys.path.insert(0, "docs/recipes/2026-12-15")
import pn_privmap_map as painted  # noqa: E402

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
split = sys.argv[4] if len(sys.argv) > 4 else "val"
ev.EgoMap = painted.PaintedMap  # type: ignore[misc]
planner = FlowPlanner.load()
specs = make_episodes("pointnav", split, n, seed_offset=off)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(specs):
    painted.scene_now[:] = [World(spec).scene]
    r = ev.run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(ev.episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(ev.save_rows(out, rows, **meta)), flush=True)
