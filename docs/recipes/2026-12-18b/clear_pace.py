"""python docs/recipes/2026-12-18b/clear_pace.py N OFFSET OUT NEAR_PACE OPEN_PACE CLEAR_M [SPLIT]

The shipped `s1` (as docs/recipes/2026-12-18/pace_eval.py: own-map route, stall recovery, people
fallback, critic veto + medoid; in-process `run_pointnav`, idealized) with the PointNav pace set
per plan by the clearance the robot's own depth frame shows: the horizontal distance to the
nearest obstacle pixel (a pixel nearer than the floor or ceiling plane its row would show, as
`EgoMap.update` tells them apart). Clearance >= CLEAR_M: OPEN_PACE, else NEAR_PACE. Speed
scaled by separation, as a safety-rated robot does it. Writes the per-episode file OUT.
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
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows


def clearance(depth: np.ndarray, fov_deg: float = 90.0, cam: float = 1.0, ceil: float = 2.5,
              depth_max: float = 5.0) -> float:  # fmt: skip
    """Horizontal distance (m) to the nearest obstacle pixel of a perpendicular depth frame."""
    d = np.asarray(depth, np.float32)
    h, w = d.shape
    f = (w / 2) / np.tan(np.radians(fov_deg) / 2)
    u = (w / 2 - (np.arange(w) + 0.5)) / f
    dv = (np.arange(h) + 0.5) - h / 2
    with np.errstate(divide="ignore"):
        plane = np.where(dv > 0, cam * f / dv, (ceil - cam) * f / -dv)
    plane = np.minimum(plane, depth_max)[:, None]
    obstacle = (d < 0.92 * plane) & (d < depth_max - 0.05)
    if not obstacle.any():
        return float(depth_max)
    dist = d * np.sqrt(1.0 + u[None, :] ** 2)
    return float(dist[obstacle].min())


torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
near_pace, open_pace, clear_m = float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
split = sys.argv[7] if len(sys.argv) > 7 else "val"
planner = FlowPlanner.load()
base_plan = planner.plan
fast = [0, 0]


def paced(rgb, depth, goal, **k):  # type: ignore[no-untyped-def]
    is_open = clearance(depth) >= clear_m
    planner.point_pace = open_pace if is_open else near_pace
    fast[0] += int(is_open)
    fast[1] += 1
    return base_plan(rgb, depth, goal, **k)


planner.plan = paced  # type: ignore[method-assign]
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig())
    rows.append(r)
    print(episode_line(off + i, r), f"open {fast[0]}/{fast[1]}", flush=True)
meta = dict(split=split, offset=off, near_pace=near_pace, open_pace=open_pace, clear_m=clear_m,
            open_share=fast[0] / max(fast[1], 1), eval_s=round(time.monotonic() - t0, 1))  # fmt: skip
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
