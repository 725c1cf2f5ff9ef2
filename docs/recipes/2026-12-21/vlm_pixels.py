"""python docs/recipes/2026-12-21/vlm_pixels.py DATA.npz OUT_DIR [STEPS [LR]]

Fine-tune the shipped VLM on VLN data whose reasoning answers say "visible" by the camera's pixels
(`sparkd train data --visibility pixels`; here `generate("vln", "train", 250, ...,
DataSettings(seed=0, visibility="pixels"))`: the shipped VLM's own 250 train episodes, relabelled).
The last 5 % of episodes are held out as in `sparkd train vlm`. A candidate, not shipped.
"""

import sys
from pathlib import Path

import numpy as np
import torch

from sparkd.train.data import load
from sparkd.train.vlm import train_vlm

torch.set_num_threads(1)
path, out = sys.argv[1], Path(sys.argv[2])
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 1500
lr = float(sys.argv[4]) if len(sys.argv) > 4 else 5e-4
vln = load(path)
ep = vln["episode"]
cut = int(ep.max() * 0.95)
train = {k: v[ep < cut] for k, v in vln.items() if len(v) == len(ep)}
val = {k: v[ep >= cut] for k, v in vln.items() if len(v) == len(ep)}
print(f"{len(train['t'])} train samples, {len(val['t'])} held out; visible in labels "
      f"{np.mean(['not visible' not in str(a) for a in vln['answer']]):.3f}")  # fmt: skip
meta = train_vlm(train, out, steps=steps, lr=lr, init="", val=val, progress=False,
                 state_dir=out / "state", data_meta={"files": [path], "visibility": "pixels"})  # fmt: skip
print(meta)
