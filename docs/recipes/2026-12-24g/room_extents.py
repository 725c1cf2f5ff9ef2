"""python docs/recipes/2026-12-24g/room_extents.py N OFFSET OUT.json [CLOSE_M]

The other half of the pooled-room question (room_pool.py is the first): does the robot's own map
split into the true rooms? The shipped seek front-end runs VLN `stream` in process (val, used
seeds; fast planner), and a passive second map of the same frames (`EgoMap` with the wall-lines
source, which maps wall-high cells) is segmented every 10 s of an episode:

* walls: the wall-high cells seen, and their straight continuations through the unseen
  (`EgoMap.wall_lines`), with the door gaps closed (a morphological closing along x and along y
  with a line CLOSE_M long, default 1.6 m: the simulator's doors are 1.0-1.4 m wide);
* rooms: the 4-connected components of the seen-free cells off those walls, 1 m^2 or more.

Against the scene's room boxes (privileged, for this diagnostic only): a component's purity (the
share of its cells in its majority room), cell-weighted, and how many components a room's seen
cells fall into (>= 1 m^2 of that room in the component). Nothing is chosen on it.

POOL=1: also the end-to-end reading the search and the veto would use. Every seeker step the
shipped room recogniser's blocks are placed at their own depth (as `RoomEvidence` places them);
at a snapshot each block point on a component (grown by 0.3 m, so that the furniture and walls
bounding it count) adds its probabilities to that component. A component with >= 100 block
views is read as the argmax kind, against the kind of its majority room.
"""

import json
import math
import os
import sys

import numpy as np
import torch
from scipy import ndimage

import sparkd.models.seeker as seeker_mod
import sparkd.sim.world as world_mod
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.room_evidence import block_points
from sparkd.models.room_extents import segment  # moved there (2026-12-24h), unchanged
from sparkd.models.room_net import RoomRecogniser
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import run_vln

POOL = os.environ.get("POOL") == "1"
rec = RoomRecogniser.load() if POOL else None
MIN_VIEWS, GROW = 100, 3  # block views per component; cells a component is grown by
torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
close_m = float(sys.argv[4]) if len(sys.argv) > 4 else 1.6
EVERY_S, MIN_CELLS = 10.0, 100  # 0.1 m cells: 1 m^2


def truth(m: EgoMap, rooms: list) -> np.ndarray:
    """(H, W) int: the index + 1 of the room box holding each cell's centre (0: none)."""
    h, w = m._kept.shape
    ys, xs = np.mgrid[0:h, 0:w]
    x = m._origin[0] + (xs + 0.5) * m.cfg.resolution
    y = m._origin[1] + (ys + 0.5) * m.cfg.resolution
    t = np.zeros((h, w), int)
    for i, r in enumerate(rooms):
        t[(t == 0) & (x >= r.xmin) & (x <= r.xmax) & (y >= r.ymin) & (y <= r.ymax)] = i + 1
    return t


worlds: list = []
_World = world_mod.World


class World(_World):  # type: ignore[misc, valid-type]
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **k)
        worlds.append(self)


world_mod.World = World  # type: ignore[misc]
snaps: list[dict] = []
_Seeker = seeker_mod.Seeker


class Seeker(_Seeker):  # type: ignore[misc, valid-type]
    def __init__(self, instruction, detector, start_pose, fov_deg, **k):  # type: ignore[no-untyped-def]
        super().__init__(instruction, detector, start_pose, fov_deg, **k)
        cfg = EgoMapConfig(fov_deg=fov_deg, margin_m=16.0, layout_source="wall_lines",
                           layout_block_p=0.5, layout_cost=10.0)  # fmt: skip
        self.passive = EgoMap(cfg)
        self.passive.reset(np.asarray(start_pose[:2]), np.asarray(start_pose[:2]))
        self.next_snap = EVERY_S
        self.fov = fov_deg
        self.points: list[np.ndarray] = []  # (B, 2 + K): world xy and probabilities per block

    def _blocks(self, pose, rgb, depth) -> None:  # type: ignore[no-untyped-def]
        assert rec is not None
        probs = rec.probs(rgb, depth)  # (g, g, K)
        x, y, ok = block_points(pose, depth, self.fov, probs.shape[0])  # as `RoomEvidence`
        self.points.append(np.concatenate([x[ok][:, None], y[ok][:, None], probs[ok]], 1))

    def step(self, pose, rgb, depth, t):  # type: ignore[no-untyped-def]
        done = super().step(pose, rgb, depth, t)
        if done:
            self.passive.update(depth, pose, t)
            if POOL:
                self._blocks(pose, rgb, depth)
            if t >= self.next_snap - 1e-6:
                self.next_snap += EVERY_S
                snaps.append(judge(self.passive, t, self.points))
        return done


