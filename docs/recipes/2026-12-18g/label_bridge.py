"""python docs/recipes/2026-12-18g/label_bridge.py OUT [--steps N] [--planner] [--own-share X]
       [--vlm DIR] [--dagger] [--kind xattn|meanpool]

The bridge (and with --planner the planner's language path too, a point-goal batch mixed into
every step as `sparkd train bridge` does) trained on the hidden states of the privileged label
answers teacher-forced through the frozen VLM (`forced_hidden`; --vlm, default the shipped one),
instead of on the VLM's own greedy answers, so that the slots -> trajectory mapping follows what
the answer says. Starts from the shipped bridge of that kind (and planner). Train split only:
data/distill/{vln,pn}_expert.npz (train seeds 0..249), with --dagger also the on-policy states of
data/vln_dagger/d_*.npz (train seeds 6000..6099, labelled by the expert); the last 5 % of the
episodes of every file held out. --own-share X: that share of the samples get the VLM's own
answer's hidden states instead (the rest the label's).
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import torch

from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.train.bridge import forced_hidden, train_bridge, vlm_hidden
from sparkd.train.data import load
from sparkd.train.vlm import concat_samples

sys.path.insert(0, "docs/recipes/2026-12-18g")
from train_vlm_dagger import split

torch.set_num_threads(1)
ap = argparse.ArgumentParser()
ap.add_argument("out", type=Path)
ap.add_argument("--steps", type=int, default=1000)
ap.add_argument("--planner", action="store_true")
ap.add_argument("--own-share", type=float, default=0.0)
ap.add_argument("--seed", type=int, default=0)
ap.add_argument("--vlm", default=None)
ap.add_argument("--dagger", action="store_true")
ap.add_argument("--kind", default="xattn", choices=("xattn", "meanpool"))
a = ap.parse_args()
vln, _ = split(load("data/distill/vln_expert.npz"))
if a.dagger:
    import glob

    for f in sorted(glob.glob("data/vln_dagger/d_*.npz")):
        d, _ = split(dict(np.load(f)))
        d["answer"] = d["answer"].astype(str)
        vln = concat_samples(vln, d)
r = VlmReasoner.load(a.vlm)
_, hidden, lengths = forced_hidden(r, vln, progress=True)
if a.own_share > 0:
    _, h_own, l_own = vlm_hidden(r, vln, progress=True)
    own = np.random.default_rng(a.seed).random(len(lengths)) < a.own_share
    hidden[own], lengths[own] = h_own[own], l_own[own]
planner = FlowPlanner.load().net
a.out.mkdir(parents=True, exist_ok=True)
name = "bridge" if a.kind == "xattn" else "bridge_meanpool"
meta = train_bridge(
    planner, vln, hidden, lengths, load("data/distill/pn_expert.npz"), a.out / name,
    kind=a.kind, train_planner=a.planner, planner_out=a.out / "planner" if a.planner else None,
    steps=a.steps, seed=a.seed, init_bridge=f"sparkd/assets/{name}", progress=True,
    state_dir=a.out / f"state_{a.kind}",
    data_meta={"vln": "data/distill/vln_expert.npz (train 0..249)"
               + (" + data/vln_dagger/d_*.npz (train 6000..6099)" if a.dagger else "")
               + ", last 5 % of the episodes held out",
               "answers": "labels teacher-forced", "own_share": a.own_share,
               "vlm": a.vlm or "shipped"},
)  # fmt: skip
print(meta.get("final_loss", meta))
