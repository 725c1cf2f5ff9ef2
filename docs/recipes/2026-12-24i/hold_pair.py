"""python docs/recipes/2026-12-24i/hold_pair.py

The 00:55 UTC rule, paired: arm A (shipped) against arm B (room extents with the hold) on the 235
acting episodes of fresh val 3120..3599; the other 245 of the 480 are zero differences by
construction. 95 % paired bootstrap CIs (10 000 resamples, seed 0), as confirm_pair.py.
"""

import runpy
from pathlib import Path

here = Path(__file__).parent
cp = runpy.run_path(str(here / "confirm_pair.py"), run_name="confirm_pair")  # its helpers
V = cp["V"]
acting = sorted(int(x) for k in (0, 1) for x in open(f"{V}/episodes_3120_{k}.txt").read().split())
assert acting == [int(x) for x in open(f"{V}/acting_3120.txt").read().split()]
a = cp["lines"]([f"{V}/val_3120_shipped_{k}.log" for k in (0, 1)])
b = cp["lines"]([f"{V}/val_3120_hold_{k}.log" for k in (0, 1)])
assert sorted(a) == sorted(b) == acting, "both arms must hold exactly the acting episodes"
pairs = [(a[e], b[e]) for e in acting]
met = cp["report"]("block 3120..3599, hold", pairs, 480 - len(acting))
cp["arms"]("acting", pairs)
print(f"rule {'MET' if met else 'NOT met'}")
