"""python docs/recipes/2026-12-24i/hold_flips.py [LO]

What the hold did in the flipped episodes of a read block (LO = 3120, the 00:55 rule's, by
default): for the episodes arm B (the extents with the hold) won, lost or left unchanged, how many
had an extents veto, a release, the hold lifted, and how each arm's episodes ended. From the
per-episode lines vln_list.py prints with EXTENTS_HOLD=1.
"""

import glob
import re
import runpy
import sys
from pathlib import Path

cp = runpy.run_path(str(Path(__file__).parent / "confirm_pair.py"), run_name="confirm_pair")
V = cp["V"]
lo = sys.argv[1] if len(sys.argv) > 1 else "3120"
a = cp["lines"](sorted(glob.glob(f"{V}/val_{lo}_shipped_[01]*.log")))
b = cp["lines"](sorted(glob.glob(f"{V}/val_{lo}_hold_[01]*.log")))
info: dict[int, dict] = {}
for p in sorted(glob.glob(f"{V}/val_{lo}_hold_[01]*.log")):
    for line in Path(p).read_text().splitlines():
        m = re.match(r"  episode 10(\d+): (\d+) released, (\d+) still held, lifted (\w+)", line)
        if m:
            info.setdefault(int(m.group(1)), {}).update(
                rel=int(m.group(2)), lift=m.group(4) == "True"
            )
        m = re.match(r"  episode 10(\d+): (\d+) extent vetoes", line)
        if m:
            info.setdefault(int(m.group(1)), {})["veto"] = int(m.group(2))
ENDS = ("stop", "timeout", "collision")
for name, pick in (
    ("won", lambda x, y: x < y),
    ("lost", lambda x, y: x > y),
    ("same", lambda x, y: x == y),
):
    es = [e for e in a if pick(a[e][0], b[e][0])]
    iv = [info.get(e, {}) for e in es]
    print(f"{name} {len(es)}: vetoed {sum(i.get('veto', 0) > 0 for i in iv)}, released "
          f"{sum(i.get('rel', 0) > 0 for i in iv)}, lifted {sum(i.get('lift', False) for i in iv)}; "
          f"ends A {[sum(a[e][2] == k for e in es) for k in ENDS]} B {[sum(b[e][2] == k for e in es) for k in ENDS]}")  # fmt: skip
