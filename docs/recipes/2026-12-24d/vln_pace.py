"""SLOT_PACE=X + the options of ./vln_eval.py \
    python docs/recipes/2026-12-24d/vln_pace.py FRONT_END N OFFSET OUT [SPLIT]

./vln_eval.py with the planner's slot-goal pace set to X (`FlowPlanner.slot_pace`, the shipped
checkpoints' 1.0 otherwise; `retime` speeds τ* up by X as `point_pace` 1.3 does s1's).
"""

import os
import runpy
import sys
from pathlib import Path

import sparkd.models.planner as planner_mod

pace = float(os.environ.get("SLOT_PACE", "1.0"))
if not 0.5 <= pace <= 2.0:
    raise SystemExit(f"SLOT_PACE must lie in [0.5, 2], got {pace}")
_load = planner_mod.FlowPlanner.load.__func__  # type: ignore[attr-defined]


def load(cls, *a, **k):  # type: ignore[no-untyped-def]
    planner = _load(cls, *a, **k)
    planner.slot_pace = pace
    return planner


planner_mod.FlowPlanner.load = classmethod(load)  # type: ignore[assignment]
print(f"slot pace: {pace}", flush=True)
sys.argv[0] = str(Path(__file__).parent / "vln_eval.py")
runpy.run_path(sys.argv[0], run_name="__main__")
