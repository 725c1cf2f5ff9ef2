"""[SLOT_WALKERS=1] + the options of ../2026-12-24f/vln_eval.py \
    python docs/recipes/2026-12-24g/vln_eval.py FRONT_END N OFFSET OUT [SPLIT]

../2026-12-24f/vln_eval.py (VLN `stream` in process, the shipped models), with one more option
from the environment:

* SLOT_WALKERS=1: `run_vln(..., walkers=memory_config())`, s1's walker memory for slot goals
  (`planner.slot_walker_memory` in the daemon): tracks of the walkers the camera saw, kept 2 s;
  when τ* passes within 0.9 m of one's prediction in the next 2 s, the flow's own unvetoed
  candidate that keeps 0.9 m and goes furthest along τ*'s way replaces it. Each episode's
  dangers and re-picks are printed.
"""

import os
import runpy
import sys
from pathlib import Path

import sparkd.train.evaluate as evaluate_mod
from sparkd.models.walkers import WalkerWatch, memory_config

v = os.environ.get("SLOT_WALKERS")
if v not in (None, "0", "1"):
    raise SystemExit(f"SLOT_WALKERS must be 0 or 1, got {v!r}")
if v == "1":
    _base = evaluate_mod.run_vln
    _watches: list[WalkerWatch] = []

    class _Counted(WalkerWatch):
        def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
            super().__init__(*a, **k)
            _watches.append(self)

    evaluate_mod.WalkerWatch = _Counted  # type: ignore[misc]

    def run_vln(*a, **k):  # type: ignore[no-untyped-def]
        out = _base(*a, **({"walkers": memory_config()} | k))
        w = _watches.pop()
        print(f"  episode {a[0].seed}: {w.dangers} dangers, {w.replaced} re-picks", flush=True)
        return out

    evaluate_mod.run_vln = run_vln  # type: ignore[assignment]
print(f"slot walker memory: {v == '1'}", flush=True)
sys.argv[0] = str(Path(__file__).parent.parent / "2026-12-24f" / "vln_eval.py")
runpy.run_path(sys.argv[0], run_name="__main__")
