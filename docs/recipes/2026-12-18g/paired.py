"""python docs/recipes/2026-12-18g/paired.py BASE.json NEW.json

Paired bootstrap (5000 resamples, seed 0) of SR and Col between two vln_reasoner_bound.py
outputs ({"rows": {seed: [success, collision, ne, end, ...]}}) on the episodes both have."""

import json
import sys
from collections import Counter

import numpy as np

with open(sys.argv[1]) as f:
    base = json.load(f)["rows"]
with open(sys.argv[2]) as f:
    new = json.load(f)["rows"]
ids = sorted(set(base) & set(new), key=int)
rng = np.random.default_rng(0)
print(f"{len(ids)} paired episodes")
for col, name in ((0, "SR"), (1, "Col")):
    a = np.array([new[i][col] for i in ids], float)
    b = np.array([base[i][col] for i in ids], float)
    d = a - b
    boot = [d[rng.integers(0, len(d), len(d))].mean() for _ in range(5000)]
    lo, hi = np.percentile(boot, [2.5, 97.5]) * 100
    print(f"{name}: {a.mean() * 100:.1f} vs {b.mean() * 100:.1f}  "
          f"diff {d.mean() * 100:+.1f} [{lo:+.1f}, {hi:+.1f}]  "
          f"(new higher in {int((d > 0).sum())}, lower in {int((d < 0).sum())})")
for name, rows in (("base", base), ("new", new)):
    ne = np.mean([rows[i][2] for i in ids])
    print(f"{name}: NE {ne:.2f} m, ends {dict(Counter(rows[i][3] for i in ids))}")
