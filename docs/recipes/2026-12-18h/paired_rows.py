"""Paired comparison of two benchmark result files, row by row (same episode, method and mode).

.venv/bin/python docs/recipes/2026-12-18h/paired_rows.py BASE.jsonl NEW.jsonl [TASK]

For every (method, mode) cell both files complete, and for each method pooled over the modes:
SR and Col of each file and the paired NEW − BASE difference with a 95 % bootstrap CI (5000
resamples over episodes, seed 0), plus how the episodes ended.
"""

import json
import sys
from collections import Counter, defaultdict

import numpy as np

base_path, new_path = sys.argv[1:3]
task = sys.argv[3] if len(sys.argv) > 3 else "vln"


def rows(path: str) -> dict[tuple[str, str, int], dict]:
    out = {}
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            if r["task"] == task:
                out[(r["method"], r["mode"], int(r["seed"]))] = r
    return out


def ci(d: np.ndarray) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    idx = rng.integers(0, len(d), (5000, len(d)))
    m = d[idx].mean(1)
    return float(np.percentile(m, 2.5)), float(np.percentile(m, 97.5))


a, b = rows(base_path), rows(new_path)
keys = sorted(set(a) & set(b))
cells: dict[tuple[str, str], list] = defaultdict(list)
for k in keys:
    cells[k[:2]].append(k)
    cells[(k[0], "both")].append(k)
print(f"{len(keys)} paired rows ({task}); base {base_path}, new {new_path}")
print(
    "| method | mode | N | SR base | SR new | SR new − base [95 % CI] | Col base | Col new | Col new − base [95 % CI] | ends base → new |"
)
print("|---|---|---|---|---|---|---|---|---|---|")
summary = {}
for (method, mode), ks in sorted(cells.items()):
    out = {}
    for m in ("SR", "Col"):
        x = np.array([a[k][m] > 0 for k in ks], float) * 100
        y = np.array([b[k][m] > 0 for k in ks], float) * 100
        lo, hi = ci(y - x)
        out[m] = (x.mean(), y.mean(), (y - x).mean(), lo, hi)
    ends_a = Counter(a[k]["end_reason"] for k in ks)
    ends_b = Counter(b[k]["end_reason"] for k in ks)
    e = ", ".join(
        f"{r} {ends_a.get(r, 0)}→{ends_b.get(r, 0)}" for r in sorted(set(ends_a) | set(ends_b))
    )
    s, c = out["SR"], out["Col"]
    print(
        f"| {method} | {mode} | {len(ks)} | {s[0]:.1f} | {s[1]:.1f} | {s[2]:+.1f} [{s[3]:+.1f}, {s[4]:+.1f}] "
        f"| {c[0]:.1f} | {c[1]:.1f} | {c[2]:+.1f} [{c[3]:+.1f}, {c[4]:+.1f}] | {e} |"
    )
    summary[f"{method}/{mode}"] = {"n": len(ks), "SR": out["SR"], "Col": out["Col"]}
print(json.dumps({"paired": summary}))
