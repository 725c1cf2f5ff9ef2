"""python docs/recipes/2026-12-18g/train_vlm_dagger.py OUT [--steps N] [--lr LR] [--frac F]

Fine-tune the shipped VLM on the expert's VLN samples (data/distill/vln_expert.npz, train seeds
0..249) + the on-policy DAgger samples of vln_dagger.py (data/vln_dagger/d_*.npz, train seeds
6000..6099), with instruction-contrastive pairs (data/vln_dagger/contrast.npz, train specs) for
a share F of every batch, `head`/`target` clauses weighted 5x (the 2026-12-15b recipe). Held out:
the last 5 % of the expert episodes and of every DAgger file's episodes (reported by eval).
"""

import argparse
import glob
import json
from pathlib import Path

import numpy as np
import torch

from sparkd.train.data import load
from sparkd.train.vlm import concat_samples, train_vlm

KEYS = ("rgb", "depth", "pose", "goal", "traj", "t", "episode", "answer", "instruction")


def split(d: dict, frac: float = 0.95) -> tuple[dict, dict]:
    eps = np.unique(d["episode"])
    keep = np.isin(d["episode"], eps[: int(len(eps) * frac)])
    d = {k: d[k] for k in KEYS if k in d}
    return {k: v[keep] for k, v in d.items()}, {k: v[~keep] for k, v in d.items()}


def sources() -> tuple[dict, dict, dict, dict]:
    """train, held-out expert, held-out DAgger, contrast (train part)."""
    tr, ho_e = split(load("data/distill/vln_expert.npz"))
    ho_d = None
    for f in sorted(glob.glob("data/vln_dagger/d_*.npz")):
        a, b = split(dict(np.load(f)))
        a["answer"], b["answer"] = a["answer"].astype(str), b["answer"].astype(str)
        tr = concat_samples(tr, a)
        ho_d = b if ho_d is None else concat_samples(ho_d, b)
    c = load("data/vln_dagger/contrast.npz")
    pair = c["episode"] // 2
    cut = round((pair.max() + 1) * 0.95)
    con = {k: v[pair < cut] for k, v in c.items() if len(v) == len(pair)}
    return tr, ho_e, ho_d, con


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("out", type=Path)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--lr", type=float, default=5e-4)
    ap.add_argument("--frac", type=float, default=0.5)
    a = ap.parse_args()
    torch.set_num_threads(1)
    tr, ho_e, ho_d, con = sources()
    print(f"train {len(tr['t'])} samples, contrast {len(con['t'])}, held out {len(ho_e['t'])} "
          f"+ {len(ho_d['t'])}", flush=True)  # fmt: skip
    meta = train_vlm(
        tr, a.out, steps=a.steps, batch=16, lr=a.lr, init="", extra=con, extra_frac=a.frac,
        head_w=5.0, progress=True, state_dir=a.out.parent / (a.out.name + "_state"),
        data_meta={"vln": "data/distill/vln_expert.npz + data/vln_dagger/d_*.npz (train)",
                   "contrast": "data/vln_dagger/contrast.npz", "held_out": "last 5 % episodes"},
    )  # fmt: skip
    print(json.dumps({k: meta[k] for k in ("first_loss", "final_loss") if k in meta}))
