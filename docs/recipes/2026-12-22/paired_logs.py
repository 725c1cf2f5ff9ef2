"""python docs/recipes/2026-12-22/paired_logs.py A.log B.log

Paired comparison of two runs of the same episodes from their `episode_line` logs (seed,
success, collision, NE, end reason): SR and Col of each, B − A with a 95 % paired bootstrap CI
(10 000 resamples, seed 0), flips, and the end reasons."""

import collections
import sys

import numpy as np


def load(path: str) -> dict[str, tuple[int, int, str]]:
    rows = {}
    with open(path) as fh:
        for line in fh:
            f = line.split()
            if len(f) >= 5 and f[0].isdigit():
                rows[f[0]] = (int(f[1]), int(f[2]), f[4])
    return rows


a, b = load(sys.argv[1]), load(sys.argv[2])
keys = sorted(set(a) & set(b))
rng = np.random.default_rng(0)
for j, name in ((0, "SR"), (1, "Col")):
    x = np.array([a[k][j] for k in keys], float) * 100
    y = np.array([b[k][j] for k in keys], float) * 100
    idx = rng.integers(len(keys), size=(10000, len(keys)))
    d = (y - x)[idx].mean(axis=1)
    lo, hi = np.percentile(d, [2.5, 97.5])
    print(f"{name}: A {x.mean():.1f}  B {y.mean():.1f}  B-A {y.mean() - x.mean():+.1f} [{lo:+.1f}, {hi:+.1f}]  (n={len(keys)})")
up = sum(b[k][0] > a[k][0] for k in keys)
down = sum(b[k][0] < a[k][0] for k in keys)
print(f"flips: {up} up, {down} down")
print("A:", dict(collections.Counter(a[k][2] for k in keys)))
print("B:", dict(collections.Counter(b[k][2] for k in keys)))
