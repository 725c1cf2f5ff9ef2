"""python docs/recipes/2026-12-14b/gen_onpolicy.py N OFFSET OUT [DISTRACTED_SHARE]

On-policy critic data from the shipped `s1` itself (own-map route, critic veto + planner medoid:
`run_pointnav` with the route) on TRAIN PointNav episodes (seeds lo+OFFSET …), with a larger
share of distracted pedestrians (default 0.5, the benchmark's is 0.15) so that walkers closing in
on the robot — where the shipped critic ranks a wait above the escapes the flow proposes — are
common. Every 0.5 s: the observation, the planner's own 16 candidates and their privileged
`safety_value` (the critic's target), plus the distance to the nearest distracted walker.
"""

import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner, PlanResult
from sparkd.sim.config import SimSettings
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import WorldSettings
from sparkd.train.data import RECORD_EVERY, candidate_values
from sparkd.train.evaluate import run_pointnav

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
share = float(sys.argv[4]) if len(sys.argv) > 4 else 0.5
planner = FlowPlanner.load()
ws = WorldSettings(sim=SimSettings(ped_distracted_share=share))
keys = ("rgb", "depth", "pose", "cand", "value", "t", "episode", "near")
rec: dict[str, list] = {k: [] for k in keys}
episode = 0


def record(world: Any, obs: Any, res: PlanResult, tick: int) -> None:
    if tick % RECORD_EVERY:
        return
    cand = res.candidates.astype(np.float32)
    peds = world.pedestrian_states()
    dist = world.crowd.distracted
    near = np.inf
    if len(peds) and dist.any():
        near = float(np.min(np.linalg.norm(peds[dist, :2] - world.pose[:2], axis=1)))
    rec["rgb"].append(obs.rgb)
    rec["depth"].append(obs.depth.astype(np.float16))
    rec["pose"].append(world.pose.astype(np.float32))
    rec["cand"].append(cand.astype(np.float16))
    rec["value"].append(candidate_values(world, cand).astype(np.float32))
    rec["t"].append(tick)
    rec["episode"].append(episode)
    rec["near"].append(near)


t0 = time.monotonic()
outcomes = []
for episode, spec in enumerate(make_episodes("pointnav", "train", n, seed_offset=off)):
    route = EgoMapConfig(people_fallback=False)  # the map of 2026-12-14, as the logged data
    r = run_pointnav(spec, planner, route=route, on_plan=record, world_settings=ws)
    outcomes.append([int(r.success), int(r.end_reason == "collision")])
    print(off + episode, outcomes[-1], len(rec["t"]), round(time.monotonic() - t0, 1), flush=True)
data = {k: np.asarray(v) for k, v in rec.items()}
data["t"] = data["t"].astype(np.int32)
data["episode"] = data["episode"].astype(np.int32)
np.savez(out, **data)
o = np.asarray(outcomes)
meta = {
    "split": "train",
    "offset": off,
    "episodes": n,
    "distracted_share": share,
    "samples": len(data["t"]),
    "sr": float(o[:, 0].mean()),
    "col": float(o[:, 1].mean()),
    "near_lt_2m": float((data["near"] < 2.0).mean()),
    "gen_s": round(time.monotonic() - t0, 1),
}
Path(out + ".json").write_text(json.dumps(meta, indent=1))
print(json.dumps(meta), flush=True)
