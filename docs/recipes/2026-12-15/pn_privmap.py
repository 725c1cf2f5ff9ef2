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
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
split = sys.argv[4] if len(sys.argv) > 4 else "val"
scene_now: list = []


class PaintedMap(EgoMap):
    def reset(self, start_xy, goal_xy):  # type: ignore[no-untyped-def]
        super().reset(start_xy, goal_xy)
        sc = scene_now[0]
        ys, xs = (sc.occupancy).nonzero()
        pts = sc.origin + (__import__("numpy").stack([xs, ys], 1) + 0.5) * sc.resolution
        self._add(pts, 3.0, self._kept)


ev.EgoMap = PaintedMap  # type: ignore[misc]
planner = FlowPlanner.load()
specs = make_episodes("pointnav", split, n, seed_offset=off)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(specs):
    scene_now[:] = [World(spec).scene]
    r = ev.run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(ev.episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(ev.save_rows(out, rows, **meta)), flush=True)
