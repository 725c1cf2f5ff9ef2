"""python docs/recipes/2026-12-18e/vln_labels.py N OFFSET OUT

VLN `stream` in process (`sparkd.train.evaluate.run_vln`: shipped VLM, bridge and planner,
idealized) on the VAL split, logging at every reasoner cycle the VLM's answer beside the
privileged answer the VLM was trained to give (`sparkd.train.data.reasoning_labels`): a
diagnostic of what the VLM gets wrong in whole episodes. `visibility.py OUT` summarises OUT.
"""

import json
import math
import sys
from pathlib import Path

import torch

import sparkd.sim.world as world_module
from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.data import find_target, reasoning_labels
from sparkd.train.evaluate import episode_line, run_vln

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
worlds: list = []
log: list = []
_world = world_module.World


class World(_world):  # type: ignore[misc, valid-type]
    def __init__(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        super().__init__(*args, **kwargs)
        worlds.append(self)


world_module.World = World  # run_vln imports it when called
reasoner, bridge, planner = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
_generate = reasoner.generate


def generate(frames, instruction):  # type: ignore[no-untyped-def]
    steps = list(_generate(frames, instruction))
    w = worlds[-1]
    lab = reasoning_labels(
        w, find_target(w.spec, w.scene), math.radians(w.settings.sim.fov_deg) / 2
    )
    log.append(dict(t=round(w.time, 2), text=" ".join(s.text for s in steps), true=lab.answer(),
                    visible=lab.target_bearing is not None, geo=round(float(lab.goal_dist), 2),
                    eu=round(float(w.distance_to_goal()), 2)))  # fmt: skip
    return iter(steps)


reasoner.generate = generate  # type: ignore[method-assign]
rows = {}
for i, spec in enumerate(make_episodes("vln", "val", n, seed_offset=off)):
    log.clear()
    r, _ = run_vln(spec, reasoner, bridge, planner)
    rows[str(off + i)] = dict(success=int(r.success), collision=int(r.collision),
                              ne=round(r.geodesic_end, 2), end=r.end_reason,
                              instruction=spec.instruction, cycles=list(log))  # fmt: skip
    seen = any(c["visible"] for c in log)
    print(episode_line(off + i, r), "ever visible", seen, "min geo", min(c["geo"] for c in log))
    out.write_text(json.dumps(rows, separators=(",", ":")))
