"""python data/cand2/paired.py RESULTS.jsonl : SR/Col per method with 95% CIs and paired diffs."""
import sys, json
import numpy as np
from sparkd.bench.metrics import bootstrap_ci, paired_bootstrap_diff
rows = [json.loads(x) for x in open(sys.argv[1])]
by = {}
for r in rows:
    by.setdefault((r["method"], r["mode"]), {})[r["seed"]] = r
out = {}
for (m, mode), d in sorted(by.items()):
    sr = [d[s]["SR"] for s in sorted(d)]; col = [d[s]["Col"] for s in sorted(d)]
    out[f"{m}/{mode}"] = {"episodes": len(d), "SR": float(np.mean(sr)), "SR_ci": bootstrap_ci(sr), "Col": float(np.mean(col)), "Col_ci": bootstrap_ci(col),
                          "NE": float(np.mean([d[s]["NE"] for s in d])), "SPL": float(np.mean([d[s]["SPL"] for s in d]))}
def pair(a, b, key):
    da, db = by[a], by[b]; seeds = sorted(set(da) & set(db))
    return {"n": len(seeds), **paired_bootstrap_diff([da[s][key] for s in seeds], [db[s][key] for s in seeds])}
keys = list(by)
for a in keys:
    for b in keys:
        if a < b and a[1] == b[1]:
            for key in ("SR", "Col"):
                out[f"{a[0]}-{b[0]}/{a[1]}/{key}"] = pair(a, b, key)
print(json.dumps(out, indent=1))
