"""VAL only: VLN `stream` closed loop (`sparkd.train.evaluate.run_vln`, in-process, 0.15 s
prefill + 0.03 s/token, the shipped stop rule) with a given VLM and bridge: SR, Col, NE, how
many episodes the VLM's "stop" ends, and per-episode outcomes.

.venv/bin/python docs/recipes/2026-12-15b/vln_val.py VLM BRIDGE N OUT.json   ("" = shipped)
"""

import json
import sys
import time
from pathlib import Path

import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_vln, summarize

torch.set_num_threads(1)
vlm, bridge, n, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
r, b, p = VlmReasoner.load(vlm or None), LatentBridge.load(bridge or None), FlowPlanner.load()
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", "val", n)):
    res, _ = run_vln(spec, r, b, p)
    rows.append(res)
    print(episode_line(i, res), round(time.monotonic() - t0), flush=True)
summary = {
    **summarize(rows),
    "stops": sum(x.end_reason == "stop" for x in rows),
    "vlm": vlm or "shipped",
    "bridge": bridge or "shipped",
    "split": "val",
    "eval_s": round(time.monotonic() - t0, 1),
    "per_ep": [
        [int(x.success), int(x.collision), round(x.geodesic_end, 3), x.end_reason] for x in rows
    ],
}
Path(out).write_text(json.dumps(summary, indent=1))
print(json.dumps({k: v for k, v in summary.items() if k != "per_ep"}), flush=True)
