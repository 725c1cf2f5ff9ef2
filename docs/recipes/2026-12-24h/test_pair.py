"""python docs/recipes/2026-12-24h/test_pair.py

The test shot paired two ways: against today's shipped stack (its 87 reruns where the extents
acted, arm B's own lines elsewhere, which are the shipped code path unchanged) and against the
2026-12-23 shipped test logs. 95 % paired bootstrap CIs (10 000 resamples, seed 0).
"""

import glob
import re

import numpy as np

T = "docs/results/f3_test/2026-12-24h"
OLD = ["docs/results/f3_test/2026-12-23b/test_vln_seek_fast_0.log",
       "docs/results/f3_test/2026-12-23b/test_vln_seek_fast_50.log",
       "docs/results/f3_test/2026-12-23c/test_vln_seek_fast_100.log",
       "docs/results/f3_test/2026-12-23c/test_vln_seek_fast_150.log"]  # fmt: skip


def lines(paths: list[str]) -> dict[int, tuple[int, int, str]]:
    out = {}
    for p in paths:
        for line in open(p):
            m = re.match(r"^(\d+) (\d) (\d) ([\d.]+) (\w+)", line)
            if m:
                out[int(m.group(1))] = (int(m.group(2)), int(m.group(3)), m.group(5))
    return out


def ci(d: np.ndarray) -> tuple[float, float, float]:
    rng = np.random.default_rng(0)
    bs = [d[rng.integers(0, len(d), len(d))].mean() for _ in range(10000)]
    return 100 * d.mean(), 100 * np.percentile(bs, 2.5), 100 * np.percentile(bs, 97.5)


b = lines(sorted(glob.glob(f"{T}/test_vln_extents_*.log")))
now = lines(sorted(glob.glob(f"{T}/test_vln_shipped_now_*.log")))
used = sorted(int(x) for x in open(f"{T}/extents_used_episodes.txt").read().split())
assert sorted(now) == used, "the reruns must be exactly the episodes where the extents acted"
today = {e: now.get(e, b[e]) for e in b}
for name, a in (("today's shipped", today), ("2026-12-23 logs", lines(OLD))):
    ends = {k: sum(v[2] == k for v in a.values()) for k in ("stop", "timeout", "collision")}
    sr, col = (ci(np.array([b[e][k] - a[e][k] for e in sorted(a)], float)) for k in (0, 1))
    up = sum(a[e][0] < b[e][0] for e in a)
    down = sum(a[e][0] > b[e][0] for e in a)
    print(f"vs {name}: A SR {100 * np.mean([v[0] for v in a.values()]):.1f} Col "
          f"{100 * np.mean([v[1] for v in a.values()]):.1f} {ends}")  # fmt: skip
    print(f"  dSR {sr[0]:+.1f} [{sr[1]:+.1f}, {sr[2]:+.1f}]  dCol {col[0]:+.1f} [{col[1]:+.1f}, "
          f"{col[2]:+.1f}]  {up} up, {down} down")  # fmt: skip
ends = {k: sum(v[2] == k for v in b.values()) for k in ("stop", "timeout", "collision")}
for name, a in (("today's shipped", today), ("room extents", b)):
    s = ci(np.array([v[0] for v in a.values()], float))
    print(f"{name}: SR {s[0]:.1f} [{s[1]:.1f}, {s[2]:.1f}] over {len(a)}")
print(f"B: {ends}")
