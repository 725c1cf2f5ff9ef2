"""python docs/recipes/2026-12-15/privmap_timeouts.py OFFSET i,j,... [SPLIT]

For the episodes `pn_privmap.py` timed out (the shipped s1 with the true map painted in): how
they fail. Per episode: geodesic at the start and the end, path length, mean speed, the time
spent standing still (< 0.1 m in 3 s), the time within 1.5 m of a pedestrian, and the number of
stall recoveries. Diagnostics only (VAL).
"""

import json
import sys

import numpy as np
import torch

import sparkd.train.evaluate as ev
from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig, StallRecovery
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World

sys.path.insert(0, "docs/recipes/2026-12-15")
import pn_privmap_map as painted  # noqa: E402

torch.set_num_threads(1)
off = int(sys.argv[1])
wanted = [int(x) for x in sys.argv[2].split(",") if x]
split = sys.argv[3] if len(sys.argv) > 3 else "val"
recs: list[StallRecovery] = []


class Counting(StallRecovery):
    def __init__(self, cfg: RecoveryConfig | None = None) -> None:
        super().__init__(cfg)
        recs.append(self)


ev.EgoMap = painted.PaintedMap  # type: ignore[misc]
ev.StallRecovery = Counting  # type: ignore[misc]
planner = FlowPlanner.load()
specs = make_episodes("pointnav", split, max(wanted) - off + 1, seed_offset=off)
for i in wanted:
    spec = specs[i - off]
    world = World(spec)
    painted.scene_now[:] = [world.scene]
    worlds = []

    def hook(w, obs, res, tick):  # type: ignore[no-untyped-def]
        if not worlds:
            worlds.append(w)

    r = ev.run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=hook)
    tr = worlds[0].trace()
    xy = tr.robot_xy
    path = float(np.hypot(*np.diff(xy, axis=0).T).sum())
    near = 0.0
    if tr.ped_xy.size:
        d = np.linalg.norm(tr.ped_xy - xy[:, None], axis=-1).min(axis=1)
        near = float((d < 1.5).sum() * worlds[0].dt)
    t_end = float(worlds[0].time)
    print(json.dumps(dict(i=i, end=r.end_reason, geo0=round(float(spec.geodesic_m), 2),
                          geo_end=round(r.geodesic_end, 2), path=round(path, 1),
                          speed=round(path / max(t_end, 1e-9), 2), t=round(t_end, 1),
                          stuck_s=r.stuck_s, near_ped_s=round(near, 1),
                          recoveries=recs[-1].triggered)), flush=True)  # fmt: skip
