"""python docs/recipes/2026-12-18e/merge.py OUT IN1 IN2 ...: one per-episode file from parts
written by `vln_explore.py` (same mode; rows joined, evaluation seconds summed)."""

import json
import sys
from pathlib import Path

parts = [json.loads(Path(p).read_text()) for p in sys.argv[2:]]
if len({p["mode"] for p in parts}) != 1:
    raise SystemExit(f"parts of different modes: {sorted({p['mode'] for p in parts})}")
merged = {k: v for k, v in parts[0].items() if k != "rows"}
merged.update(eval_s=round(sum(p["eval_s"] for p in parts), 1), rows={})
for p in parts:
    merged["rows"].update(p["rows"])
Path(sys.argv[1]).write_text(json.dumps(merged, indent=1))
print(sys.argv[1], len(merged["rows"]), "episodes")
