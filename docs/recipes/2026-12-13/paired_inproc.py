"""python docs/recipes/2026-12-13/paired_inproc.py A.json B.json [C.json]: SR/Col with 95 % CIs and
paired differences (same episodes, same order) of the ev_split.py outputs."""
import json
import sys

import numpy as np

from sparkd.bench.metrics import bootstrap_ci, paired_bootstrap_diff

runs = [json.load(open(f)) for f in sys.argv[1:]]
out = {}
for f, r in zip(sys.argv[1:], runs):
    pe = np.array(r["per_ep"], float) * 100
    out[f] = {"episodes": len(pe), "SR": pe[:, 0].mean(), "SR_ci": bootstrap_ci(pe[:, 0]),
              "Col": pe[:, 1].mean(), "Col_ci": bootstrap_ci(pe[:, 1]), "NE": r["NE"]}
for i in range(len(runs)):
    for j in range(i + 1, len(runs)):
        a, b = (np.array(runs[k]["per_ep"], float) * 100 for k in (i, j))
        for col, name in ((0, "SR"), (1, "Col")):
            out[f"{sys.argv[1 + i]} - {sys.argv[1 + j]} {name}"] = paired_bootstrap_diff(a[:, col], b[:, col])
print(json.dumps(out, indent=1))
