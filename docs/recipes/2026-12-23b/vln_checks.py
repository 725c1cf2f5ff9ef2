"""python docs/recipes/2026-12-23b/vln_checks.py VARIANT OUT

The F3 VLN checks of docs/recipes/2026-12-13/vln_test.py on the TEST split, one shot, with the
shipped VLM and bridge and the shipped planner VARIANT (wide / fast): instruction sensitivity with
both objects in view (`visible_direction_check`, 110 pairs × 2, seed 5) and the early-intent curve
(100 start poses: τ*'s heading from the slots of the first 1/8, 1/4, 1/2, 3/4 of the tokens within
30° of its heading from the full stream's). The bearing-only check and the stream episodes of
vln_test.py are left out.
"""

import json
import math
import sys
import time

import numpy as np
import torch

from sparkd.bench.metrics import bootstrap_ci
from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.contrast import generate_pairs
from sparkd.train.evaluate import _heading, _wrap, visible_direction_check

torch.set_num_threads(1)
variant, out = sys.argv[1], sys.argv[2]
r, b, p = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load(variant=variant)
res: dict = {"split": "test", "vlm": "shipped", "bridge": "shipped", "planner": variant}
t0 = time.monotonic()
pairs = generate_pairs(110, split="test", seed_offset=0, seed=5, for_eval=True)
res["visible_direction_check"] = visible_direction_check(pairs, r, b, p)
print(res["visible_direction_check"], round(time.monotonic() - t0), flush=True)
fr = (1 / 8, 1 / 4, 1 / 2, 3 / 4)
agree: dict[float, list[bool]] = {f: [] for f in fr}
for spec in make_episodes("vln", "test", 100):
    w = World(spec)
    obs = w.observe()
    frames = np.repeat(obs.rgb[None], r.cfg.n_frames, 0)
    hidden = np.stack([s.hidden for s in r.generate(frames, spec.instruction)])
    full = _heading(p.plan(obs.rgb, obs.depth, SlotGoal(b(hidden)), seed=0).traj)
    for f in fr:
        k = max(1, round(f * len(hidden)))
        h = _heading(p.plan(obs.rgb, obs.depth, SlotGoal(b(hidden[:k])), seed=0).traj)
        agree[f].append(abs(_wrap(h - full)) < math.radians(30))
res["early_curve"] = {
    f"{f:.3f}": {
        "agree_pct": 100.0 * float(np.mean(v)),
        "ci95": [100 * x for x in bootstrap_ci(np.array(v, float))],
    }
    for f, v in agree.items()
}
print(res["early_curve"], flush=True)
res["eval_s"] = round(time.monotonic() - t0, 1)
with open(out, "w") as fh:
    json.dump(res, fh, indent=1)
print(json.dumps(res), flush=True)
