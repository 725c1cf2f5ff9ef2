"""python docs/recipes/2026-12-22/pn_farmap.py N OFFSET OUT [far=M]

A privileged bound, not a method: the shipped `s1` (as pn_turn.py) whose own-map route is built
from depth seen to M m (default 10) instead of the camera's 5 m; the planner and the critic get
the usual 5 m depth. It says how much of s1's failures a map that sees further would remove
(e.g. from far-field walls read off the RGB image by the ground plane), before building one.
Without far=, the shipped s1 on the same episodes. Writes OUT.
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
from sparkd.sim.world import Observation, World
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
opt = dict(a.split("=", 1) for a in sys.argv[4:])
far = float(opt["far"]) if "far" in opt else None
route = EgoMapConfig() if far is None else EgoMapConfig(depth_max=far)
if far is not None:
    stash: dict[str, np.ndarray] = {}

    def observe(self):  # type: ignore[no-untyped-def]
        r = self.scene.renderer()
        near_max = r.depth_max
        r.depth_max = far
        try:
            rgb, depth = r.render(*self._camera())
        finally:
            r.depth_max = near_max
        stash["far"] = depth
        return Observation(rgb, np.minimum(depth, near_max), self.robot.pose.copy(), self.time)

    World.observe = observe  # type: ignore[method-assign]
    orig_update = EgoMap.update

    def update(self, depth, pose, stamp):  # type: ignore[no-untyped-def]
        d = stash.get("far")
        use = d if d is not None and d.shape == depth.shape and self.cfg.depth_max > 5.0 else depth
        return orig_update(self, use, pose, stamp)

    EgoMap.update = update  # type: ignore[method-assign]
planner = FlowPlanner.load()
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", "val", n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=route, recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split="val", offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
