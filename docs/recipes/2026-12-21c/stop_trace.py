"""python docs/recipes/2026-12-21c/stop_trace.py N OFFSET OUT [SPLIT]

The shipped `s1` (run_pointnav with the own-map route and stall recovery, as the F3 test runs)
on N PointNav episodes, recording at every plan tick the robot's straight-line distance to its
goal (what the robot knows) and the geodesic one (what success is judged on). A stop rule
"stop once the goal is nearer than r" only cuts an episode short — everything before the stop
is the same run — so `stop_sim.py` evaluates any r exactly from these records.
Writes OUT (JSON): per episode its result and the per-tick records.
"""

import json
import sys
import time

import numpy as np
import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
split = sys.argv[4] if len(sys.argv) > 4 else "val"
planner = FlowPlanner.load()
ticks: list = []


def keep(world, obs, res, tick):  # type: ignore[no-untyped-def]
    xy = world.pose[:2]
    ticks.append([tick, round(float(np.linalg.norm(xy - world.goal)), 4),
                  round(float(world.geodesic_from(xy)), 4)])  # fmt: skip
    return None


episodes = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    ticks.clear()
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=keep)
    episodes[str(off + i)] = dict(success=int(r.success), collision=int(r.collision),
                                  end=r.end_reason, ne=round(r.geodesic_end, 3),
                                  radius=float(spec.success_radius), ticks=list(ticks))  # fmt: skip
    print(episode_line(off + i, r), flush=True)
    with open(out, "w") as f:
        json.dump(dict(split=split, offset=off, n=i + 1, eval_s=round(time.monotonic() - t0, 1),
                       episodes=episodes), f)  # fmt: skip
