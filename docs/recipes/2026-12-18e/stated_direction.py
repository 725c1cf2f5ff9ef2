"""python docs/recipes/2026-12-18e/stated_direction.py N OFFSET [SPLIT]

At the start pose of N VLN episodes whose instruction states a direction ("Turn right and ...",
"... is to your left"), how the VLM's first "head ..." clause (one frame, greedy) compares with
the stated direction, and how the label it was trained on (the path's bearing) does.
"""

import collections
import math
import sys

import numpy as np
import torch

from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import stated_direction
from sparkd.sim.world import World
from sparkd.train.data import find_target, reasoning_labels

CLASS = {"sharp left": "left", "left": "left", "ahead": "ahead", "right": "right",
         "sharp right": "right", "back": "behind", "stop": "stop"}  # fmt: skip

torch.set_num_threads(1)
n, off = int(sys.argv[1]), int(sys.argv[2])
split = sys.argv[3] if len(sys.argv) > 3 else "val"
reasoner = VlmReasoner.load()
count: collections.Counter = collections.Counter()
for spec in make_episodes("vln", split, n, seed_offset=off):
    stated = stated_direction(spec.instruction)
    if stated is None:
        count["no stated direction"] += 1
        continue
    world = World(spec)
    obs = world.observe()
    text = " ".join(s.text for s in reasoner.generate(np.stack([obs.rgb]), spec.instruction))
    vlm = CLASS[text.split(" . ")[0].removeprefix("head ")]
    half_fov = math.radians(world.settings.sim.fov_deg) / 2
    label = CLASS[reasoning_labels(world, find_target(spec, world.scene), half_fov).answer().split(" . ")[0].removeprefix("head ")]  # fmt: skip
    count["stated"] += 1
    count["vlm == stated"] += vlm == stated
    count["label == stated"] += label == stated
    count["vlm == label"] += vlm == label
    count[f"stated {stated}: vlm {vlm}"] += 1
stated_n = count["stated"]
print(f"{n} episodes, {stated_n} with a stated direction")
for k in ("vlm == stated", "label == stated", "vlm == label"):
    print(f"  {k}: {count[k]} / {stated_n} = {count[k] / max(1, stated_n):.2f}")
for k in sorted(k for k in count if k.startswith("stated ")):
    print(f"  {k}: {count[k]}")
