"""[SLOT_RECOVERY=1] + the options of ../2026-12-24c/vln_eval.py \
    python docs/recipes/2026-12-24d/vln_eval.py FRONT_END N OFFSET OUT [SPLIT]

../2026-12-24c/vln_eval.py (VLN `stream` in process, the shipped models), with one more option
from the environment:

* SLOT_RECOVERY=1: `run_vln(..., slot_recovery=SlotRecovery())`, the planner's step off an
  obstacle the stalled robot is pressed against, on its own map of the robot's depth
  (`sparkd.models.recovery.SlotRecovery`, `planner.slot_recovery` in the daemon).
"""

import os
import runpy
import sys
from pathlib import Path

import sparkd.train.evaluate as evaluate_mod
from sparkd.models.recovery import SlotRecovery

v = os.environ.get("SLOT_RECOVERY")
if v not in (None, "0", "1"):
    raise SystemExit(f"SLOT_RECOVERY must be 0 or 1, got {v!r}")
if v == "1":
    _base = evaluate_mod.run_vln
    _recovery = SlotRecovery()

    def run_vln(*a, **k):  # type: ignore[no-untyped-def]
        before = _recovery.triggered, _recovery.refused
        out = _base(*a, **({"slot_recovery": _recovery} | k))
        n, m = _recovery.triggered - before[0], _recovery.refused - before[1]
        print(f"  episode {a[0].seed}: {n - m} steps off, {m} stalls not pressed", flush=True)
        return out

    evaluate_mod.run_vln = run_vln  # type: ignore[assignment]
print(f"slot recovery: {v == '1'}", flush=True)
sys.argv[0] = str(Path(__file__).parent.parent / "2026-12-24c" / "vln_eval.py")
runpy.run_path(sys.argv[0], run_name="__main__")
if v == "1":
    print(f"slot recovery: {_recovery.triggered} stalls, {_recovery.refused} not pressed", flush=True)
