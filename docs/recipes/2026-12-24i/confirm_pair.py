"""python docs/recipes/2026-12-24i/confirm_pair.py

The 23:44 UTC confirmation of the room extents, paired: this block (fresh val 2520..2999, the
215 acting episodes run in both arms, the 265 others zero differences by construction), the
2026-12-24h block (val 2280..2519, all 240 run in both arms) and their pool (720). 95 % paired
bootstrap CIs (10 000 resamples, seed 0), as ../2026-12-24h/test_pair.py.
"""

import re

import numpy as np

V = "docs/results/f3_val/2026-12-24i"
H = "docs/results/f3_val/2026-12-24h"


def lines(paths: list[str]) -> dict[int, tuple[int, int, str]]:
    out: dict[int, tuple[int, int, str]] = {}
    for p in paths:
        for line in open(p):
            m = re.match(r"^(\d+) (\d) (\d) ([\d.]+) (\w+)", line)
            if m:
                e = int(m.group(1))
                assert e not in out, f"episode {e} twice in {paths}"
                out[e] = (int(m.group(2)), int(m.group(3)), m.group(5))
    return out


def ci(d: np.ndarray) -> tuple[float, float, float]:
    rng = np.random.default_rng(0)
    bs = [d[rng.integers(0, len(d), len(d))].mean() for _ in range(10000)]
    return 100 * d.mean(), 100 * np.percentile(bs, 2.5), 100 * np.percentile(bs, 97.5)


def report(name: str, pairs: list[tuple[tuple[int, int, str], tuple[int, int, str]]], extra: int) -> bool:
    """`extra` more pairs whose difference is zero (the episodes where the extents do nothing)."""
    d = {k: np.array([y[k] - x[k] for x, y in pairs] + [0] * extra, float) for k in (0, 1)}
    sr, col = ci(d[0]), ci(d[1])
    up = sum(x[0] < y[0] for x, y in pairs)
    down = sum(x[0] > y[0] for x, y in pairs)
    met = sr[0] >= 0 and col[0] <= 0 and (sr[1] > 0 or col[2] < 0)
    print(f"{name} ({len(pairs) + extra} paired): dSR {sr[0]:+.1f} [{sr[1]:+.1f}, {sr[2]:+.1f}]  "
          f"dCol {col[0]:+.1f} [{col[1]:+.1f}, {col[2]:+.1f}]  {up} up, {down} down  "
          f"rule {'MET' if met else 'not met'}")  # fmt: skip
    return met


def arms(name: str, pairs: list[tuple[tuple[int, int, str], tuple[int, int, str]]]) -> None:
    for arm, i in (("shipped", 0), ("extents", 1)):
        s = ci(np.array([p[i][0] for p in pairs], float))
        c = 100 * np.mean([p[i][1] for p in pairs])
        ends = {k: sum(p[i][2] == k for p in pairs) for k in ("stop", "timeout", "collision")}
        print(f"  {name} {arm}: SR {s[0]:.1f} [{s[1]:.1f}, {s[2]:.1f}] Col {c:.1f} over {len(pairs)} {ends}")


if __name__ == "__main__":
    acting = sorted(int(x) for k in (0, 1) for x in open(f"{V}/episodes_{k}.txt").read().split())
    a = lines([f"{V}/val_shipped_{k}.log" for k in (0, 1)])
    b = lines([f"{V}/val_extents_{k}.log" for k in (0, 1)])
    assert sorted(a) == sorted(b) == acting, "both arms must hold exactly the acting episodes"
    ha = lines([f"{H}/val_{o}_shipped.log" for o in (2280, 2400)])
    hb = lines([f"{H}/val_{o}_extents.log" for o in (2280, 2400)])
    assert sorted(ha) == sorted(hb) == list(range(2280, 2520))
    zeros = 480 - len(acting)
    block = [(a[e], b[e]) for e in acting]
    h_all = [(ha[e], hb[e]) for e in sorted(ha)]
    h_act = [int(x) for x in open(f"{V}/acting_2280.txt").read().split()]
    assert all(ha[e] == hb[e] for e in ha if e not in h_act), "a line differs where the extents do nothing"
    met_block = report("block 2520..2999", block, zeros)
    arms("block acting", block)
    report("2026-12-24h 2280..2519", h_all, 0)
    met_pool = report("pool 2280..2999", h_all + block, zeros)
    arms("pool acting", [(ha[e], hb[e]) for e in h_act] + block)
    print(f"confirmation {'MET' if met_block and met_pool else 'NOT met'} (the block and the pool must both meet the rule)")
