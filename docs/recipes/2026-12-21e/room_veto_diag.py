"""python docs/recipes/2026-12-21e/room_veto_diag.py N OFFSET OUT [SPLIT]

The seek front-end with the room check (`Seeker(room_check=True)`) on N VLN episodes of SPLIT
(default val): at every room veto, what was refused (the scene object nearest the estimate: the
target or not, in the named room or not) and what refused it (the object nearest the context
cell that fired). Diagnostic only: the scene's objects are read here, never by the seeker.
"""

import json
import sys
import time
from pathlib import Path

import numpy as np
import torch

import sparkd.models.seeker as seeker_mod
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.evaluate import episode_line, run_vln

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
split = sys.argv[4] if len(sys.argv) > 4 else "val"
vetoes: list = []


class Recording(seeker_mod.Seeker):
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **{**k, "room_check": True})

    def other_room(self, xy):  # type: ignore[no-untyped-def]
        hit = super().other_room(xy)
        if hit:
            ce = self.context_ev
            d = np.hypot(*(ce.centres() - xy).transpose(2, 0, 1))
            ring = (d <= seeker_mod.CONTEXT_M) & (d > seeker_mod.OWN_M)
            i = int(np.argmax(np.where(ring, ce.L, -np.inf)))
            vetoes.append((np.array(xy, float), ce.centres().reshape(-1, 2)[i].copy()))
        return hit


seeker_mod.Seeker = Recording
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label")))
detector = TargetDetector.load()
rows: dict = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
    vetoes.clear()
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=detector)
    objs = World(spec).scene.objects

    def nearest(xy):  # type: ignore[no-untyped-def]
        d = [float(np.hypot(*(o.center - xy)) - 0.5 * float(np.hypot(*o.size))) for o in objs]
        j = int(np.argmin(d))
        return f"{objs[j].label} ({objs[j].room}, {d[j]:.1f} m)"

    row = dict(success=int(r.success), end=r.end_reason, target=spec.target_object,
               instruction=spec.instruction,
               vetoes=[[nearest(e), nearest(c)] for e, c in vetoes])  # fmt: skip
    rows[str(off + i)] = row
    print(episode_line(off + i, r), row["target"], "| vetoes:", row["vetoes"], f"({time.monotonic() - t0:.0f} s)", flush=True)
    out.write_text(json.dumps(dict(split=split, rows=rows), indent=0))
