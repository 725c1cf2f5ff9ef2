"""python docs/recipes/2026-12-24f/pf_test.py N OFFSET OUT

The `pathfollower` oracle (pure pursuit along the reference path, people ignored) on N test
PointNav episodes from OFFSET, in process (`run_pointnav(..., controller="pathfollower")`), as
docs/results/f3_test/test_pathfollower.json was made; writes OUT with the per-episode rows
(success, collision, NE, end reason) that docs/recipes/2026-12-24e/pair.py reads."""

import json
import sys
from pathlib import Path

from sparkd.models.planner import FlowPlanner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import run_pointnav, summarize

n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
planner = FlowPlanner.load(variant="fast")  # unused by the oracle; run_pointnav's signature
rows = [run_pointnav(s, planner, controller="pathfollower") for s in make_episodes("pointnav", "test", n, seed_offset=off)]
per_ep = [[int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason] for r in rows]
out.write_text(json.dumps(dict(summarize(rows), split="test", offset=off, per_ep=per_ep)))
print(summarize(rows))
