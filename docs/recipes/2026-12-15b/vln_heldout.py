"""Answer accuracy (exact / head clause / action clause) of VLMs on the held-out 5 % of the
regenerated train_vln episodes (first 200 samples, as train_vlm's `val`).

.venv/bin/python docs/recipes/2026-12-15b/vln_heldout.py "" data/vln3/vlm_a ...   ("" = shipped)
"""

import sys

import numpy as np
import torch

from sparkd.models.vlm import VlmReasoner
from sparkd.train.data import load
from sparkd.train.vlm import VlmBatcher, answer_accuracy

torch.set_num_threads(1)
vln = load("data/vln3/d/train_vln.npz")
ep = vln["episode"]
cut = int(ep.max() * 0.95)
va = {k: v[ep >= cut] for k, v in vln.items() if len(v) == len(ep)}
for path in sys.argv[1:]:
    r = VlmReasoner.load(path or None)
    b = VlmBatcher(va, r.tokenizer, r.cfg)
    print(path or "shipped", answer_accuracy(r, b, np.arange(min(200, b.n))), flush=True)
