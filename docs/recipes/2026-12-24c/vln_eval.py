"""[ROUTE_MEMORY=1] [WALL_LINES=1] + the options of ../2026-12-22c/vln_eval.py \
    python docs/recipes/2026-12-24c/vln_eval.py FRONT_END N OFFSET OUT [SPLIT]

../2026-12-22c/vln_eval.py (VLN `stream` in process, the shipped models), run with two more
`Seeker` options from the environment:

* ROUTE_MEMORY=1: `Seeker(route_memory=True)`, the route to a target estimate starts from a copy
  of the explorer's map instead of an empty one;
* WALL_LINES=1: `Seeker(wall_lines=True)`, the explorer's map predicts unseen stretches of seen
  straight walls (route block 0.5 + cost 10, as s1's wall-lines arms; frontiers facing only
  such cells are dropped).
"""

import os
import runpy
import sys
from pathlib import Path

import sparkd.models.seeker as seeker_mod

_base = seeker_mod.Seeker
_extra = {}
for env, kw in (("ROUTE_MEMORY", "route_memory"), ("WALL_LINES", "wall_lines")):
    v = os.environ.get(env)
    if v not in (None, "0", "1"):
        raise SystemExit(f"{env} must be 0 or 1, got {v!r}")
    if v == "1":
        _extra[kw] = True


class Seeker(_base):  # type: ignore[misc, valid-type]
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **(_extra | k))


seeker_mod.Seeker = Seeker  # type: ignore[misc]
print(f"seeker options: {_extra or 'shipped'}", flush=True)
sys.argv[0] = str(Path(__file__).parent.parent / "2026-12-22c" / "vln_eval.py")
runpy.run_path(sys.argv[0], run_name="__main__")
