"""python docs/recipes/2026-12-18/pace_eval.py N OFFSET OUT PACE [SPLIT]

The shipped `s1` (as docs/recipes/2026-12-17/pn_eval.py: own-map route, stall recovery, people
fallback, critic veto + planner medoid; in-process `run_pointnav`, idealized) with τ* executed
PACE times faster along the same path: waypoint j of the new plan is τ*'s point at PACE × its
time (linear interpolation from the robot's pose at t = 0; past τ*'s end, its end). The robot's
tracker still caps speed at v_max. Writes the per-episode file OUT (`save_rows`).
"""

import dataclasses
import json
import sys
import time

import numpy as np
import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows


def retime(traj: np.ndarray, pace: float) -> np.ndarray:
    """(H, 3) robot-frame waypoints at 1..H ticks of 0.25 s -> the same path at `pace` x speed."""
    h = traj.shape[0]
    pts = np.vstack([np.zeros((1, 3)), traj.astype(np.float64)])  # t = 0 .. H
    yaw = np.unwrap(pts[:, 2])
    t = np.minimum(pace * np.arange(1, h + 1), h)
    out = np.stack(
        [np.interp(t, np.arange(h + 1), pts[:, 0]), np.interp(t, np.arange(h + 1), pts[:, 1]),
         np.interp(t, np.arange(h + 1), yaw)], axis=1,
    )  # fmt: skip
    return out.astype(np.float32)


torch.set_num_threads(1)
n, off, out, pace = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
split = sys.argv[5] if len(sys.argv) > 5 else "val"
planner = FlowPlanner.load()
base_plan = planner.plan


def paced(*a, **k):  # type: ignore[no-untyped-def]
    res = base_plan(*a, **k)
    return dataclasses.replace(res, traj=retime(res.traj, pace))


planner.plan = paced  # type: ignore[method-assign]
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, pace=pace, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
