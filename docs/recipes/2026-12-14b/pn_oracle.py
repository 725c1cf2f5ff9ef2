"""python docs/recipes/2026-12-14b/pn_oracle.py RULE N OFFSET OUT   (VAL only: a diagnostic)

The shipped s1 loop (own-map route, `run_pointnav`'s steps) with τ* chosen by the PRIVILEGED
safety value (the critic's training target) among the planner's own 16 candidates: RULE `filter`
= the shipped rule with perfect scores (veto < -1, then the planner's medoid), `argmax` = eq. 18
with perfect scores. Says how much a critic that matched its target would be worth.
"""

import json
import sys
import time
from pathlib import Path

import numpy as np
import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.obs import MotionHistory
from sparkd.models.planner import FlowPlanner, PointGoal
from sparkd.sim.episodes import make_episodes
from sparkd.sim.robot import world_to_robot
from sparkd.sim.world import World
from sparkd.train.data import candidate_values
from sparkd.train.evaluate import PLAN_EVERY, STOP_RADIUS, _result, summarize

torch.set_num_threads(1)
rule, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
planner = FlowPlanner.load()
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", "val", n, seed_offset=off)):
    world = World(spec)
    history = MotionHistory()
    egomap = EgoMap(EgoMapConfig())
    egomap.reset(world.pose[:2], world.goal)
    tick, traj = 0, None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            if float(np.linalg.norm(world_to_robot(world.pose, world.goal))) < STOP_RADIUS:
                world.stop()
                break
            obs = world.observe()
            egomap.update(obs.depth, world.pose, world.time)
            g = world_to_robot(world.pose, egomap.waypoint(world.pose))
            prev_depth, ego = history.previous(world.time, world.pose)
            history.push(world.time, obs.depth, world.pose)
            res = planner.plan(obs.rgb, obs.depth, PointGoal(g), seed=tick, select="random",
                               prev_depth=prev_depth, ego=ego)  # fmt: skip
            v = torch.as_tensor(candidate_values(world, res.candidates))
            c = torch.as_tensor(res.candidates)
            k = int(torch.argmax(v)) if rule == "argmax" else planner._filter_select(c, v)
            traj = res.candidates[k]
        world.step(traj)
        tick += 1
    r = _result(world)
    rows.append(r)
    print(
        off + i,
        int(r.success),
        int(r.collision),
        round(r.geodesic_end, 2),
        r.end_reason,
        flush=True,
    )
res = summarize(rows)
res.update(rule=rule, oracle=True, split="val", offset=off, eval_s=round(time.monotonic() - t0, 1))
res["per_ep"] = [
    [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason, r.stuck_s]
    for r in rows
]
Path(out).write_text(json.dumps(res, indent=1))
print(json.dumps({k: v for k, v in res.items() if k != "per_ep"}), flush=True)
