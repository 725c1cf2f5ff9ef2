"""python docs/recipes/2026-12-18d/merge.py OUT NOTE IN1 IN2 ...: one per-episode file from parts."""

import json
import sys

out, note, parts = sys.argv[1], sys.argv[2], [json.load(open(p)) for p in sys.argv[3:]]
merged = {k: v for k, v in parts[0].items() if k not in ("rows", "contacts", "offset", "n")}
merged.update(note=note, rows={}, contacts=[], eval_s=sum(p["eval_s"] for p in parts))
for key in ("slow_plans", "plans"):
    if key in parts[0]:
        merged[key] = sum(p[key] for p in parts)
for p in parts:
    merged["rows"].update(p["rows"])
    merged["contacts"] += p["contacts"]
json.dump(merged, open(out, "w"), indent=1)
print(out, len(merged["rows"]), "episodes")
