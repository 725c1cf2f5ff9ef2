"""[PLANNER=wide|fast] [SLOT_TURN=1 [SLOT_TURN_ON=back]] [DIRECT_LOS=1] [SIZE_CHECK=0|1] \
    python docs/recipes/2026-12-22c/vln_eval.py FRONT_END N OFFSET OUT [SPLIT]

As docs/recipes/2026-12-22/vln_eval.py (VLN `stream` in process, `run_vln`, 0.15 s prefill + 0.03 s
per token, the shipped models; FRONT_END `vlm` or `seek`), plus:

* PLANNER: the shipped planner variant, `wide` (default; the shipped default until 2026-12-23,
  then named `default`, which is still accepted) or `fast` (added 2026-12-23b);
* SLOT_TURN=1: the planner's turn in place on the slots' intent (`sparkd.models.intent.SlotTurn`
  with the shipped `intent_label` probe); SLOT_TURN_ON: the intents that start a turn, comma-
  separated (default "sharp left,sharp right,back");
* DIRECT_LOS=1: `Seeker(direct_los=True)` (head straight for a near estimate only with a clear
  line on the own map; the default since 2026-12-22b);
* TURN_CLAMP=DEG: `Seeker(turn_clamp_deg=DEG)` (the answer names no heading further off than DEG);
* TURN_WEIGHT=M: `Seeker(explore_turn_weight_m=M)` (a frontier off the robot's heading costs M
  metres per radian more);
* AWAY_WEIGHT=W: `Seeker(explore_away_weight=W)` (a frontier costs W metres less per metre from
  the start).

Writes OUT (JSON: per episode [success, collision, NE, end_reason, size_vetoes, cumulative slot
turns]) after every episode, and prints `episode_line`s (read by ../2026-12-22/paired_logs.py).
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
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_vln

torch.set_num_threads(1)
front_end, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
split = sys.argv[5] if len(sys.argv) > 5 else "val"
if front_end not in ("vlm", "seek"):
    raise SystemExit(f"FRONT_END must be vlm or seek, got {front_end!r}")
seek = front_end == "seek"
reasoner, planner = VlmReasoner.load(), FlowPlanner.load(variant=os.environ.get("PLANNER", "wide"))
if os.environ.get("SLOT_PACE"):
    planner.slot_pace = float(os.environ["SLOT_PACE"])
bridge = LatentBridge.load(str(asset_dir("bridge_label")) if seek else None)
detector = TargetDetector.load(os.environ.get("DETECTOR") or None) if seek else None
force = os.environ.get("SIZE_CHECK")
if force not in (None, "0", "1"):
    raise SystemExit(f"SIZE_CHECK must be 0 or 1, got {force!r}")
made: list = []
from sparkd.models.intent import IntentProbe, SlotTurn
from sparkd.models.intent import SlotTurnConfig
_on = tuple(os.environ.get("SLOT_TURN_ON", "sharp left,sharp right,back").split(","))
slot_turn = SlotTurn(IntentProbe.load(str(asset_dir("intent_label"))), SlotTurnConfig(on=_on)) if os.environ.get("SLOT_TURN") == "1" else None


class Seeker(seeker_mod.Seeker):
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        kw = ({"size_check": force == "1"} | k) if force else dict(k)
        if os.environ.get("DIRECT_LOS") == "1":
            kw["direct_los"] = True
        if os.environ.get("AWAY_WEIGHT"):
            kw["explore_away_weight"] = float(os.environ["AWAY_WEIGHT"])
        if os.environ.get("TURN_WEIGHT"):
            kw["explore_turn_weight_m"] = float(os.environ["TURN_WEIGHT"])
        if os.environ.get("TURN_CLAMP"):
            kw["turn_clamp_deg"] = float(os.environ["TURN_CLAMP"])
        super().__init__(*a, **kw)
        made.append(self)


seeker_mod.Seeker = Seeker  # type: ignore[misc]
rows: dict[str, list] = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=detector, slot_turn=slot_turn)
    vetoes = made[-1].size_vetoes if made else 0
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 2), r.end_reason, vetoes, slot_turn.turns if slot_turn else 0]
    print(episode_line(off + i, r), f"size_vetoes {vetoes}", f"({time.monotonic() - t0:.0f} s)", flush=True)
    meta = dict(mode=f"stream, planner {os.environ.get('PLANNER', 'wide')}, front_end {front_end}, slot_pace {planner.slot_pace}, detector {os.environ.get('DETECTOR') or 'shipped'}, size_check {force or 'shipped'}, slot_turn {slot_turn is not None} on {_on if slot_turn else None}, direct_los {os.environ.get('DIRECT_LOS') == '1'}, turn_clamp {os.environ.get('TURN_CLAMP')}, turn_weight {os.environ.get('TURN_WEIGHT')}, away_weight {os.environ.get('AWAY_WEIGHT')}", split=split, eval_s=round(time.monotonic() - t0, 1),
                columns=["success", "collision", "NE (m)", "end_reason", "size_vetoes", "slot_turns_cumulative"])  # fmt: skip
    out.write_text(json.dumps(dict(**meta, rows=rows)))
s = np.array([v[0] for v in rows.values()], float)
print(f"{front_end}: SR {100 * s.mean():.1f} over {len(s)}")
