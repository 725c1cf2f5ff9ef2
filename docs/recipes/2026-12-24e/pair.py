"""python docs/recipes/2026-12-24e/pair.py A.json[,A2.json] B.json[,B2.json]

Paired comparison of two runs of the same episodes from their `save_rows` files (per_ep rows:
success, collision, NE, end reason, ...): SR and Col of each, B − A with a 95 % paired bootstrap
CI (10 000 resamples, seed 0), the end reasons and the flips."""

import json, sys, collections
import numpy as np


def load(ps):
    rows = []
    for p in ps.split(","):
        rows += json.load(open(p))["per_ep"]
    return rows


a, b = load(sys.argv[1]), load(sys.argv[2])
assert len(a) == len(b), (len(a), len(b))
rng = np.random.default_rng(0)
for j, name in ((0, "SR"), (1, "Col")):
    x = np.array([r[j] for r in a], float) * 100
    y = np.array([r[j] for r in b], float) * 100
    idx = rng.integers(len(a), size=(10000, len(a)))
    d = (y - x)[idx].mean(axis=1)
    print(
        f"{name}: {x.mean():.1f} -> {y.mean():.1f}  diff {y.mean() - x.mean():+.1f} [{np.percentile(d, 2.5):+.1f}, {np.percentile(d, 97.5):+.1f}]"
    )
print("ends A", collections.Counter(r[3] for r in a), "B", collections.Counter(r[3] for r in b))
print(
    "flips up",
    sum(1 for r, s in zip(a, b) if s[0] > r[0]),
    "down",
    sum(1 for r, s in zip(a, b) if s[0] < r[0]),
)
