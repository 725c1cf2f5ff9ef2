"""Instruction sensitivity (`visible_direction_check`: both objects in view) of the default and
the fast planner on the same val pairs and the same VLM answers, paired.

python docs/recipes/2026-12-18f/vis_val_fast.py OUT.json [N_PAIRS [SEED_OFFSET [FAST_DIR]]]

FAST_DIR: a planner checkpoint folder (default: the shipped fast planner).
"""

import json
import sys
import time

import numpy as np
import torch

from sparkd.bench.metrics import bootstrap_ci, paired_bootstrap_diff
from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.train.contrast import generate_pairs
from sparkd.train.evaluate import _heading, _wrap

torch.set_num_threads(1)
out = sys.argv[1]
n_pairs = int(sys.argv[2]) if len(sys.argv) > 2 else 100
offset = int(sys.argv[3]) if len(sys.argv) > 3 else 7000
fast_dir = sys.argv[4] if len(sys.argv) > 4 else None
r, b = VlmReasoner.load(), LatentBridge.load()
planners = {
    "default": FlowPlanner.load(),
    "fast": FlowPlanner.load(fast_dir, None, "default" if fast_dir else "fast"),
}
t0 = time.monotonic()
pairs = generate_pairs(n_pairs, split="val", seed_offset=offset, seed=5, for_eval=True)
n = len(pairs["t"]) // 2
hits: dict[str, list[int]] = {k: [] for k in planners}
for m in range(2 * n):
    other = m + 1 if m % 2 == 0 else m - 1
    frames = np.repeat(pairs["rgb"][m][None], r.cfg.n_frames, 0)
    hidden = np.stack([s.hidden for s in r.generate(frames, str(pairs["instruction"][m]))])
    goal = SlotGoal(b(hidden))
    depth = pairs["depth"][m].astype(np.float32)
    b_own, b_other = float(pairs["bearing"][m]), float(pairs["bearing"][other])
    for name, p in planners.items():
        h = _heading(p.plan(pairs["rgb"][m], depth, goal, seed=0).traj)
        hits[name].append(int(abs(_wrap(h - b_own)) < abs(_wrap(h - b_other))))
res = {
    "split": "val",
    "seed_offset": offset,
    "pairs": n,
    **{
        name: {
            "toward_target_pct": 100.0 * float(np.mean(v)),
            "ci95": [100 * x for x in bootstrap_ci(np.array(v, float))],
        }
        for name, v in hits.items()
    },
    "fast_minus_default_pct": {
        k: 100 * v
        for k, v in paired_bootstrap_diff(
            np.array(hits["fast"], float), np.array(hits["default"], float)
        ).items()
        if k != "p_le0"
    },
    "same_outcome_pct": 100.0 * float(np.mean(np.equal(hits["fast"], hits["default"]))),
    "per_run": hits,
    "eval_s": round(time.monotonic() - t0, 1),
}
with open(out, "w") as f:
    json.dump(res, f, indent=1)
print(json.dumps({k: v for k, v in res.items() if k != "per_run"}))
