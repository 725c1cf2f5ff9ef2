"""python docs/recipes/2026-12-24i/judge_summary.py

What the extents' vetoes refused in the episodes of the 2026-12-24i block (val 2520..2999, used
since its 00:42 UTC read) that the extents won or lost: ../2026-12-24h/veto_check.py (privileged)
rerun on each, its end checked against arm B's line, and per group the vetoes within 3 m of the
target (the true target refused) and those in a true room of the named kind (the recogniser
reading the right room as another kind).
"""

import json
import runpy
from pathlib import Path

lines = runpy.run_path(str(Path(__file__).parent / "confirm_pair.py"), run_name="confirm_pair")["lines"]
V = "docs/results/f3_val/2026-12-24i"

a = lines([f"{V}/val_shipped_{k}.log" for k in (0, 1)])
b = lines([f"{V}/val_extents_{k}.log" for k in (0, 1)])
for name, group in (("won", [e for e in a if a[e][0] < b[e][0]]), ("lost", [e for e in a if a[e][0] > b[e][0]])):
    n = near = named = with_near = 0
    for e in sorted(group):
        (row,) = json.load(open(f"{V}/judge/veto_{e}.json"))["episodes"]
        assert (int(row["success"]), row["end"]) == (b[e][0], b[e][2]), f"episode {e}: judge run differs from arm B"
        v = row["vetoes"]
        n += len(v)
        near += sum(x["goal_m"] <= 3.0 for x in v)
        named += sum(x["kind_is_named"] for x in v)
        with_near += any(x["goal_m"] <= 3.0 for x in v)
    print(f"{name}: {len(group)} episodes, {n} distinct vetoes, {near} within 3 m of the target "
          f"({with_near} episodes), {named} in a true room of the named kind")  # fmt: skip
