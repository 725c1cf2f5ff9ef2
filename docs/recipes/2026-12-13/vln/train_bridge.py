"""Step 3: bridge on hidden states of the new frozen VLM, train_vln + contrast (minus the held-out
5 % of pairs), planner FROZEN.

.venv/bin/python data/vln2/train_bridge.py --vlm data/vln2/vlm --planner P --kind xattn --steps 400 --out data/vln2/bridge
"""

import argparse
import logging
import time
from pathlib import Path

import numpy as np
import torch

from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.train.bridge import train_bridge, vlm_hidden
from sparkd.train.data import load
from sparkd.train.vlm import concat_samples

ap = argparse.ArgumentParser()
ap.add_argument("--vlm", default="data/vln2/vlm")
ap.add_argument("--planner", default="")
ap.add_argument("--kind", default="xattn")
ap.add_argument("--steps", type=int, default=400)
ap.add_argument("--batch", type=int, default=64)
ap.add_argument("--lr", type=float, default=1e-3)
ap.add_argument("--contrast", default="data/vln2/contrast.npz")
ap.add_argument("--hidden-cache", default="data/vln2/hidden_cache.npz")
ap.add_argument("--out", default="data/vln2/bridge")
ap.add_argument("--no-partner", action="store_true")
args = ap.parse_args()
logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
torch.set_num_threads(1)

vln = load("data/train_vln.npz")
vln = {k: v for k, v in vln.items() if len(v) == len(vln["episode"])}
c = load(args.contrast)
pair = c["episode"] // 2
cut = round((pair.max() + 1) * 0.95)
c = {k: v[pair < cut] for k, v in c.items() if len(v) == len(pair)}
data = concat_samples(vln, c)
n_v = len(vln["episode"])
partner = np.full(len(data["episode"]), -1, np.int64)
j = np.arange(len(c["episode"]))
partner[n_v + j] = n_v + (j ^ 1)  # pair p = contrast samples 2p, 2p+1
if args.no_partner:
    partner = None
logging.info(
    "bridge data: %d vln + %d contrast = %d",
    len(vln["episode"]),
    len(c["episode"]),
    len(data["episode"]),
)
t0 = time.time()
cache = Path(args.hidden_cache)
if cache.exists():
    z = np.load(cache)
    hidden, lengths = z["hidden"], z["lengths"]
    logging.info("hidden from cache %s", cache)
else:
    r = VlmReasoner.load(args.vlm or None)
    _, hidden, lengths = vlm_hidden(r, data)
    np.savez(cache, hidden=hidden, lengths=lengths)
    logging.info("hidden extracted in %.0f s: %s", time.time() - t0, hidden.shape)
planner = FlowPlanner.load(args.planner or None).net
meta = train_bridge(
    planner,
    data,
    hidden,
    lengths,
    data,
    Path(args.out),
    kind=args.kind,
    train_planner=False,
    steps=args.steps,
    batch=args.batch,
    lr=args.lr,
    state_dir=Path("data/vln2/state"),
    data_meta={
        "files": ["data/train_vln.npz", args.contrast],
        "vlm": args.vlm,
        "planner": args.planner or "shipped",
    },
)
logging.info(
    "done %.0f s: %s",
    time.time() - t0,
    {k: meta.get(k) for k in ("steps", "first_loss", "final_loss", "train_s")},
)
