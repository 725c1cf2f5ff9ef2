"""python docs/recipes/2026-12-24b/pn_route_walls.py N OFFSET OUT give=all|unknown

A privileged bound, not a method: which consumer of the own map turns the true walls into
success. pn_fullmap.py part=walls puts the scene's true walls (and the building's extent) into
the own map's kept layer, which every consumer reads: the route, the replan trigger
(`_route_blocked`) and the stall recovery's obstacle checks. Here ONLY the route search
(`EgoMap.route`) gets them, as hard obstacles OR'd into its occupancy; the kept layer, the replan
trigger and the recovery see the camera alone. give=all: every true wall cell; give=unknown: only
the true walls on cells the robot has never observed (a perfect HARD layout prior: the learned
prior's place, but as an obstacle instead of a cost). The shipped s1 otherwise (fast planner,
own-map route, stall recovery), val only.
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
give = opt["give"]
assert give in ("all", "unknown"), give
last: dict[str, object] = {}
world_init = World.__init__


def init(self, *a, **k):  # type: ignore[no-untyped-def]
    world_init(self, *a, **k)
    last["scene"] = self.scene


def reset(self, start_xy, goal_xy):  # type: ignore[no-untyped-def]
    reset_orig(self, start_xy, goal_xy)
    self._truth = wall_label(last["scene"], self)


class RouteView:
    """The map as the route search alone sees it: own occupancy OR the true walls."""

    def __init__(self, m: EgoMap) -> None:
        self._m = m
        extra = m._truth if give == "all" else m._truth & ~m.known
        self.occupancy = m.occupancy | extra
        self.kept = m.kept | extra
        self.cfg, self._origin, self._goal, self._prior = m.cfg, m._origin, m._goal, None

    def __getattr__(self, name):  # type: ignore[no-untyped-def]
        return getattr(self._m, name)


def route(self, pose_xy):  # type: ignore[no-untyped-def]
    view = RouteView(self)
    return route_orig(view, pose_xy)


World.__init__ = init  # type: ignore[method-assign]
reset_orig, route_orig = EgoMap.reset, EgoMap.route
EgoMap.reset = reset  # type: ignore[method-assign]
EgoMap.route = route  # type: ignore[method-assign]
planner = FlowPlanner.load(variant="fast")
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", "val", n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(
    split="val",
    offset=off,
    options={"route_walls": 1, **opt},
    eval_s=round(time.monotonic() - t0, 1),
)
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
