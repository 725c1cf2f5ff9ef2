"""python docs/recipes/2026-12-23/pn_approach.py N OFFSET OUT [SPLIT] [near=M] [on=DEG] [off=DEG] [los=1]

The shipped `s1` (as pn_paced.py without options) plus a final-approach turn: once the goal is
within M m (default 1.5; Euclidean, from the robot's own pose and the point goal, nothing
privileged) and further off the heading than ON degrees (default 45), τ* is replaced by a turn in
place towards it until it is within OFF degrees (default 15) (`RouteTurn` aimed at the goal
itself). Found on a val trace (7479): the robot orbits a goal that lies abeam at ~1 m, since the
planner's ~1.5 m arcs cannot turn into it, and times out 1.0 m from it. los=1: only while the
own map shows a clear line to the goal (`EgoMap.clear_line`; without it, a goal 1.5 m away behind
a wall turned the robot to the wall again and again: val 7342). SPLIT defaults to val.
"""

import json
import math
import sys
import time

import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig, RouteTurn, TurnConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rest = sys.argv[4:]
split = rest.pop(0) if rest and "=" not in rest[0] else "val"
opt = dict(a.split("=", 1) for a in rest)
near = float(opt.get("near", 1.5))
cfg = TurnConfig(math.radians(float(opt.get("on", 45))), math.radians(float(opt.get("off", 15))))
los = opt.get("los") == "1"
maps: list[EgoMap] = []
reset = EgoMap.reset


def reset_and_keep(self, start_xy, goal_xy):  # type: ignore[no-untyped-def]
    maps[:] = [self]  # the episode's own map, for the line-of-sight condition
    reset(self, start_xy, goal_xy)


EgoMap.reset = reset_and_keep  # type: ignore[method-assign]
planner = FlowPlanner.load()
rows = []
turns = 0
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    shim = RouteTurn(cfg)

    def on_plan(world, obs, res, tick, shim=shim):  # type: ignore[no-untyped-def]
        far = math.hypot(*(world.goal - world.pose[:2])) >= near
        if far or (los and not maps[0].clear_line(world.pose[:2], world.goal)):
            shim.reset()
            return None
        return shim.step(world.pose, world.goal)

    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=on_plan)
    rows.append(r)
    turns += shim.turns
    print(episode_line(off + i, r), f"approach_turns={shim.turns}", flush=True)
meta = dict(split=split, offset=off, options=opt, turns=turns, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
