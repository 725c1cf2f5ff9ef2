"""python docs/recipes/2026-12-18g/follow_offline.py BRIDGE [PLANNER] [N]

Offline: does τ* follow the answer? On N samples of the held-out 5 % of the VLN train episodes
(data/distill/vln_expert.npz, never trained on by label_bridge.py or by the shipped bridge's
recipe... the shipped bridge saw other draws of the same train seeds), slots from (a) the label
answer teacher-forced through the shipped VLM, (b) the VLM's own greedy answer; τ* by the
planner with the critic as shipped. Prints how often τ*'s direction at waypoint 7 is within 30°
of the expert trajectory's (which the label's `head` clause describes).
"""

import math
import sys

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.train.bridge import forced_hidden, vlm_hidden
from sparkd.train.data import load

torch.set_num_threads(1)
bridge = LatentBridge.load(sys.argv[1] if len(sys.argv) > 1 and sys.argv[1] else None)
planner = FlowPlanner.load(sys.argv[2] if len(sys.argv) > 2 and sys.argv[2] else None)
n = int(sys.argv[3]) if len(sys.argv) > 3 else 300
vln = load("data/distill/vln_expert.npz")
vln = {k: v for k, v in vln.items() if len(v) == len(vln["episode"])}
eps = np.unique(vln["episode"])
held = np.flatnonzero(np.isin(vln["episode"], eps[int(len(eps) * 0.95) :]))
idx = np.sort(np.random.default_rng(0).choice(held, size=min(n, len(held)), replace=False))
sub = {k: v[idx] for k, v in vln.items()}
# histories need the whole episodes' frames: run the VLM on the full held-out set, then pick
full = {k: v[held] for k, v in vln.items()}
r = VlmReasoner.load()
pos = np.searchsorted(held, idx)
_, hf, lf = forced_hidden(r, full)
_, ho, lo = vlm_hidden(r, full)


def ang(t: np.ndarray) -> float:
    return math.atan2(float(t[7, 1]), float(t[7, 0]))


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


res = {"label": [], "own": []}
for j, p in enumerate(pos):
    e = ang(full["traj"][p])
    moving = np.linalg.norm(full["traj"][p][7, :2]) > 0.3
    if not moving:
        continue
    for name, h, length in (("label", hf, lf), ("own", ho, lo)):
        slots = bridge(h[p, : length[p]].astype(np.float32))
        tr = planner.plan(full["rgb"][p], full["depth"][p].astype(np.float32), SlotGoal(slots),
                          seed=j).traj  # fmt: skip
        res[name].append(abs(wrap(ang(tr) - e)) < math.radians(30))
for name, v in res.items():
    print(f"{name}: τ* within 30° of the expert in {100 * np.mean(v):.1f} % of {len(v)} samples")
