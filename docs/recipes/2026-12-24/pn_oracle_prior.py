"""python docs/recipes/2026-12-24/pn_oracle_prior.py N OFFSET OUT doors=open|closed [p=0.9] [cost=10] [block=P]

A privileged bound, not a method: what a PERFECT layout prior would be worth through the route
cost the learned one uses (`EgoMapConfig.layout_cost`). The shipped s1 (fast planner, own-map
route, stall recovery) on N val PointNav episodes from OFFSET, whose layout prior is replaced by
the scene's truth: probability p on the never-observed cells of the true walls and structure
(`Box.obj == -1`) and outside the building, 0 elsewhere. doors=open: the door gaps are open (the
prior knows where the doors are: a soft version of pn_fullmap.py part=walls). doors=closed: the
door gaps are drawn as wall too (the prior knows every wall line but not where its door is,
which is the most any prior of the layout's rules could know before the door is seen).
block=P (added 2026-12-24 04:10 UTC): the perfect prior as obstacles (`layout_block_p = P`; use
with cost=0) instead of a cost.
"""

import json
import sys
import time

import numpy as np
import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows
from sparkd.train.layout_prior import wall_label

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
opt = dict(a.split("=", 1) for a in sys.argv[4:])
doors, p_wall, cost = opt["doors"], float(opt.get("p", 0.9)), float(opt.get("cost", 10.0))
assert doors in ("open", "closed"), doors
last: dict[str, object] = {}
world_init = World.__init__


def init(self, *a, **k):  # type: ignore[no-untyped-def]
    world_init(self, *a, **k)
    last["scene"] = self.scene


class Oracle:
    def __init__(self, p: np.ndarray) -> None:
        self.p = p

    def wall_probability(self, occupied, known):  # type: ignore[no-untyped-def]
        return self.p.copy()


def reset(self, start_xy, goal_xy):  # type: ignore[no-untyped-def]
    reset_orig(self, start_xy, goal_xy)
    scene = last["scene"]
    gaps = []
    if doors == "closed":
        for d in scene.doors:
            if d.axis == "x":
                gaps.append((d.lo, d.at - 0.05, d.hi, d.at + 0.05))
            else:
                gaps.append((d.at - 0.05, d.lo, d.at + 0.05, d.hi))
    self._prior = Oracle((p_wall * wall_label(scene, self, gaps)).astype(np.float32))


World.__init__ = init  # type: ignore[method-assign]
reset_orig = EgoMap.reset
EgoMap.reset = reset  # type: ignore[method-assign]
planner = FlowPlanner.load(variant="fast")
route = EgoMapConfig(layout_cost=cost, layout_block_p=float(opt["block"]) if "block" in opt else None)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", "val", n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=route, recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split="val", offset=off, options={"oracle_prior": 1, **opt}, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
