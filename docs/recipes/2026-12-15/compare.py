"""python docs/recipes/2026-12-15/compare.py BASE_GLOB VARIANT_GLOB

Paired SR / Col over the episodes both runs finished. Either side: `pn_diag.py` logs (one JSON
object per line) or `pn_eval.py` logs ("index success collision geo_end end_reason stuck_s").
95 % CI of the SR/Col difference by a paired bootstrap (10 000 resamples, seed 0).
"""

import glob
import json
import sys

import numpy as np


def load(pattern: str) -> dict[int, tuple[int, int, str]]:
    out = {}
    for path in sorted(glob.glob(pattern)):
        for line in open(path):
            line = line.strip()
            if line.startswith("{") and '"i"' in line:
                r = json.loads(line)
                out[r["i"]] = (int(r["success"]), int(r["collision"]), r["end"])
            elif line and line[0].isdigit():
                p = line.split()
                out[int(p[0])] = (int(p[1]), int(p[2]), p[4])
    return out


a, b = load(sys.argv[1]), load(sys.argv[2])
ids = sorted(set(a) & set(b))
sa = np.array([a[i][0] for i in ids]); sb = np.array([b[i][0] for i in ids])  # fmt: skip
ca = np.array([a[i][1] for i in ids]); cb = np.array([b[i][1] for i in ids])  # fmt: skip
rng = np.random.default_rng(0)
k = rng.integers(0, len(ids), (10000, len(ids)))
for name, x, y in (("SR", sa, sb), ("Col", ca, cb)):
    d = (y - x)[k].mean(1) * 100
    print(f"{name}: base {100 * x.mean():.1f}  variant {100 * y.mean():.1f}  "
          f"diff {100 * (y - x).mean():+.1f} [{np.percentile(d, 2.5):+.1f}, {np.percentile(d, 97.5):+.1f}]"
          f"  (n={len(ids)})")  # fmt: skip
to = sum(a[i][2] == "timeout" for i in ids), sum(b[i][2] == "timeout" for i in ids)
print(f"timeouts: base {to[0]}  variant {to[1]}")
print("flips +:", [i for i in ids if b[i][0] > a[i][0]])
print("flips -:", [i for i in ids if b[i][0] < a[i][0]])
