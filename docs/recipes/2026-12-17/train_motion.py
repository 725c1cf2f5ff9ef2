"""python docs/recipes/2026-12-17/train_motion.py OUT STEPS LR MOTION DATA.npz [DATA.npz ...]

Fine-tunes the shipped planner (stage 5) on the given PointNav data files; MOTION=1 widens it to
the motion input first (`sparkd.models.planner.with_motion`: the previous depth frame and the
odometry of 0.5 s, zero-initialised so it starts as the shipped planner), MOTION=0 is the
control on the same data. Batch 48, seed 5, one torch thread.
"""

import json
import logging
import sys
from pathlib import Path

import torch

from sparkd.train.data import load
from sparkd.train.planner import concat, train_planner

logging.basicConfig(level=logging.INFO)
torch.set_num_threads(1)
out, steps, lr, motion = Path(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), sys.argv[4] == "1"
files = sys.argv[5:]
data = concat([load(f) for f in files])
meta = train_planner(
    data,
    out,
    steps=steps,
    batch=48,
    lr=lr,
    seed=5,
    init="",
    motion=motion,
    progress=True,
    data_meta={"files": files, "samples": len(data["t"])},
    state_dir=out.parent,
)
print(json.dumps({k: meta[k] for k in ("first_loss", "final_loss", "samples")}))
