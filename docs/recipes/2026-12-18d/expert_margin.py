"""python docs/recipes/2026-12-18d/expert_margin.py N OFFSET OUT MARGIN [SPLIT]

The privileged expert (the planner's teacher, `sparkd.sim.expert.Expert`) with its predicted-
collision margin `collision_margin` set to MARGIN m (default 0.05) on N PointNav episodes, as
`run_pointnav(controller=...)` runs an oracle. Does a teacher that passes every walker wider lose
fewer episodes to distracted walkers, and what does it cost in time? Writes OUT (JSON rows:
success, collision, NE, end reason).
"""

import json
import sys
import time

from sparkd.sim import controllers
from sparkd.sim.episodes import make_episodes
from sparkd.sim.expert import Expert, ExpertSettings
from sparkd.train.evaluate import episode_line, run_pointnav

n, off, out, margin = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
split = sys.argv[5] if len(sys.argv) > 5 else "val"
settings = ExpertSettings(collision_margin=margin)
controllers.ORACLES["expert_margin"] = lambda world, _s=None: Expert(world, settings)
rows, t0 = {}, time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, None, controller="expert_margin")
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason]
    print(episode_line(off + i, r), flush=True)
json.dump(dict(margin=margin, split=split, eval_s=round(time.monotonic() - t0, 1),
               columns=["success", "collision", "NE (m)", "end_reason"], rows=rows),
          open(out, "w"), indent=1)  # fmt: skip
