"""python docs/recipes/2026-12-24i/hold_pair.py

The 00:55 UTC rule, paired: arm A (shipped) against arm B (room extents with the hold) on the 235
acting episodes of fresh val 3120..3599; the other 245 of the 480 are zero differences by
construction. 95 % paired bootstrap CIs (10 000 resamples, seed 0), as confirm_pair.py. In
the arms' line, "extents" names arm B (the extents with the hold).
"""

import glob
import runpy
from pathlib import Path

here = Path(__file__).parent
cp = runpy.run_path(str(here / "confirm_pair.py"), run_name="confirm_pair")  # its helpers
V = cp["V"]
acting = sorted(int(x) for k in (0, 1) for x in open(f"{V}/episodes_3120_{k}.txt").read().split())
assert acting == [int(x) for x in open(f"{V}/acting_3120.txt").read().split()]
# each arm's logs: the two lists' and, since the 2026-12-25 rerun of what a shutdown cut short,
# the missing episodes' (val_3120_{arm}_{k}{a,b}.log); `lines` asserts no episode is there twice
a = cp["lines"](sorted(glob.glob(f"{V}/val_3120_shipped_[01]*.log")))
b = cp["lines"](sorted(glob.glob(f"{V}/val_3120_hold_[01]*.log")))
assert sorted(a) == sorted(b) == acting, "both arms must hold exactly the acting episodes"
pairs = [(a[e], b[e]) for e in acting]
met = cp["report"]("block 3120..3599, hold", pairs, 480 - len(acting))
cp["arms"]("acting", pairs)
print(f"rule {'MET' if met else 'NOT met'}")
