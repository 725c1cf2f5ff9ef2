"""[FRONTIER_GAIN=G] [FRONTIER_HOLD=M] + the options of ../2026-12-24d/vln_eval.py \
    python docs/recipes/2026-12-24f/vln_eval.py FRONT_END N OFFSET OUT [SPLIT]

../2026-12-24d/vln_eval.py (VLN `stream` in process, the shipped models), with two more `Seeker`
options from the environment:

* FRONTIER_GAIN=G: `Seeker(explore_gain=G)`, a frontier costs G metres less per metre of its
  cluster's length, at most 3 m (`reasoner.seek_frontier_gain` in the daemon);
* FRONTIER_HOLD=M: `Seeker(explore_hold_m=M)`, at a re-pick the current frontier is kept unless
  another costs M metres less (`reasoner.seek_frontier_hold_m`).
"""

import os
import runpy
import sys
from pathlib import Path

import sparkd.models.seeker as seeker_mod

_base = seeker_mod.Seeker
_extra = {}
for env, kw in (("FRONTIER_GAIN", "explore_gain"), ("FRONTIER_HOLD", "explore_hold_m")):
    v = os.environ.get(env)
    if v is not None:
        try:
            _extra[kw] = float(v)
        except ValueError:
            raise SystemExit(f"{env} must be a number, got {v!r}") from None


class Seeker(_base):  # type: ignore[misc, valid-type]
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **(_extra | k))


seeker_mod.Seeker = Seeker  # type: ignore[misc]
print(f"frontier options: {_extra or 'shipped'}", flush=True)
sys.argv[0] = str(Path(__file__).parent.parent / "2026-12-24d" / "vln_eval.py")
runpy.run_path(sys.argv[0], run_name="__main__")
