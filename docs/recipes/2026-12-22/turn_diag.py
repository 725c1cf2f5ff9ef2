"""python docs/recipes/2026-12-22/turn_diag.py SEED [SEED ...]

A diagnostic (nothing is chosen on it): the shipped `s1` (own-map route, stall recovery) on val
PointNav episodes; per episode, the share of plan ticks with the route's waypoint behind the
robot (|bearing| > 90°) or beside it (45–90°), the metres driven while it was behind, the path
length against the start–goal geodesic, and the end reason.
"""

import math
import sys

import numpy as np
import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.sim.robot import world_to_robot
from sparkd.train.evaluate import run_pointnav

torch.set_num_threads(1)
planner = FlowPlanner.load()
maps: list[EgoMap] = []
orig_init = EgoMap.__init__


def init(self, *a, **k):  # type: ignore[no-untyped-def]
    orig_init(self, *a, **k)
    maps.append(self)


EgoMap.__init__ = init  # type: ignore[method-assign]
for seed in [int(s) for s in sys.argv[1:]]:
    (spec,) = make_episodes("pointnav", "val", 1, seed_offset=seed)
    maps.clear()
    rec: list[tuple[float, float]] = []  # (|bearing| deg, xy)

    def keep(world, obs, res, tick, rec=rec):  # type: ignore[no-untyped-def]
        wp = maps[-1].waypoint(world.pose)
        g = world_to_robot(world.pose, wp)
        rec.append((abs(math.degrees(math.atan2(g[1], g[0]))), world.pose[:2].copy()))
        return None

    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=keep)
    b = np.array([x[0] for x in rec])
    xy = np.array([x[1] for x in rec])
    step = np.r_[np.hypot(*np.diff(xy, axis=0).T), 0.0]
    print(
        f"{seed} {r.end_reason:9s} SR {int(r.success)} behind {np.mean(b > 90):.2f} "
        f"beside {np.mean((b > 45) & (b <= 90)):.2f} m_behind {step[b > 90].sum():5.1f} "
        f"path {step.sum():5.1f} geo {spec.geodesic_m:5.1f}",
        flush=True,
    )
