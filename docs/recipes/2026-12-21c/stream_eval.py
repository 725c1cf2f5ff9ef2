"""python docs/recipes/2026-12-21c/stream_eval.py N OFFSET OUT [SPLIT [BRIDGE [overlap]]]

The shipped VLN `stream` in process (`run_vln`, with its reasoner cycles back to back since
92b92da) on N episodes; BRIDGE: a bridge checkpoint folder instead of the shipped one ("" =
shipped). `overlap`: the schedule before 92b92da instead (a cycle every 0.5 s whatever the
answer's length, which cut answers off at ~12 tokens and let a "stop" answer followed by another
one postpone the stop), for a paired comparison.
Writes OUT (JSON: per-episode [success, collision, NE, end_reason]).
"""

import json
import sys
import time
from pathlib import Path

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train import evaluate
from sparkd.train.evaluate import episode_line, run_vln

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
split = sys.argv[4] if len(sys.argv) > 4 else "val"
bridge_path = sys.argv[5] if len(sys.argv) > 5 and sys.argv[5] else None
overlap = len(sys.argv) > 6 and sys.argv[6] == "overlap"
if overlap:  # the old schedule: the next cycle 0.5 s after this one's start, always
    evaluate.next_cycle = lambda start, n, cycle_s, prefill_s, token_s: (
        start + prefill_s + token_s * max(n - 1, 0), start + cycle_s)
reasoner, planner, bridge = VlmReasoner.load(), FlowPlanner.load(), LatentBridge.load(bridge_path)
rows: dict[str, list] = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
    r, _ = run_vln(spec, reasoner, bridge, planner)
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 2), r.end_reason]
    print(episode_line(off + i, r), f"({time.monotonic() - t0:.0f} s)", flush=True)
    out.write_text(json.dumps(dict(mode="stream", split=split, schedule="overlap" if overlap else "back to back", bridge=bridge_path or "shipped",
                                   eval_s=round(time.monotonic() - t0, 1), rows=rows)))  # fmt: skip
s = np.array([v[0] for v in rows.values()], float)
print(f"stream: SR {100 * s.mean():.1f} over {len(s)}")
