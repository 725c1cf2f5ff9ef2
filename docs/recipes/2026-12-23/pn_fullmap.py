"""python docs/recipes/2026-12-23/pn_fullmap.py N OFFSET OUT [variant=fast] [part=walls|outside]

A privileged bound, not a method: the shipped `s1` (as pn_paced.py without paced=) whose own map
starts with the scene's true static occupancy (walls and furniture, in the kept layer at the
clamp's maximum) instead of empty, so its route is the true shortest route from the first plan;
the planner and critic still see only the camera. Paired with pn_paced.py's base arm on the same
val episodes, it bounds what any mapping or exploration improvement could win for s1. variant=fast:
the fast planner (the shipped default since 2026-12-23) in place of the wide one. part=walls: the
map starts with the walls and the building's structure only (`Box.obj == -1`), not the furniture.
part=outside (added 2026-12-24): only the cells outside the scene's grid (the building's extent),
no wall or furniture inside it.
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
from sparkd.sim.grid import rasterize_boxes
from sparkd.sim.world import World
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
last: dict[str, object] = {}
world_init = World.__init__


def init(self, *a, **k):  # type: ignore[no-untyped-def]
    world_init(self, *a, **k)
    last["scene"] = self.scene


def reset(self, start_xy, goal_xy):  # type: ignore[no-untyped-def]
    reset_orig(self, start_xy, goal_xy)
    scene = last["scene"]
    h, w = self._kept.shape
    rows, cols = np.mgrid[0:h, 0:w]
    xy = self._origin + (np.stack([cols, rows], -1) + 0.5) * self.cfg.resolution
    rc = scene.world_to_cell(xy)
    sh, sw = scene.shape
    inside = (rc[..., 0] >= 0) & (rc[..., 0] < sh) & (rc[..., 1] >= 0) & (rc[..., 1] < sw)
    rc = np.clip(rc, 0, [sh - 1, sw - 1])
    grid = scene.occupancy
    if opt.get("part") == "walls":
        boxes = [(b.xmin, b.ymin, b.xmax, b.ymax) for b in scene.boxes if b.blocking and b.obj == -1]
        grid = rasterize_boxes(scene.shape, scene.resolution, boxes)
    occ = ~inside | grid[rc[..., 0], rc[..., 1]]
    if opt.get("part") == "outside":
        occ = ~inside
    self._kept[occ] = self.cfg.clamp[1]


World.__init__ = init  # type: ignore[method-assign]
reset_orig = EgoMap.reset
EgoMap.reset = reset  # type: ignore[method-assign]
opt = dict(a.split("=", 1) for a in sys.argv[4:])
planner = FlowPlanner.load(variant=opt.get("variant", "default"))
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", "val", n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split="val", offset=off, options={"fullmap": 1, **opt}, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
