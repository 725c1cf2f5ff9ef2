"""python docs/recipes/2026-12-24i/hold_confirm_pair.py

The 06:00 UTC confirmation of the extents with the hold, paired: this block (fresh val
3600..4079, the 217 acting episodes run in both arms, the 263 others zero differences by
construction), the 3120..3599 block of the 00:55 rule (235 acting, 245 zeros) and their pool
(960). Met iff the block and the pool both meet the usual rule. 95 % paired bootstrap CIs
(10 000 resamples, seed 0), as confirm_pair.py; in the arms' lines "extents" is arm B.
"""

import glob
import runpy
from pathlib import Path

here = Path(__file__).parent
cp = runpy.run_path(str(here / "confirm_pair.py"), run_name="confirm_pair")  # its helpers
V = cp["V"]
blocks = {}
for lo in (3600, 3120):
    acting = sorted(int(x) for x in Path(f"{V}/acting_{lo}.txt").read_text().split())
    assert acting == sorted(
        int(x) for k in (0, 1) for x in Path(f"{V}/episodes_{lo}_{k}.txt").read_text().split()
    )
    a = cp["lines"](sorted(glob.glob(f"{V}/val_{lo}_shipped_[01]*.log")))
    b = cp["lines"](sorted(glob.glob(f"{V}/val_{lo}_hold_[01]*.log")))
    assert sorted(a) == sorted(b) == acting, (
        f"{lo}: both arms must hold exactly the acting episodes"
    )
    blocks[lo] = ([(a[e], b[e]) for e in acting], 480 - len(acting))
block = cp["report"]("block 3600..4079", *blocks[3600])
cp["arms"]("acting 3600", blocks[3600][0])
cp["report"]("block 3120..3599", *blocks[3120])
pool = cp["report"](
    "pool 3120..4079", blocks[3600][0] + blocks[3120][0], blocks[3600][1] + blocks[3120][1]
)
cp["arms"]("acting pool", blocks[3600][0] + blocks[3120][0])
print(f"rule {'MET' if block and pool else 'NOT met'}")
