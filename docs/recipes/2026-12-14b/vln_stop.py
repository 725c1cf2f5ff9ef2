"""python docs/recipes/2026-12-14b/vln_stop.py RULE N OFFSET OUT [SPLIT]

VLN `stream` closed loop (`sparkd.train.evaluate.run_vln`, in-process, shipped models, 0.15 s
prefill + 0.03 s/token) under a stop rule: `action` (shipped: the answer's action is "stop"),
`consistent` (also "head stop" and "goal near" in the same answer), `none` (time budget only).
Per episode: success, collision, NE, end reason, sim time, and the texts of the answers that
said "stop".
"""

import json
import sys
import time
from pathlib import Path

import torch

import sparkd.runtime.simulator as simulator
from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import run_vln, summarize

torch.set_num_threads(1)
rule, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
split = sys.argv[5] if len(sys.argv) > 5 else "val"
shipped = simulator.says_stop
stops: list[str] = []


def says_stop(text: str) -> bool:
    ok = shipped(text)
    if ok and rule == "consistent":
        ok = "head stop" in text and "goal near" in text
    if ok:
        stops.append(text)
    return ok


simulator.says_stop = says_stop
r, b, p = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
rows, per = [], []
t0 = time.monotonic()
for spec in make_episodes("vln", split, n, seed_offset=off):
    stops.clear()
    res, _ = run_vln(spec, r, b, p, vlm_stop=rule != "none")
    rows.append(res)
    per.append([int(res.success), int(res.collision), round(res.geodesic_end, 3), res.end_reason,
                stops[0] if stops else ""])  # fmt: skip
    print(spec.episode_id, per[-1], round(time.monotonic() - t0), flush=True)
summary = summarize(rows)
summary.update(
    rule=rule, split=split, offset=off, eval_s=round(time.monotonic() - t0, 1), per_ep=per
)
Path(out).write_text(json.dumps(summary, indent=1))
print(json.dumps({k: v for k, v in summary.items() if k != "per_ep"}), flush=True)
