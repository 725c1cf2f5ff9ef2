"""python docs/recipes/2026-12-14/paired_test.py NAME=FILE[,FILE...] ... [--pairs A-B ...]

SR / Col with 95 % percentile-bootstrap CIs per named run (per-episode files of
pointnav_route.py or the 2026-12-13 ev_split.py, concatenated in order), then paired differences
A − B on the same episodes. 4 000 resamples, seed 0.
"""

import json
import sys
from pathlib import Path

import numpy as np

rng = np.random.default_rng(0)
runs: dict[str, np.ndarray] = {}
pairs: list[tuple[str, str]] = []
args = sys.argv[1:]
if "--pairs" in args:
    k = args.index("--pairs")
    pairs = [tuple(p.split("-", 1)) for p in args[k + 1 :]]  # type: ignore[misc]
    args = args[:k]
for a in args:
    name, files = a.split("=", 1)
    rows = [x[:2] for f in files.split(",") for x in json.loads(Path(f).read_text())["per_ep"]]
    runs[name] = np.array(rows, dtype=float) * 100.0


def ci(x: np.ndarray) -> tuple[float, float]:
    idx = rng.integers(0, len(x), (4000, len(x)))
    lo, hi = np.percentile(x[idx].mean(axis=1), [2.5, 97.5])
    return round(float(lo), 1), round(float(hi), 1)


for name, x in runs.items():
    print(f"{name:14s} n={len(x)}  SR {x[:, 0].mean():5.1f} {ci(x[:, 0])}  "
          f"Col {x[:, 1].mean():5.1f} {ci(x[:, 1])}")  # fmt: skip
for a, b in pairs:
    d = runs[a] - runs[b]
    print(
        f"{a} − {b}: SR {d[:, 0].mean():+.1f} {ci(d[:, 0])}  Col {d[:, 1].mean():+.1f} {ci(d[:, 1])}"
    )
