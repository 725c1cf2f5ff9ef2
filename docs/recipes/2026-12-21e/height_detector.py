"""python docs/recipes/2026-12-21e/height_detector.py TRAIN.npz HELD.npz STEPS OUT_DIR

Fine-tune the shipped target detector with the height channel (`with_height_channel`: the new
input starts at zero weight) on TRAIN (`gen_detector_data("train", 250, 100, seed=23,
hard=0.4)`: 40 % of the queries are near misses, a shown object's colour with another name or
its name with another colour), lr 1e-3, batch 64, one thread; held-out figures on HELD (val
scenes). Writes the checkpoint to OUT_DIR."""

import json
import sys

import torch

from sparkd.models.detector import TargetDetector
from sparkd.train.detector import load_detector_data, train_detector, with_height_channel

torch.set_num_threads(1)
train, held = load_detector_data(sys.argv[1]), load_detector_data(sys.argv[2])
steps, out = int(sys.argv[3]), sys.argv[4]
init = with_height_channel(TargetDetector.load())
det, meta = train_detector(train, steps, held=held, init=init, lr=1e-3, progress=False, log_every=100,
                           data_meta={"split": "train", "recipe": "docs/recipes/2026-12-21e/height_detector.py"})  # fmt: skip
det.save(out, train_meta=meta)
print(json.dumps(meta.get("held_out"), indent=1))
