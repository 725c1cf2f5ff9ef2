"""python docs/recipes/2026-12-18d/people_pace.py N OFFSET OUT RADIUS [SPLIT]

The shipped `s1` with its PointNav pace lowered from 1.3 to 1.0 (the flow's own speed) for every
plan whose depth frame shows a person-high obstacle (`EgoMap`'s own classification of that frame:
not a wall, not low furniture) nearer than RADIUS m; otherwise exactly
docs/recipes/2026-12-18b/contacts.py N OFFSET OUT [SPLIT], which this runs. OUT also records the
radius and how many plans ran at the slow pace.
"""

import json
import runpy
import sys
from pathlib import Path

import numpy as np

from sparkd.models.egomap import EgoMap
from sparkd.models.planner import FlowPlanner

n, off, out, radius_arg, *split = sys.argv[1:]
radius = float(radius_arg)
planners: list[FlowPlanner] = []
slowed = [0, 0]  # plans at the slow pace, all plans
_load, _update = FlowPlanner.load, EgoMap.update


def load(*args, **kwargs):  # type: ignore[no-untyped-def]
    planners.append(_load(*args, **kwargs))
    return planners[-1]


def update(self, depth, pose, t):  # type: ignore[no-untyped-def]
    """EgoMap.update (called just before each plan), then the pace for that plan."""
    _update(self, depth, pose, t)
    planner = planners[-1]
    fast = planner.cfg.point_pace  # the shipped pace, 1.3
    d = np.linalg.norm(self.people_xy - np.asarray(pose[:2]), axis=1)
    near = len(d) > 0 and float(np.min(d)) < radius
    planner.point_pace = 1.0 if near else fast
    slowed[0] += int(near)
    slowed[1] += 1


FlowPlanner.load = load  # type: ignore[method-assign]
EgoMap.update = update  # type: ignore[method-assign]
contacts = Path(__file__).resolve().parent.parent / "2026-12-18b" / "contacts.py"
sys.argv = [str(contacts), n, off, out, *split]
runpy.run_path(str(contacts), run_name="__main__")
res = json.loads(Path(out).read_text())
extra = {"radius": radius, "slow_plans": slowed[0], "plans": slowed[1]}
Path(out).write_text(json.dumps({**extra, **res}, indent=1))
