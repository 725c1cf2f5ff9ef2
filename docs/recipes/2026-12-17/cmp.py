"""Paired bootstrap of a variant's val logs against the shipped s1 baseline logs in /tmp/diag (see README.sh)."""

import json
import sys


def load_log(p):
    d = {}
    for l in open(p):
        x = l.split()
        if len(x) == 6 and x[0].isdigit():
            d[int(x[0])] = (int(x[1]), int(x[2]), x[4])
    return d


def load_arr(p):
    d = {}
    for l in open(p):
        if l.startswith("{"):
            r = json.loads(l)
            d[r["ep"]] = (int(r["success"]), int(r["col"]), r["end"])
    return d


base = load_arr("/tmp/diag/arr_s1.log")
base.update(load_log("/tmp/diag/val_base_40.log"))
var = {}
for p in sys.argv[1:]:
    var.update(load_log(p))
common = sorted(set(base) & set(var))
import numpy as np

b = np.array([base[e][0] for e in common])
v = np.array([var[e][0] for e in common])
bc = np.array([base[e][1] for e in common])
vc = np.array([var[e][1] for e in common])
rng = np.random.default_rng(0)
idx = rng.integers(len(common), size=(5000, len(common)))
d = (v - b)[idx].mean(1)
dc = (vc - bc)[idx].mean(1)
print(
    f"n={len(common)} base SR {b.mean() * 100:.1f} var SR {v.mean() * 100:.1f} dSR {100 * (v - b).mean():+.1f} [{100 * np.percentile(d, 2.5):+.1f},{100 * np.percentile(d, 97.5):+.1f}]  base Col {bc.mean() * 100:.1f} var Col {vc.mean() * 100:.1f} dCol {100 * (vc - bc).mean():+.1f} [{100 * np.percentile(dc, 2.5):+.1f},{100 * np.percentile(dc, 97.5):+.1f}]"
)
print(
    "timeouts base",
    sum(base[e][2] == "timeout" and not base[e][0] for e in common),
    "var",
    sum(var[e][2] == "timeout" and not var[e][0] for e in common),
)
