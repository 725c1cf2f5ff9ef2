"""python docs/recipes/2026-12-18e/visibility.py LOG.json

Summarises a `vln_labels.py` log: per episode whether the target was ever in view (the label's
sense: in the 90° camera cone, < 5 m, line of sight), and over all cycles how the VLM's
"target ... visible" clause agrees with that label (alone, and as K answers in a row).
"""

import json
import sys
from pathlib import Path

import numpy as np

rows = json.loads(Path(sys.argv[1]).read_text())


def says_visible(text: str) -> bool:
    return " visible" in text and " not visible" not in text


ever = [any(c["visible"] for c in e["cycles"]) for e in rows.values()]
succ = [bool(e["success"]) for e in rows.values()]
print(f"{len(rows)} episodes: target ever in view in {sum(ever)}; successes {sum(succ)}, "
      f"of them with the target seen {sum(s and v for s, v in zip(succ, ever, strict=True))}")  # fmt: skip
for k in (1, 2, 3):
    tp = fp = fn = 0
    for e in rows.values():
        cs = e["cycles"]
        said = [says_visible(c["text"]) for c in cs]
        for i in range(k - 1, len(cs)):
            truth = any(c["visible"] for c in cs[i - k + 1 : i + 1])
            v = all(said[i - k + 1 : i + 1])
            tp += truth and v
            fp += (not truth) and v
            fn += truth and not v
    print(f"'visible' in {k} answer(s) in a row: precision {tp / max(1, tp + fp):.2f} "
          f"(true {tp}, false {fp}), recall {tp / max(1, tp + fn):.2f}")  # fmt: skip
false_geo = [c["geo"] for e in rows.values() for c in e["cycles"]
             if says_visible(c["text"]) and not c["visible"]]  # fmt: skip
q1, q3 = np.percentile(false_geo, [25, 75])
print(f"geodesic to the goal when 'visible' is said wrongly: median {np.median(false_geo):.1f} m, "
      f"IQR {q1:.1f}-{q3:.1f}")  # fmt: skip
stop_vis = [says_visible(c["text"]) for e in rows.values() for c in e["cycles"]
            if c["text"].split(" . ")[-1].startswith("the next action is stop")]  # fmt: skip
print(
    f"answers saying stop: {len(stop_vis)}, of them saying the target is visible: {sum(stop_vis)}"
)
