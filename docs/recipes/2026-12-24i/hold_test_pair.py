"""python docs/recipes/2026-12-24i/hold_test_pair.py

The one test shot of the 00:55 UTC rule, paired: the extents with the hold (this session's 87
reruns, test_vln_hold_*.log, on the test episodes of 200000..200199 whose instruction names a
room in `READ_KINDS`) against the shipped stack of 2026-12-24 (2026-12-24h
test_vln_shipped_now_*.log on the same 87). On the other 113 the extents build nothing, so both
arms are 2026-12-24h's test_vln_extents_* lines there (zero differences by construction). Also,
on the 87, the hold against the extents without it (2026-12-24h's test shot). 95 % paired
bootstrap CIs (10 000 resamples, seed 0), as confirm_pair.py.
"""

import glob
import runpy
from pathlib import Path

import numpy as np

here = Path(__file__).parent
cp = runpy.run_path(str(here / "confirm_pair.py"), run_name="confirm_pair")  # its helpers
T, H = "docs/results/f3_test/2026-12-24i", "docs/results/f3_test/2026-12-24h"
acting = sorted(
    int(x) for k in range(4) for x in Path(f"{T}/test_acting_{k}.txt").read_text().split()
)
assert acting == sorted(int(x) for x in Path(f"{H}/extents_used_episodes.txt").read_text().split())
hold = cp["lines"](sorted(glob.glob(f"{T}/test_vln_hold_*.log")))
shipped = cp["lines"](sorted(glob.glob(f"{H}/test_vln_shipped_now_*.log")))
refute = cp["lines"](sorted(glob.glob(f"{H}/test_vln_extents_*.log")))
assert sorted(hold) == sorted(shipped) == acting, "both arms must hold exactly the 87 episodes"
assert sorted(refute) == list(range(200))
rest = [e for e in range(200) if e not in hold]
met = cp["report"](
    "test 200000..200199, hold vs shipped", [(shipped[e], hold[e]) for e in acting], len(rest)
)
cp["report"]("  the 87 only, hold vs shipped", [(shipped[e], hold[e]) for e in acting], 0)
cp["report"]("  the 87 only, hold vs extents without it", [(refute[e], hold[e]) for e in acting], 0)
cp["arms"]("acting", [(shipped[e], hold[e]) for e in acting])
for name, arm in (("shipped", shipped), ("hold", hold)):
    whole = [arm[e] for e in acting] + [refute[e] for e in rest]
    sr = cp["ci"](np.array([v[0] for v in whole], float))
    col = 100 * np.mean([v[1] for v in whole])
    print(f"{name} over 200: SR {sr[0]:.1f} [{sr[1]:.1f}, {sr[2]:.1f}] Col {col:.1f}")
print(
    f"the declared rule's direction on test: {'held' if met else 'not held'} (a report: nothing is chosen on test)"
)
