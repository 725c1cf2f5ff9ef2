"""python docs/recipes/2026-12-18d/temperature.py N OFFSET OUT SCALE [SPLIT]

The shipped `s1` with the flow's prior scaled by SCALE (`FlowPlanner.noise_scale`, sampling
temperature; shipped 1.0), otherwise exactly docs/recipes/2026-12-18b/contacts.py N OFFSET OUT
[SPLIT] (per-episode rows and the contact records), which this runs; OUT also records the scale.
"""

import json
import runpy
import sys
from pathlib import Path

from sparkd.models.planner import FlowPlanner

n, off, out, scale, *split = sys.argv[1:]
_load = FlowPlanner.load


def load(*args, **kwargs):  # type: ignore[no-untyped-def]
    planner = _load(*args, **kwargs)
    planner.noise_scale = float(scale)
    return planner


FlowPlanner.load = load  # type: ignore[method-assign]
contacts = Path(__file__).resolve().parent.parent / "2026-12-18b" / "contacts.py"
sys.argv = [str(contacts), n, off, out, *split]
runpy.run_path(str(contacts), run_name="__main__")
res = json.loads(Path(out).read_text())
Path(out).write_text(json.dumps({"noise_scale": float(scale), **res}, indent=1))
