"""python docs/recipes/2026-12-18d/vln_depth_stop.py RULE N OFFSET OUT [SPLIT]

VLN `stream` in process (`sparkd.train.evaluate.run_vln`: shipped VLM, bridge and planner;
0.15 s prefill + 0.03 s/token, idealized) under a stop rule:

* `action` (shipped): an answer whose action is "stop" ends the episode;
* `oracle` (a privileged diagnostic, not a method): such an answer ends it only if the robot is
  within 3 m of the goal in a straight line (the success radius; success itself is judged on the
  geodesic) at that moment: about what a perfect arrival judgement would be worth.

(A third rule, a check of the stop against the robot's own depth on the target's side, was
dropped after one episode; see docs/models.md, 2026-12-18 08:22 UTC.)

Writes OUT (JSON rows: success, collision, NE, end reason, stops accepted, stops refused).
"""

import json
import sys
import time

import torch

import sparkd.runtime.simulator as simulator
import sparkd.sim.world as world_module
from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_vln

torch.set_num_threads(1)
rule, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
split = sys.argv[5] if len(sys.argv) > 5 else "val"
if rule not in ("action", "oracle"):
    raise SystemExit(f"RULE must be action or oracle, got {rule!r}")
worlds: list = []
counts = [0, 0]  # stops accepted, refused in this episode
_world, _says_stop = world_module.World, simulator.says_stop


class World(_world):  # type: ignore[misc, valid-type]
    def __init__(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        super().__init__(*args, **kwargs)
        worlds.append(self)


def says_stop(text: str) -> bool:
    if not _says_stop(text):
        return False
    w = worlds[-1]
    ok = rule == "action" or w.distance_to_goal() <= float(w.spec.success_radius)
    counts[0 if ok else 1] += 1
    return ok


world_module.World = World  # run_vln imports it when called
simulator.says_stop = says_stop
reasoner, bridge, planner = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
rows, t0 = {}, time.monotonic()
for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
    counts[:] = [0, 0]
    r, _ = run_vln(spec, reasoner, bridge, planner)
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                          *counts]  # fmt: skip
    print(episode_line(off + i, r), "stops", counts[0], "refused", counts[1], flush=True)
json.dump(dict(rule=rule, split=split, eval_s=round(time.monotonic() - t0, 1),
               columns=["success", "collision", "NE (m)", "end_reason", "stops", "refused"], rows=rows),
          open(out, "w"), indent=1)  # fmt: skip
