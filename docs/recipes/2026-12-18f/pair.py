"""Paired comparison of two `sparkd bench` results.jsonl files on their shared seeds.

python docs/recipes/2026-12-18f/pair.py BASE.jsonl OTHER.jsonl [METHOD [MODE]]
(prints OTHER − BASE with 95 % paired bootstrap CIs; rows filtered by method and mode if given)
"""

import json
import sys

import numpy as np

from sparkd.bench.metrics import paired_bootstrap_diff


def rows(path: str, method: str | None, mode: str | None) -> dict[int, dict]:
    with open(path) as f:
        return {
            r["seed"]: r
            for r in map(json.loads, f)
            if r and r["method"] == (method or r["method"]) and r["mode"] == (mode or r["mode"])
        }


method = sys.argv[3] if len(sys.argv) > 3 else None
mode = sys.argv[4] if len(sys.argv) > 4 else None
a, b = rows(sys.argv[1], method, mode), rows(sys.argv[2], method, mode)
common = sorted(set(a) & set(b))
print("paired episodes", len(common), "planner", {r.get("planner", "default") for r in b.values()})
for k in ("SR", "SPL", "Col", "NE"):
    xa = np.array([a[s][k] for s in common], float)
    xb = np.array([b[s][k] for s in common], float)
    d = paired_bootstrap_diff(xb, xa)
    print(
        f"{k}: base {np.nanmean(xa):.1f}  other {np.nanmean(xb):.1f}  "
        f"other - base {d['diff']:+.1f} [{d['lo']:+.1f}, {d['hi']:+.1f}]"
    )
