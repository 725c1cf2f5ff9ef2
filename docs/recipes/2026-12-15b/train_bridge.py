"""2026-12-15b (copy of 2026-12-13/vln/train_bridge.py for several contrast files): a bridge on
hidden states of the new frozen VLM, train_vln + contrast (minus the held-out 5 % of the pairs of
every file), planner FROZEN (the shipped one).

.venv/bin/python docs/recipes/2026-12-15b/train_bridge.py --vlm data/vln3/vlm --kind xattn \
    --steps 400 --contrast data/vln3/contrast.npz data/vln3/contrast2.npz \
    --hidden-cache data/vln3/hidden.npz --out data/vln3/bridge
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
ap.add_argument("--vlm", default="data/vln3/vlm")
ap.add_argument("--planner", default="")
ap.add_argument("--kind", default="xattn")
ap.add_argument("--steps", type=int, default=400)
ap.add_argument("--batch", type=int, default=64)
ap.add_argument("--lr", type=float, default=1e-3)
ap.add_argument("--contrast", nargs="+", default=["data/vln3/contrast.npz"])
ap.add_argument("--vln", default="data/vln3/d/train_vln.npz")
ap.add_argument("--hidden-cache", default="data/vln3/hidden.npz")
ap.add_argument("--out", default="data/vln3/bridge")
ap.add_argument("--no-partner", action="store_true")
args = ap.parse_args()
logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
torch.set_num_threads(1)

vln = load(args.vln)
vln = {k: v for k, v in vln.items() if len(v) == len(vln["episode"])}
c = None
for path in args.contrast:  # the last 5 % of the pairs of every file held out, as in train_vlm.py
    ci = load(path)
    pair = ci["episode"] // 2
    cut = round((pair.max() + 1) * 0.95)
    ci = {k: v[pair < cut] for k, v in ci.items() if len(v) == len(pair)}
    c = ci if c is None else concat_samples(c, ci)
assert c is not None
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
    state_dir=Path(args.out + "_state"),
    data_meta={
        "files": [args.vln, *args.contrast],
        "vlm": args.vlm,
        "planner": args.planner or "shipped",
    },
)
logging.info(
    "done %.0f s: %s",
    time.time() - t0,
    {k: meta.get(k) for k in ("steps", "first_loss", "final_loss", "train_s")},
)
