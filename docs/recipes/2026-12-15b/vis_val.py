"""Instruction sensitivity where it is observable (`visible_direction_check`: both objects in
view) on N (scene, pose) pairs, with the VLM's head clause and every run's outcome recorded.

.venv/bin/python docs/recipes/2026-12-15b/vis_val.py VLM BRIDGE OUT.json [N [SPLIT [OFFSET]]]
("" = shipped). The pairs are `generate_pairs(N, split=SPLIT, seed_offset=0, seed=5,
for_eval=True)`, the call of the one-shot test recipe (docs/recipes/2026-12-13/vln_test.py).
Every choice was made with SPLIT=val (default); SPLIT=test with N=110 only re-records, after
the choice, the per-run outcomes of the one-shot test check for paired CIs. OFFSET (default 0,
the pairs above) = generate_pairs' seed_offset: the 2026-12-18g checks use fresh val pairs at 7500.
"""

import json
import sys
import time

import numpy as np
import torch

from sparkd.bench.metrics import bootstrap_ci
from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.train.contrast import generate_pairs, head_word
from sparkd.train.evaluate import _heading, _wrap

torch.set_num_threads(1)
vlm, bridge, out = sys.argv[1:4]
n_pairs = int(sys.argv[4]) if len(sys.argv) > 4 else 150
SPLIT = sys.argv[5] if len(sys.argv) > 5 else "val"  # "test": the one-shot recipe's 110 pairs
OFFSET = int(sys.argv[6]) if len(sys.argv) > 6 else 0
r = VlmReasoner.load(vlm or None)
b = LatentBridge.load(bridge or None)
p = FlowPlanner.load()
t0 = time.monotonic()
pairs = generate_pairs(n_pairs, split=SPLIT, seed_offset=OFFSET, seed=5, for_eval=True)
n = len(pairs["t"]) // 2
hit, head_ok = [], []
for m in range(2 * n):
    other = m + 1 if m % 2 == 0 else m - 1
    frames = np.repeat(pairs["rgb"][m][None], r.cfg.n_frames, 0)
    steps = list(r.generate(frames, str(pairs["instruction"][m])))
    ans = r.tokenizer.decode([s.token_id for s in steps])
    hidden = np.stack([s.hidden for s in steps])
    depth = pairs["depth"][m].astype(np.float32)
    h = _heading(p.plan(pairs["rgb"][m], depth, SlotGoal(b(hidden)), seed=0).traj)
    b_own, b_other = float(pairs["bearing"][m]), float(pairs["bearing"][other])
    hit.append(abs(_wrap(h - b_own)) < abs(_wrap(h - b_other)))
    head_ok.append(ans.startswith("head ") and head_word(ans) == head_word(str(pairs["answer"][m])))
hit_a = np.array(hit, float)
res = {
    "split": SPLIT,
    "vlm": vlm or "shipped",
    "bridge": bridge or "shipped",
    "pairs": n,
    "toward_target_pct": 100.0 * hit_a.mean(),
    "ci95": [100 * x for x in bootstrap_ci(hit_a)],
    "vlm_head_right_pct": 100.0 * float(np.mean(head_ok)),
    "per_run": [int(x) for x in hit],
    "per_run_head": [int(x) for x in head_ok],
    "eval_s": round(time.monotonic() - t0, 1),
}
print(json.dumps({k: v for k, v in res.items() if k != "per_run"}), flush=True)
with open(out, "w") as f:
    json.dump(res, f, indent=1)
