"""python docs/recipes/2026-12-21e/stop_diag.py N OFFSET OUT [SPLIT]

The shipped seek front-end (`run_vln(..., detector=)`, as docs/recipes/2026-12-21d/vln_eval.py
seek) on N episodes of SPLIT (default val) from OFFSET; per episode, what the robot stopped at:
the scene object nearest the seeker's estimate (name, colour, distance) against the target, and
the last frames before the end (OUT.npz: rgb, depth, the query phrase) for the detector's study.
Writes OUT (JSON) after every episode. Diagnostic: the scene's objects are read only here.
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
KEEP = 12  # frames kept before the end

last: dict = {}


class Recording(seeker_mod.Seeker):
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **k)
        self.frames: list = []
        self.est_log: list = []
        last["s"] = self

    def step(self, pose, rgb, depth, t):  # type: ignore[no-untyped-def]
        did = super().step(pose, rgb, depth, t)
        if did:
            self.frames = (self.frames + [(np.array(pose), rgb.copy(), np.asarray(depth).copy(), self.seen[0])])[-KEEP:]
            if self.est is not None and (not self.est_log or np.hypot(*(self.est_log[-1][1] - self.est)) > 0.3):
                self.est_log.append((t, self.est.copy()))
        return did


seeker_mod.Seeker = Recording  # run_vln imports it from the module at call time
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label")))
detector = TargetDetector.load()
rows: dict = {}
frames: dict = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=detector)
    s = last["s"]
    objs = World(spec).scene.objects
    tgt = [o for o in objs if f"{o.color} {o.name}" == spec.target_object]
    def nearest(xy):  # type: ignore[no-untyped-def]
        d = [float(np.hypot(*(o.center - xy)) - 0.5 * float(np.hypot(*o.size))) for o in objs]
        j = int(np.argmin(d))
        return dict(obj=f"{objs[j].color} {objs[j].name}", room=objs[j].room, d=round(d[j], 2))
    row = dict(success=int(r.success), collision=int(r.collision), NE=round(r.geodesic_end, 2),
               end=r.end_reason, target=spec.target_object, phrase=s.phrase,
               target_room=tgt[0].room if tgt else None, refuted=s.refuted, n_same_name=sum(o.name == tgt[0].name for o in objs) if tgt else None,
               n_same_color=sum(o.color == tgt[0].color for o in objs) if tgt else None,
               est=None if s.est is None else [round(float(v), 2) for v in s.est],
               at_est=None if s.est is None else nearest(s.est),
               at_robot=nearest(s.pose[:2]),
               ests=[[round(t, 1), nearest(e)["obj"]] for t, e in s.est_log])  # fmt: skip
    rows[str(off + i)] = row
    if s.frames:
        frames[f"{off + i}_rgb"] = np.stack([f[1] for f in s.frames])
        frames[f"{off + i}_depth"] = np.stack([f[2] for f in s.frames])
        frames[f"{off + i}_pose"] = np.stack([f[0] for f in s.frames])
        frames[f"{off + i}_vis"] = np.array([f[3] for f in s.frames])
    print(episode_line(off + i, r), row["target"], "|", row["phrase"], "| est:", row["at_est"], f"({time.monotonic() - t0:.0f} s)", flush=True)
    out.write_text(json.dumps(dict(split=split, rows=rows), indent=0))
    np.savez_compressed(out.with_suffix(".npz"), **frames)
s = np.array([v["success"] for v in rows.values()], float)
print(f"seek: SR {100 * s.mean():.1f} over {len(s)}")
