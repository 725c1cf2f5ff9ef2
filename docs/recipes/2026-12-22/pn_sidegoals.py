"""python docs/recipes/2026-12-22/pn_sidegoals.py OUT SEED [SEED ...]   (or N=…,OFF=… for a range)

The shipped `s1` (as pn_turn.py, no shim) with more candidates when the critic vetoes most of the
flow's: if at least VETO_SHARE of the 16 candidates score below the critic's veto, the planner
samples 8 more towards each of two side goals (the point goal turned by ±SIDE_DEG about the
robot), and τ* is chosen by the shipped rule (veto, then medoid) over all 32 (the 16 first alone
when no side candidate survives the veto). The flow and the critic see the same frame, so the
side candidates are as aware of walls and people in view as the first ones. Writes OUT.
"""

import dataclasses
import json
import math
import sys
import time

import numpy as np
import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner, PointGoal
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

VETO_SHARE, SIDE_DEG, N_SIDE = 0.5, 45.0, 8
torch.set_num_threads(1)
out, args = sys.argv[1], sys.argv[2:]
if args and args[0].startswith("N="):
    n, off = int(args[0][2:]), int(args[1][4:])
    seeds = list(range(off, off + n))
else:
    seeds = [int(s) for s in args]
planner = FlowPlanner.load()
base_plan = planner.plan
stats = {"plans": 0, "triggered": 0, "side_picked": 0}


def plan(rgb, depth, goal, **k):  # type: ignore[no-untyped-def]
    res = base_plan(rgb, depth, goal, **k)
    stats["plans"] += 1
    if not isinstance(goal, PointGoal):
        return res
    vetoed = res.scores < planner.safe_threshold
    if vetoed.mean() < VETO_SHARE:
        return res
    stats["triggered"] += 1
    cands, scores = [res.candidates], [res.scores]
    for sgn in (1.0, -1.0):
        a = math.radians(sgn * SIDE_DEG)
        c, s = math.cos(a), math.sin(a)
        g = np.array([c * goal.xy[0] - s * goal.xy[1], s * goal.xy[0] + c * goal.xy[1]])
        side = base_plan(rgb, depth, PointGoal(g), **{**k, "n_candidates": N_SIDE})
        cands.append(side.candidates)
        scores.append(side.scores)
    allc = torch.from_numpy(np.concatenate(cands))
    alls = torch.from_numpy(np.concatenate(scores))
    if not bool((alls[16:] >= planner.safe_threshold).any()):
        return res
    i = planner._filter_select(allc, alls)
    if i < 16:
        return res
    stats["side_picked"] += 1
    traj = allc[i].numpy().copy()
    from sparkd.models.planner import retime

    if planner.point_pace != 1.0:
        traj = retime(traj, planner.point_pace)
    return dataclasses.replace(res, traj=traj.astype(np.float32))


planner.plan = plan  # type: ignore[method-assign]
rows = []
t0 = time.monotonic()
for seed in seeds:
    (spec,) = make_episodes("pointnav", "val", 1, seed_offset=seed)
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(seed, r), stats, flush=True)
meta = dict(split="val", seeds=[seeds[0], seeds[-1]], stats=stats, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
