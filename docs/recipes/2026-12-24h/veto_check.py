"""python docs/recipes/2026-12-24h/veto_check.py N OFFSET OUT.json   (used val seeds only)

What the room-extents veto refuses (privileged, a diagnostic; nothing is chosen on the test
split): VLN `stream` with the seek front-end and `Seeker(room_extents=RoomRecogniser.load())`
(fast planner) in process; every estimate the extents refute is kept, and after the episode
judged against the scene: its distance to the instruction's target (the episode's goal), and
the kind of the true room it lies in against the kind the instruction names. A veto within 3 m
of the target (the VLN success radius) refused the true target.
"""

import json
import sys

import numpy as np
import torch

import sparkd.models.room_extents as extents_mod
import sparkd.models.seeker as seeker_mod
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.planner import FlowPlanner
from sparkd.models.room_net import RoomRecogniser
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import target_room
from sparkd.train.evaluate import run_vln

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rec = RoomRecogniser.load()
refused: list[np.ndarray] = []


class RoomExtents(extents_mod.RoomExtents):  # type: ignore[misc, valid-type]
    def other_kind(self, xy):  # type: ignore[no-untyped-def]
        hit = super().other_kind(xy)
        if hit:
            refused.append(np.asarray(xy, float).copy())
        return hit


seeker_mod.RoomExtents = RoomExtents  # type: ignore[misc]
_Seeker = seeker_mod.Seeker


class Seeker(_Seeker):  # type: ignore[misc, valid-type]
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **({"room_extents": rec} | k))


seeker_mod.Seeker = Seeker  # type: ignore[misc]
reasoner, planner = VlmReasoner.load(), FlowPlanner.load(variant="fast")
bridge, det = LatentBridge.load(str(asset_dir("bridge_label"))), TargetDetector.load()
rows = []
for i, spec in enumerate(make_episodes("vln", "val", n, seed_offset=off)):
    refused.clear()
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=det)
    rooms = spec.scene().rooms
    named = target_room(spec.instruction or "")
    uniq: list[np.ndarray] = []
    for xy in refused:
        if all(float(np.hypot(*(xy - u))) > 0.3 for u in uniq):
            uniq.append(xy)
    vetoes = []
    for xy in uniq:
        kind = next((rm.label for rm in rooms if rm.xmin <= xy[0] <= rm.xmax and rm.ymin <= xy[1] <= rm.ymax), None)
        d = float(np.hypot(*(xy - np.asarray(spec.goal))))
        vetoes.append({"xy": [round(float(v), 2) for v in xy], "goal_m": round(d, 2), "true_kind": kind, "named": named, "kind_is_named": kind == named})
    rows.append({"episode": off + i, "end": r.end_reason, "success": bool(r.success), "named": named, "vetoes": vetoes})
    print(off + i, r.end_reason, int(r.success), named, [(v["goal_m"], v["kind_is_named"]) for v in vetoes], flush=True)
allv = [v for row in rows for v in row["vetoes"]]
summary = {"episodes": n, "named_room": sum(r["named"] is not None for r in rows), "vetoes": len(allv),
           "within_3m_of_target": sum(v["goal_m"] <= 3.0 for v in allv),
           "in_a_room_of_the_named_kind": sum(v["kind_is_named"] for v in allv),
           "episodes_with_a_veto": sum(bool(r["vetoes"]) for r in rows)}  # fmt: skip
print(json.dumps(summary))
with open(out, "w") as f:
    json.dump({"summary": summary, "episodes": rows}, f, indent=1)
