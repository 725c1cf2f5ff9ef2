"""python docs/recipes/2026-12-21/perception_paired.py BASE.json NEW.json

Precision, recall and F1 of two VLMs' "target visible" on the same samples (`vlm_perception.py`
OUT files), and the NEW − BASE differences with a bootstrap over episodes (5000 resamples, seed 0;
samples of one episode are correlated, so episodes are the unit).
"""

import json
import sys

import numpy as np


def prf(own: np.ndarray, lab: np.ndarray) -> np.ndarray:
    ok = (own >= 0) & (lab >= 0)
    p, lb = own[ok] > 0, lab[ok] > 0
    tp = float((p & lb).sum())
    prec, rec = tp / max(1.0, float(p.sum())), tp / max(1.0, float(lb.sum()))
    return np.array([prec, rec, 2 * prec * rec / max(1e-9, prec + rec)])


with open(sys.argv[1]) as f:
    a = json.load(f)
with open(sys.argv[2]) as f:
    b = json.load(f)
assert a["episode"] == b["episode"] and a["label"] == b["label"], "not the same samples"
ep, lab = np.array(a["episode"]), np.array(a["label"])
oa, ob = np.array(a["own"]), np.array(b["own"])
eps = np.unique(ep)
rows = {e: np.flatnonzero(ep == e) for e in eps}
rng = np.random.default_rng(0)
diffs = []
for _ in range(5000):
    idx = np.concatenate([rows[e] for e in rng.choice(eps, len(eps))])
    diffs.append(prf(ob[idx], lab[idx]) - prf(oa[idx], lab[idx]))
lo, hi = np.percentile(np.array(diffs), [2.5, 97.5], axis=0)
base, new = prf(oa, lab), prf(ob, lab)
print(f"{len(lab)} samples of {len(eps)} episodes")
for i, name in enumerate(("precision", "recall", "F1")):
    print(
        f"{name}: {base[i]:.3f} -> {new[i]:.3f}, diff {new[i] - base[i]:+.3f} [{lo[i]:+.3f}, {hi[i]:+.3f}]"
    )
