"""python docs/recipes/2026-12-18g/merge.py OUT.json IN.json [IN.json ...]: join the rows of
vln_reasoner_bound.py outputs (episodes run as parallel processes) into one file."""

import json
import sys

rows: dict = {}
mode = None
for path in sys.argv[2:]:
    with open(path) as f:
        d = json.load(f)
    mode = mode or d.get("mode")
    rows.update(d["rows"])
with open(sys.argv[1], "w") as f:
    json.dump({"mode": mode, "rows": dict(sorted(rows.items(), key=lambda kv: int(kv[0])))}, f)
print(f"{len(rows)} rows -> {sys.argv[1]}")
