"""python docs/recipes/2026-12-18g/vlm_heldout.py VLM [VLM ...]

Greedy answers of each VLM ("" = shipped) on the held-out samples of train_vlm_dagger.py (the
expert's and the on-policy DAgger states): head clause right, "stop" said when the label does
not (false stop) and missed, target-visible precision / recall."""

import sys

import numpy as np
import torch

from sparkd.models.vlm import VlmReasoner
from sparkd.train.vlm import VlmBatcher

sys.path.insert(0, "docs/recipes/2026-12-18g")
from train_vlm_dagger import sources

torch.set_num_threads(1)
_, ho_e, ho_d, _ = sources()
for path in sys.argv[1:]:
    r = VlmReasoner.load(path or None)
    for name, ho in (("expert", ho_e), ("dagger", ho_d)):
        b = VlmBatcher(ho, r.tokenizer, r.cfg)
        pred = []
        for s in range(0, b.n, 64):
            idx = np.arange(s, min(s + 64, b.n))
            frames, prompt, _ = b.batch(idx, np.zeros(len(idx), bool))
            toks, _ = r.model.greedy(frames, prompt, 33, r.tokenizer.eos_id, r.tokenizer.pad_id)
            pred += [r.tokenizer.decode(t.tolist()) for t in toks]
        lab = [str(x) for x in ho["answer"]]
        head = np.mean([p.split(" . ")[0] == q.split(" . ")[0] for p, q in zip(pred, lab, strict=True)])
        ps = np.array([p.endswith("is stop") for p in pred])
        ls = np.array([q.endswith("is stop") for q in lab])
        pv = np.array([" visible " in f" {p} " and "not visible" not in p for p in pred])
        lv = np.array([" visible " in f" {q} " and "not visible" not in q for q in lab])
        print(f"{path or 'shipped'} {name} n={len(lab)}: head {100 * head:.1f} %, "
              f"false stop {100 * (ps & ~ls).mean():.1f} % of samples "
              f"(said {ps.sum()}, label {ls.sum()}, both {(ps & ls).sum()}), "
              f"visible precision {(pv & lv).sum() / max(1, pv.sum()):.2f} "
              f"recall {(pv & lv).sum() / max(1, lv.sum()):.2f}", flush=True)  # fmt: skip
