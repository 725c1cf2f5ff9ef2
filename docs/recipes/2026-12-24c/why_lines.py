"""python docs/recipes/2026-12-24c/why_lines.py N OFFSET OUT

A diagnostic (nothing is chosen on it) of the route_memory + wall_lines arm: VLN `stream` with
the seek front-end and both options on, over val episodes already used (1760..), counting per
episode:

* picks: frontier picks, and of them `changed`, those the lines moved (the same state picked
  again with the lines left out of the frontier test and distances moved it by > 0.5 m);
* steps: front-end steps, `est_steps` with a target estimate, and of them `route_steps` with the
  waypoint from the estimate's route (not the estimate itself), `memory_differs` where the
  copied map's waypoint is > 0.5 m from an empty map's, as the shipped seeker would have had it
  (a second, empty map fed the same frames since the estimate appeared).

Writes OUT (JSON, per episode [success, end_reason, picks, changed, steps, est_steps,
route_steps, memory_differs]) and prints the sums.
"""

import json
import sys
from pathlib import Path

import numpy as np
import torch

import sparkd.models.explorer as ex
import sparkd.models.seeker as sm
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import run_vln

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
count: dict[str, int] = {}
_pick = ex.Explorer._pick


def pick(self, xy, head, yaw):  # type: ignore[no-untyped-def]
    p = _pick(self, xy, head, yaw)
    self.wall_lines = False
    q = _pick(self, xy, head, yaw)
    self.wall_lines = True
    count["picks"] += 1
    moved = (p is None) != (q is None) or (p is not None and float(np.hypot(*(p - q))) > 0.5)
    count["changed"] += int(moved)
    return p


ex.Explorer._pick = pick  # type: ignore[method-assign]


class Seeker(sm.Seeker):
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **({"route_memory": True, "wall_lines": True} | k))
        self.empty: EgoMap | None = None

    def _decide(self, pose, depth, t):  # type: ignore[no-untyped-def]
        had = self.route
        super()._decide(pose, depth, t)
        count["steps"] += 1
        if self.route is None or self.est is None:
            self.empty = None
            return
        count["est_steps"] += 1
        if self.route is not had or self.empty is None:
            self.empty = EgoMap(EgoMapConfig())
            self.empty.reset(pose[:2], self.est)
        self.empty.set_goal(self.est) if float(np.hypot(*(self.empty._goal - self.est))) > 1e-6 else None
        self.empty.update(depth, pose, t)
        wp_empty = self.empty.waypoint(pose)
        if not np.allclose(self.wp, self.est):
            count["route_steps"] += 1
            count["memory_differs"] += int(float(np.hypot(*(self.wp - wp_empty))) > 0.5)


sm.Seeker = Seeker  # type: ignore[misc]
reasoner, planner = VlmReasoner.load(), FlowPlanner.load(variant="fast")
bridge, det = LatentBridge.load(str(asset_dir("bridge_label"))), TargetDetector.load(None)
keys = ["picks", "changed", "steps", "est_steps", "route_steps", "memory_differs"]
rows = {}
for i, spec in enumerate(make_episodes("vln", "val", n, seed_offset=off)):
    count.update(dict.fromkeys(keys, 0))
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=det)
    rows[str(off + i)] = [int(r.success), r.end_reason] + [count[k] for k in keys]
    print(off + i, rows[str(off + i)], flush=True)
    out.write_text(json.dumps(dict(columns=["success", "end_reason", *keys], rows=rows)))
tot = np.array([v[2:] for v in rows.values()]).sum(0)
print(dict(zip(keys, tot.tolist())))
