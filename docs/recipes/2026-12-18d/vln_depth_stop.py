"""python docs/recipes/2026-12-18d/vln_depth_stop.py RULE N OFFSET OUT [SPLIT]

VLN `stream` in process, as `sparkd.train.evaluate.run_vln` (shipped VLM, bridge and planner;
0.15 s prefill + 0.03 s/token, idealized), under a stop rule:

* `action` (shipped): an answer whose action is "stop" ends the episode;
* `depth`: such an answer ends it only if it also says the target is visible on a side and the
  robot's own depth frame shows an obstacle (EgoMap's floor-free nearest obstacle per column)
  nearer than 3 m in that side's half of the image (left: left half, ahead: middle half, right:
  right half). The VLM's "visible ... goal near" is often said 8-12 m from the goal
  (docs/models.md, 2026-12-15 19:24 section); the depth frame can tell that nothing is that
  near;
* `oracle` (a privileged diagnostic, not a method): such an answer ends it only if the robot is
  within 3 m of the goal in a straight line (the success radius; success itself is judged on the
  geodesic) at that moment: about what a perfect arrival judgement
  would be worth.

Writes OUT (JSON rows: success, collision, NE, end reason, stops accepted, stops refused).
"""

import json
import math
import re
import sys
import time

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.egomap import EgoMap
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.runtime.simulator import says_stop
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.evaluate import PLAN_EVERY, _result, episode_line

torch.set_num_threads(1)
rule, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
split = sys.argv[5] if len(sys.argv) > 5 else "val"
if rule not in ("action", "depth", "oracle"):
    raise SystemExit(f"RULE must be action, depth or oracle, got {rule!r}")
SIDE = re.compile(r"visible (left|ahead|right)")


def depth_agrees(text: str, egomap: EgoMap) -> bool:
    m = SIDE.search(text)
    if m is None:  # "target ... not visible": it cannot be next to it
        return False
    near = egomap.column_depth
    w = len(near)
    lo, hi = {"left": (0, w // 2), "ahead": (w // 4, 3 * w // 4), "right": (w // 2, w)}[m.group(1)]
    return bool(np.min(near[lo:hi]) < 3.0)


def run(spec, reasoner, bridge, planner, cycle_s=0.5, prefill_s=0.15, token_s=0.03):  # type: ignore[no-untyped-def]
    world = World(spec)
    egomap = EgoMap()
    egomap.reset(world.pose[:2], world.pose[:2])
    frames, hidden, slots = [], [], None
    cycle_t, t, tick, traj, stop_at = -1e9, 0.0, 0, None, math.inf
    accepted = refused = 0
    while not world.done:
        if t >= stop_at - 1e-9:
            world.stop()
            break
        if t - cycle_t >= cycle_s - 1e-9:
            obs = world.observe()
            frames = ([*frames, obs.rgb])[-reasoner.cfg.n_frames :]
            steps = list(reasoner.generate(np.stack(frames), spec.instruction))
            hidden = [s.hidden for s in steps]
            cycle_t = t
            text = " ".join(s.text for s in steps)
            if says_stop(text):
                egomap.update(obs.depth, world.pose, world.time)
                if rule == "oracle":
                    ok = world.distance_to_goal() <= float(spec.success_radius)
                else:
                    ok = rule == "action" or depth_agrees(text, egomap)
                if ok:
                    stop_at = t + prefill_s + token_s * (len(hidden) - 1)
                    accepted += 1
                else:
                    refused += 1
        if tick % PLAN_EVERY == 0:
            k = int((t - cycle_t - prefill_s) / token_s) + 1
            if k >= 1:
                slots = bridge(np.stack(hidden[: min(k, len(hidden))]))
            if slots is not None:
                obs = world.observe()
                traj = planner.plan(obs.rgb, obs.depth, SlotGoal(slots), seed=tick).traj
        world.step(traj)
        tick += 1
        t += world.dt
    return _result(world), accepted, refused


reasoner, bridge, planner = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
rows, t0 = {}, time.monotonic()
for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
    r, acc, ref = run(spec, reasoner, bridge, planner)
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason, acc, ref]
    print(episode_line(off + i, r), "stops", acc, "refused", ref, flush=True)
json.dump(dict(rule=rule, split=split, eval_s=round(time.monotonic() - t0, 1),
               columns=["success", "collision", "NE (m)", "end_reason", "stops", "refused"], rows=rows),
          open(out, "w"), indent=1)  # fmt: skip
