"""python docs/recipes/2026-12-21/bridge_px.py VLM_DIR DATA.npz OUT_DIR [STEPS]

The cross-attention bridge for a fine-tuned VLM (here `candidates_2026-12-21/vlm_px`), trained as
the shipped one: on that frozen VLM's own greedy answers to the VLN samples of DATA (hidden
states H^(1:K), random prefixes), against the frozen shipped planner, starting from the shipped
bridge. The last 5 % of the episodes are held out. A candidate, not shipped.
"""

import sys
from pathlib import Path

import torch

from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.train.bridge import train_bridge, vlm_hidden
from sparkd.train.data import load

torch.set_num_threads(1)
vlm_dir, path, out = sys.argv[1], sys.argv[2], Path(sys.argv[3])
steps = int(sys.argv[4]) if len(sys.argv) > 4 else 700
vln = load(path)
ep = vln["episode"]
keep = ep < int(ep.max() * 0.95)
vln = {k: v[keep] for k, v in vln.items() if len(v) == len(ep)}
r = VlmReasoner.load(vlm_dir)
_, hidden, lengths = vlm_hidden(r, vln, progress=False)
print(f"hidden states of {len(lengths)} samples", flush=True)
planner = FlowPlanner.load().net
meta = train_bridge(
    planner, vln, hidden, lengths, vln, out / "bridge", kind="xattn", train_planner=False,
    steps=steps, seed=0, init_bridge="sparkd/assets/bridge", progress=False,
    state_dir=out / "state", data_meta={"vln": path, "answers": "own", "vlm": vlm_dir},
)  # fmt: skip
print(meta.get("final_loss", meta))
