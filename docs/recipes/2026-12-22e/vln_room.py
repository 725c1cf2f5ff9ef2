"""[ROOM_NET=1|PATH] python docs/recipes/2026-12-22e/vln_room.py N OFFSET OUT [SPLIT]

VLN `stream` with the shipped seek front-end, in process (`run_vln`, 0.15 s prefill + 0.03 s per
token, the shipped models), as ../2026-12-22c/vln_eval.py seek; ROOM_NET=1: with the shipped
room recogniser (`Seeker(room_net=RoomRecogniser.load())`, config `reasoner.seek_room_net`),
ROOM_NET=PATH: with the recogniser checkpoint at PATH. CONFUSERS=SHARE: the evidence veto counts
as the named room's also the kinds the recogniser gives at least SHARE of its probability on
true blocks of the named kind (`RoomEvidence.accept`, from the confusion table CONFUSION, default
the one `room_confusion.py` measured on held-out val frames). No monkeypatching of what is measured: the
Seeker subclass below only keeps the episode's seeker to read its counters.

Writes OUT (JSON: per episode [success, collision, NE, end_reason, room_net_vetoes,
room_vetoes, explorer picks]) after every episode, and prints `episode_line`s
(../2026-12-22/paired_logs.py).
"""

import json
import os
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
from sparkd.models.room_net import RoomRecogniser
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_vln

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
split = sys.argv[4] if len(sys.argv) > 4 else "val"
use = os.environ.get("ROOM_NET", "0")
room_net = None if use == "0" else RoomRecogniser.load(None if use == "1" else use)
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label")))
detector = TargetDetector.load()
made: list = []


CONFUSERS = os.environ.get("CONFUSERS")  # a share: the veto also counts kinds read this often
if CONFUSERS is not None:
    C = np.load(os.environ.get("CONFUSION", "docs/results/f3_val/2026-12-22e/room_net_confusion_val9600.npy"))


class Seeker(seeker_mod.Seeker):
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **k)
        if CONFUSERS is not None and self.rooms is not None:
            k = self.rooms.named  # C[true, read]: the mean P the net gives `read` on true blocks
            self.rooms.accept = tuple(int(j) for j in np.flatnonzero(C[k] >= float(CONFUSERS)) if j != k) + (k,)
        made.append(self)


seeker_mod.Seeker = Seeker  # type: ignore[misc]
rows: dict[str, list] = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
    made.clear()
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=detector, room_net=room_net)
    sk = made[-1]
    row = [int(r.success), int(r.collision), round(r.geodesic_end, 2), r.end_reason, sk.room_net_vetoes, sk.room_vetoes, sk.explorer.picks]
    rows[str(off + i)] = row
    print(episode_line(off + i, r), f"room_net_vetoes {row[4]} picks {row[6]}", f"({time.monotonic() - t0:.0f} s)", flush=True)
    out.write_text(json.dumps(dict(mode=f"stream, front_end seek (shipped), room_net {use}, confusers {CONFUSERS}", split=split, eval_s=round(time.monotonic() - t0, 1),
                                   columns=["success", "collision", "NE (m)", "end_reason", "room_net_vetoes", "room_vetoes", "explorer_picks"], rows=rows)))  # fmt: skip
s = np.array([v[0] for v in rows.values()], float)
print(f"room_net {use}: SR {100 * s.mean():.1f} over {len(s)}")