def judge(m: EgoMap, t: float, points: list) -> dict:
    rooms = worlds[-1].scene.rooms
    lab, tru = segment(m, close_m), truth(m, rooms)
    read = []  # (pooled kind right, block views) per component with enough views
    if POOL and points and lab.max() > 0:
        grown = ndimage.grey_dilation(lab, size=(2 * GROW + 1, 2 * GROW + 1))
        grown = np.where(lab > 0, lab, grown)
        pts = np.concatenate(points)
        r, c, ok = m._cells(pts[:, :2])
        comp = np.zeros(len(pts), int)
        comp[ok] = grown[r[ok], c[ok]]
        labels = rec.cfg.labels
        for k in [k for k in np.unique(lab) if k > 0]:
            sel = comp == k
            tr = tru[lab == k]
            tr = tr[tr > 0]
            if sel.sum() < MIN_VIEWS or not len(tr):
                continue
            kind = rooms[int(np.bincount(tr).argmax()) - 1].label
            guess = labels[int(pts[sel, 2:].sum(0).argmax())]
            read.append([int(guess == kind), int(sel.sum()), kind, guess])
    comps = [c for c in np.unique(lab) if c > 0]
    pure, cells, per_room = 0.0, 0, {}
    for c in comps:
        tr = tru[lab == c]
        tr = tr[tr > 0]
        if not len(tr):
            continue
        counts = np.bincount(tr)
        pure += counts.max()
        cells += len(tr)
        for r in np.nonzero(counts >= MIN_CELLS)[0]:
            per_room[int(r)] = per_room.get(int(r), 0) + 1
    seen_rooms = {int(r) for r in np.unique(tru[m.known & ~m.occupancy]) if r > 0
                  and (tru[m.known & ~m.occupancy] == r).sum() >= MIN_CELLS}  # fmt: skip
    return {
        "t": round(t, 1), "components": len(comps), "purity": pure / cells if cells else math.nan,
        "rooms_seen": len(seen_rooms), "rooms_found": len(per_room),
        "components_per_room": float(np.mean(list(per_room.values()))) if per_room else math.nan,
        "read": read,
    }  # fmt: skip


seeker_mod.Seeker = Seeker  # type: ignore[misc]
reasoner, planner = VlmReasoner.load(), FlowPlanner.load(variant="fast")
bridge, det = LatentBridge.load(str(asset_dir("bridge_label"))), TargetDetector.load()
rows = []
for i, spec in enumerate(make_episodes("vln", "val", n, seed_offset=off)):
    before = len(snaps)
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=det)
    ep = snaps[before:]
    rows.append({"episode": off + i, "end": r.end_reason, "snaps": ep})
    last = ep[-1] if ep else {}
    print(off + i, r.end_reason, json.dumps(last), flush=True)
allsnaps = [s for row in rows for s in row["snaps"]]
summary = {
    "close_m": close_m, "episodes": n, "snapshots": len(allsnaps),
    "purity_mean": float(np.nanmean([s["purity"] for s in allsnaps])),
    "purity_p10": float(np.nanpercentile([s["purity"] for s in allsnaps], 10)),
    "components_per_room_mean": float(np.nanmean([s["components_per_room"] for s in allsnaps])),
    "pooled_reads": len([x for s in allsnaps for x in s["read"]]),
    "pooled_read_right": float(np.mean([x[0] for s in allsnaps for x in s["read"]])) if any(s["read"] for s in allsnaps) else None,
    "rooms_found_over_seen": float(sum(s["rooms_found"] for s in allsnaps) / max(1, sum(s["rooms_seen"] for s in allsnaps))),
}  # fmt: skip
print(json.dumps(summary, indent=1))
with open(out, "w") as f:
    json.dump({"summary": summary, "episodes": rows}, f, indent=1)
