"""python docs/recipes/2026-12-21c/stop_sim.py TRACE.json[,TRACE2.json ...] [R ...]

Exact replay of the stop rule "stop at the first plan tick where the straight-line distance to
the goal is below r" on the per-tick records of `stop_trace.py` (a larger r only ends the run
earlier; the run before that tick is unchanged). For each r: SR, Col, how many episodes change
(won, lost), and the stops whose geodesic distance exceeds the success radius (wrong stops).
r = 0.6 must reproduce the recorded results (the shipped STOP_RADIUS) — printed as a check.
"""

import json
import sys

import numpy as np

paths = sys.argv[1].split(",")
radii = [float(x) for x in sys.argv[2:]] or [0.6, 0.7, 0.8, 0.9, 0.95]
eps: dict = {}
for p in paths:
    eps.update(json.load(open(p))["episodes"])


def replay(e: dict, r: float) -> tuple[int, int]:
    """(success, collision) under radius r."""
    for _tick, euclid, geo in e["ticks"]:
        if euclid < r:
            return int(geo <= e["radius"]), 0
    if e["end"] == "stop":  # the recorded stop happened below 0.6 <= r: covered above
        return e["success"], e["collision"]
    return e["success"], e["collision"]


print(f"{len(eps)} episodes from {paths}")
base = {k: (e["success"], e["collision"]) for k, e in eps.items()}
print(f"{'r':>5} {'SR %':>6} {'Col %':>6} {'won':>4} {'lost':>4} {'wrong stops':>11}")
for r in radii:
    res = {k: replay(e, r) for k, e in eps.items()}
    sr = 100 * np.mean([s for s, _ in res.values()])
    col = 100 * np.mean([c for _, c in res.values()])
    won = sum(res[k][0] > base[k][0] for k in eps)
    lost = sum(res[k][0] < base[k][0] for k in eps)
    wrong = 0
    for e in eps.values():
        for _t, euclid, geo in e["ticks"]:
            if euclid < r:
                wrong += int(geo > e["radius"])
                break
    print(f"{r:5.2f} {sr:6.1f} {col:6.1f} {won:4d} {lost:4d} {wrong:11d}")
