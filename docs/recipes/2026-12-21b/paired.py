"""python docs/recipes/2026-12-21b/paired.py A.json[,A2.json] B.json[,B2.json] [...]: SR and Col of
each closed-loop result (rows of the recipes' OUT files, joined over parts), with a bootstrap
95 % CI, and B − A (and every further file − A) paired on the episodes they share."""

import json
import sys

import numpy as np


def load(arg: str) -> dict:
    rows: dict = {}
    for path in arg.split(","):
        with open(path) as f:
            rows.update(json.load(f)["rows"])
    return rows


def ci(x: np.ndarray) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    b = [x[rng.integers(0, len(x), len(x))].mean() for _ in range(5000)]
    lo, hi = np.percentile(b, [2.5, 97.5]) * 100
    return round(float(lo), 1), round(float(hi), 1)


runs = [(a, load(a)) for a in sys.argv[1:]]
for name, r in runs:
    s = np.array([v[0] for v in r.values()])
    c = np.array([v[1] for v in r.values()])
    ends: dict[str, int] = {}
    for v in r.values():
        ends[v[3]] = ends.get(v[3], 0) + 1
    print(f"{name}: {len(r)} ep, SR {s.mean() * 100:.1f} {ci(s)}, Col {c.mean() * 100:.1f}, ends {ends}")
base_name, base = runs[0]
for name, r in runs[1:]:
    ks = sorted(set(base) & set(r), key=int)
    for col, what in ((0, "SR"), (1, "Col")):
        d = np.array([r[k][col] - base[k][col] for k in ks], float)
        print(f"{name} - {base_name}: {what} {d.mean() * 100:+.1f} {ci(d)} on {len(ks)} paired"
              + (f" (up {int((d > 0).sum())}, down {int((d < 0).sum())})" if col == 0 else ""))
