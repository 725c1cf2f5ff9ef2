"""python docs/recipes/2026-12-18/paired.py BASE.json NEW.json

Paired bootstrap (5000 resamples, seed 0) of SR and Col between two per-episode files in the
docs/results/f3_val format ({"rows": {"<seed>": [success, collision, ...]}}), on the episodes
both have."""

import json
import sys

import numpy as np

base = json.load(open(sys.argv[1]))["rows"]
new = json.load(open(sys.argv[2]))["rows"]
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
