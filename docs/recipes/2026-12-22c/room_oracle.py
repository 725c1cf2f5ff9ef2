"""[ORACLE=search,evidence] python docs/recipes/2026-12-22c/room_oracle.py N OFFSET OUT (val)

A bound, privileged: what would the shipped seek front-end gain if it knew where the room the
instruction names is? For instructions that name a room ("... the green plant in the dining
area"; `target_room`), the recipe reads that room's floor from the scene (every room of that
kind) and gives it to the seeker:

* `search`: a frontier's cost is its distance along the own map (as shipped) plus its straight
  distance to the named room's floor — the search heads for the named room and explores it first;
* `evidence`: cells farther than 1 m from the named room's floor get no target evidence (the
  target's other instances in other rooms are never the estimate), as the stated direction does.

Instructions without a room phrase run as shipped. Otherwise as `vln_eval.py seek` (VLN
`stream` in process, `run_vln`, 0.15 s prefill + 0.03 s per token, the shipped models). Writes
OUT and prints `episode_line`s (read by ../2026-12-22/paired_logs.py)."""

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import torch
from scipy import ndimage
from scipy.spatial import cKDTree

import sparkd.models.explorer as explorer_mod
import sparkd.models.seeker as seeker_mod
import sparkd.sim.world as world_mod
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.geodesic import geodesic_field
from sparkd.sim.instructions import target_room
from sparkd.train.evaluate import episode_line, run_vln

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
oracle = set(os.environ.get("ORACLE", "search,evidence").split(","))
if not oracle <= {"search", "evidence"}:
    raise SystemExit(f"ORACLE must name search and/or evidence, got {oracle}")
TOL_M = 1.0
made: dict = {}


class World(world_mod.World):
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **k)
        made["w"] = self


def room_tree(scene, room: str):  # type: ignore[no-untyped-def]
    """A KD-tree over the floor (0.2 m points) of every room of kind `room` (rooms are boxes)."""
    pts = [
        np.stack(np.meshgrid(np.arange(r.xmin, r.xmax + 1e-9, 0.2), np.arange(r.ymin, r.ymax + 1e-9, 0.2)), -1).reshape(-1, 2)
        for r in scene.rooms
        if r.label == room
    ]
    return cKDTree(np.concatenate(pts)) if pts else None


class Explorer(explorer_mod.Explorer):
    tree = None

    def _pick(self, xy, head_world, yaw):  # type: ignore[no-untyped-def]
        if self.tree is None:
            return super()._pick(xy, head_world, yaw)
        m = self.map
        occ = m.occupancy
        known_free = (m._kept < 0) & ~occ
        unknown = (m._kept == 0) & (m._fading == 0)
        front = known_free & ndimage.binary_dilation(unknown)
        lab, k_n = ndimage.label(front, structure=np.ones((3, 3)))
        if k_n == 0:
            return None
        free = m._free(xy, m.cfg.inflate_m, occ)
        field = geodesic_field(free, m._origin, m.cfg.resolution, xy)
        best, best_cost = None, math.inf
        sizes = ndimage.sum(front, lab, np.arange(1, k_n + 1))
        for k in np.nonzero(sizes >= explorer_mod.MIN_CLUSTER)[0]:
            cells = lab == k + 1
            d = np.where(cells, field, np.inf)
            i = int(np.argmin(d))
            dist = float(d.flat[i])
            if not np.isfinite(dist) or dist < explorer_mod.MIN_DIST_M:
                continue
            r, c = np.unravel_index(i, d.shape)
            p = m._origin + (np.array([c, r]) + 0.5) * m.cfg.resolution
            cost = dist + float(self.tree.query(p)[0])
            if head_world is not None:
                b = math.atan2(p[1] - xy[1], p[0] - xy[0]) - head_world
                cost += explorer_mod.HEAD_WEIGHT_M * abs((b + math.pi) % (2 * math.pi) - math.pi)
            if cost < best_cost:
                best, best_cost = p, cost
        return best


class Seeker(seeker_mod.Seeker):
    def __init__(self, instruction, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(instruction, *a, **k)
        self.oracle_room = target_room(instruction)
        tree = room_tree(made["w"].scene, self.oracle_room) if self.oracle_room else None
        made["tree"] = tree
        if tree is None:
            return
        if "search" in oracle:
            ex = Explorer(self.fov_deg)
            ex.tree = tree
            ex.reset(self.pose[:2])
            self.explorer = ex
        if "evidence" in oracle:
            ev = self.evidence
            c = ev.centres()
            d = tree.query(c.reshape(-1, 2))[0].reshape(c.shape[:2])
            barred = d > TOL_M
            ev.L[barred] = np.minimum(ev.L[barred], 0.0)
            ev.vetoed |= barred


world_mod.World = World  # type: ignore[misc]
seeker_mod.Seeker = Seeker  # type: ignore[misc]
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label")))
detector = TargetDetector.load()
rows: dict[str, list] = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", "val", n, seed_offset=off)):
    made.clear()
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=detector)
    named = made.get("tree") is not None
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 2), r.end_reason, int(named)]
    print(episode_line(off + i, r), f"room_named {int(named)}", f"({time.monotonic() - t0:.0f} s)", flush=True)
    out.write_text(json.dumps(dict(mode=f"stream, front_end seek, room oracle {sorted(oracle)}", split="val",
                                   eval_s=round(time.monotonic() - t0, 1), columns=["success", "collision", "NE (m)", "end_reason", "room_named"], rows=rows)))  # fmt: skip
s = np.array([v[0] for v in rows.values()], float)
print(f"room oracle {sorted(oracle)}: SR {100 * s.mean():.1f} over {len(s)}")
