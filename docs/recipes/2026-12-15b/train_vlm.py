"""2026-12-15b: fine-tune the shipped VLM on train_vln + contrast pairs of several files (copy of
2026-12-13/vln/train_vlm.py; the last 5 % of the pairs of every file held out).

.venv/bin/python docs/recipes/2026-12-15b/train_vlm.py --init "" \
    --contrast data/vln3/contrast.npz data/vln3/contrast2.npz --out data/vln3/vlm_a
Held out: last 5 % of train_vln episodes (as `sparkd train vlm`) and last 5 % of contrast pairs.
"""

import argparse
import json
import logging
import time
from pathlib import Path

import numpy as np
import torch

from sparkd.models.vlm import VlmReasoner
from sparkd.train.data import load
from sparkd.train.vlm import train_vlm

ap = argparse.ArgumentParser()
ap.add_argument("--steps", type=int, default=1200)
ap.add_argument("--batch", type=int, default=16)
ap.add_argument("--lr", type=float, default=5e-4)
ap.add_argument("--frac", type=float, default=0.5)
ap.add_argument("--contrast", nargs="+", default=["data/vln3/contrast.npz"])
ap.add_argument("--vln", default="data/vln3/d/train_vln.npz")
ap.add_argument("--out", default="data/vln3/vlm_a")
ap.add_argument("--init", default="")
ap.add_argument("--head-w", type=float, default=1.0)
ap.add_argument("--rest-w", type=float, default=1.0, help="train_vlm(extra_rest_w=...)")
args = ap.parse_args()
logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
torch.set_num_threads(1)


def split_vln():
    vln = load(args.vln)
    ep = vln["episode"]
    cut = int(ep.max() * 0.95)
    tr = {k: v[ep < cut] for k, v in vln.items() if len(v) == len(ep)}
    va = {k: v[ep >= cut] for k, v in vln.items() if len(v) == len(ep)}
    return tr, va


def split_contrast(path):
    c = load(path)
    pair = c["episode"] // 2
    cut = round((pair.max() + 1) * 0.95)
    tr = {k: v[pair < cut] for k, v in c.items() if len(v) == len(pair)}
    ho = {k: v[pair >= cut] for k, v in c.items() if len(v) == len(pair)}
    return tr, ho


def pair_head_acc(r, ho):
    """Greedy head clause right for both members of a held-out pair."""
    from sparkd.train.vlm import VlmBatcher

    b = VlmBatcher(ho, r.tokenizer, r.cfg)
    ok = []
    heads = []
    for s in range(0, b.n, 64):
        idx = np.arange(s, min(s + 64, b.n))
        frames, prompt, _ = b.batch(idx, np.zeros(len(idx), bool))
        toks, _ = r.model.greedy(frames, prompt, 8, r.tokenizer.eos_id, r.tokenizer.pad_id)
        for i, t in zip(idx, toks, strict=True):
            pred = r.tokenizer.decode(t.tolist()).split(" . ")[0]
            heads.append(pred)
            ok.append(pred == str(ho["answer"][i]).split(" . ")[0])
    ok = np.array(ok).reshape(-1, 2)
    heads = np.array(heads).reshape(-1, 2)
    return {
        "pairs": len(ok),
        "head_both_right_pct": 100.0 * ok.all(1).mean(),
        "head_right_pct": 100.0 * ok.mean(),
        "head_differs_pct": 100.0 * (heads[:, 0] != heads[:, 1]).mean(),
    }


if __name__ == "__main__":
    vtr, vva = split_vln()
    from sparkd.train.vlm import concat_samples

    parts = [split_contrast(c) for c in args.contrast]
    ctr, cho = parts[0]
    for tr, ho in parts[1:]:
        ctr, cho = concat_samples(ctr, tr), concat_samples(cho, ho)
    logging.info(
        "vln train %d / val %d; contrast train %d / held-out %d",
        len(vtr["episode"]),
        len(vva["episode"]),
        len(ctr["episode"]),
        len(cho["episode"]),
    )
    res = {"shipped_heldout_pairs": pair_head_acc(VlmReasoner.load(), cho)}
    logging.info("shipped: %s", res)
    t0 = time.time()
    if args.steps > 0:
        meta = train_vlm(
            vtr,
            Path(args.out),
            steps=args.steps,
            batch=args.batch,
            lr=args.lr,
            val=vva,
            init=args.init,
            head_w=args.head_w,
            extra_rest_w=args.rest_w,
            extra=ctr,
            extra_frac=args.frac,
            state_dir=Path(args.out + "_state"),
            data_meta={"files": [args.vln, *args.contrast]},
        )
        res["train"] = {
            k: meta[k]
            for k in ("steps", "first_loss", "final_loss", "train_s", "val", "train_acc")
            if k in meta
        }
        res["new_heldout_pairs"] = pair_head_acc(VlmReasoner.load(args.out), cho)
    res["wall_s"] = time.time() - t0
    logging.info("%s", json.dumps(res, indent=1))
    Path(args.out + "_result.json").write_text(json.dumps(res, indent=1))
