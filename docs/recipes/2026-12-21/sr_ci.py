"""python docs/recipes/2026-12-21/sr_ci.py RUN.json [RUN.json ...]: SR and Col of each run's rows
with a 95 % bootstrap interval over episodes (5000 resamples, seed 0)."""

import json
import sys

import numpy as np

for path in sys.argv[1:]:
    with open(path) as f:
        rows = json.load(f)["rows"]
    rng = np.random.default_rng(0)
    out = []
    for col, name in ((0, "SR"), (1, "Col")):
        x = np.array([r[col] for r in rows.values()], float)
        boot = [x[rng.integers(0, len(x), len(x))].mean() for _ in range(5000)]
        lo, hi = np.percentile(boot, [2.5, 97.5]) * 100
        out.append(f"{name} {x.mean() * 100:.1f} [{lo:.1f}, {hi:.1f}]")
    print(f"{path}: {len(rows)} episodes, " + ", ".join(out))
