"""python docs/recipes/2026-12-21e/paired.py A.json B.json

Paired comparison of two per-episode result files (`vln_eval.py`'s rows): SR and Col of each on
their common episodes, B − A with a 95 % bootstrap interval (10 000 resamples, seed 0), and the
episodes that flip."""

import json
import sys

import numpy as np

a, b = (json.load(open(p))["rows"] for p in sys.argv[1:3])
keys = sorted(set(a) & set(b), key=int)
sa, sb = (np.array([r[k][0] for k in keys], float) for r in (a, b))
ca, cb = (np.array([r[k][1] for k in keys], float) for r in (a, b))
rng = np.random.default_rng(0)
idx = rng.integers(len(keys), size=(10000, len(keys)))
for name, x, y in (("SR", sa, sb), ("Col", ca, cb)):
    d = (y - x)[idx].mean(1) * 100
    lo, hi = np.percentile(d, [2.5, 97.5])
    print(f"{name}: A {100 * x.mean():.1f}  B {100 * y.mean():.1f}  B-A {100 * (y - x).mean():+.1f} [{lo:+.1f}, {hi:+.1f}]  (n={len(keys)})")
up = [k for k in keys if b[k][0] > a[k][0]]
down = [k for k in keys if b[k][0] < a[k][0]]
print(f"B wins {len(up)}: {' '.join(up)}\nB loses {len(down)}: {' '.join(down)}")
ends = lambda r: {e: sum(r[k][3] == e for k in keys) for e in ("stop", "timeout", "collision")}  # noqa: E731
print("ends A", ends(a), "B", ends(b))
