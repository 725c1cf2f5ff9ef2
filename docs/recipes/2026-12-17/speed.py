"""Speed profile of the shipped s1 on val: tau* segment lengths vs executed speed."""

import json
import sys

import numpy as np
import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav

torch.set_num_threads(1)
n, off = int(sys.argv[1]), int(sys.argv[2])
planner = FlowPlanner.load(None, None)
specs = make_episodes("pointnav", "val", n, seed_offset=off)
recs = []
for i, spec in enumerate(specs):
    rows = []

    def hook(world, obs, res, tick):
        t = np.vstack([[0, 0, 0], res.traj])
        seg = np.linalg.norm(np.diff(t[:, :2], axis=0), axis=1) / 0.25
        cs = (
            np.linalg.norm(
                np.diff(
                    np.concatenate([np.zeros((16, 1, 3)), res.candidates], 1)[:, :, :2], axis=1
                ),
                axis=2,
            )
            / 0.25
        )
        peds = world.pedestrian_states()
        dp = (
            float(np.min(np.linalg.norm(peds[:, :2] - world.pose[:2], axis=1)))
            if len(peds)
            else 9.0
        )
        rows.append(
            [
                world.time,
                world.robot.v,
                seg[0],
                seg[:4].mean(),
                seg.mean(),
                cs[:, 0].mean(),
                cs.mean(),
                dp,
            ]
        )
        return None

    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=hook)
    a = np.array(rows)
    recs.append(
        dict(
            ep=off + i,
            success=r.success,
            end=r.end_reason if hasattr(r, "end_reason") else "",
            rows=a.tolist(),
        )
    )
    print(
        episode_line(off + i, r),
        "v=%.2f seg0=%.2f seg1s=%.2f segall=%.2f cand0=%.2f candall=%.2f"
        % tuple(a[:, 1:7].mean(0)),
        flush=True,
    )
json.dump(recs, open(f"/tmp/diag/speed_{off}.json", "w"))
