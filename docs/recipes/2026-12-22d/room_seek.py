"""[ROOM=search,evidence] python docs/recipes/2026-12-22d/room_seek.py MODEL.pt N OFFSET OUT (val)

The non-privileged counterpart of ../2026-12-22c/room_oracle.py: the seek front-end with a room
recogniser (`room_net.py`'s RoomNet) in place of the scene's room boxes. Every step the net's
16×16 block room probabilities are placed on a 0.25 m world grid at each block's own depth (as
`TargetEvidence` places the detector's blocks) and summed per cell and room kind, so each cell of
the own map gets P(kind) = its summed probability of that kind over all kinds, with N its summed
weight. For instructions that name a room:

* `search`: a frontier's cost adds its straight distance to the nearest cell that reads as the
  named kind (N >= CELL_N, P >= GOOD_P); with no such cell, as shipped;
* `evidence`: an estimate (checked every step, as the shipped room check is) whose surroundings (cells within
  REGION_M, summed) read as another kind (N >= REGION_N and P(named) < VETO_P) is refuted.

Constants fixed before the run from the net's calibration on val frames (room_net.py eval).
Otherwise as `vln_eval.py seek` (VLN `stream` in process, `run_vln`, 0.15 s prefill + 0.03 s per
token, the shipped models). Writes OUT and prints `episode_line`s (../2026-12-22/paired_logs.py).
"""

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import torch
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).parent))
import room_net  # noqa: E402

import sparkd.models.explorer as explorer_mod  # noqa: E402
import sparkd.sim.world as world_mod  # noqa: E402
import sparkd.models.seeker as seeker_mod  # noqa: E402
from sparkd.models.bridge import LatentBridge  # noqa: E402
from sparkd.models.checkpoint import asset_dir  # noqa: E402
from sparkd.models.detector import TargetDetector  # noqa: E402
from sparkd.models.evidence import DEPTH_MAX, MARGIN_M, RES_M, block_depth, block_geometry  # noqa: E402
from sparkd.models.planner import FlowPlanner  # noqa: E402
from sparkd.models.vlm import VlmReasoner  # noqa: E402
from sparkd.sim.episodes import make_episodes  # noqa: E402
from sparkd.sim.instructions import target_room  # noqa: E402
from sparkd.train.evaluate import episode_line, run_vln  # noqa: E402

torch.set_num_threads(1)
model, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
use = set(os.environ.get("ROOM", "search,evidence").split(","))
if not use <= {"search", "evidence"}:
    raise SystemExit(f"ROOM must name search and/or evidence, got {use}")
CELL_N, GOOD_P = float(os.environ.get("CELL_N", 3.0)), float(os.environ.get("GOOD_P", 0.6))
REGION_M, REGION_N, VETO_P = 1.0, float(os.environ.get("REGION_N", 20.0)), float(os.environ.get("VETO_P", 0.1))
NET = room_net.load(model)
DIAG = os.environ.get("DIAG") == "1"  # log every room check with the privileged truth (logging only)
made: dict = {}


class World(world_mod.World):
    def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(*a, **k)
        made["world"] = self


def truth(xy, room):  # type: ignore[no-untyped-def]
    """Privileged, for the diagnostic log only: metres from xy to the nearest room box of `room`,
    and to the episode's goal."""
    w = made["world"]
    d_room = min(
        (math.hypot(max(r.xmin - xy[0], 0, xy[0] - r.xmax), max(r.ymin - xy[1], 0, xy[1] - r.ymax)) for r in w.scene.rooms if r.label == room),
        default=math.inf,
    )
    return round(d_room, 2), round(float(np.hypot(*(np.asarray(xy) - w.goal))), 2)


class RoomEvidence:
    def __init__(self, start_xy, fov_deg, k):  # type: ignore[no-untyped-def]
        self.origin = np.asarray(start_xy, np.float64) - MARGIN_M
        self.n = int(2 * MARGIN_M / RES_M)
        self.S = np.zeros((self.n, self.n, len(room_net.LABELS)), np.float32)
        self.k, self.fov = k, fov_deg

    def update(self, pose, rgb, depth):  # type: ignore[no-untyped-def]
        with torch.no_grad():
            p = NET(room_net.net_input(rgb, depth, NET.height)).softmax(1)[0].permute(1, 2, 0).numpy()  # (16, 16, K)
        g = p.shape[0]
        bd = block_depth(np.asarray(depth, np.float32), g)
        u, _ = block_geometry(depth.shape[0], depth.shape[1], self.fov, g)
        ok = bd < DEPTH_MAX - 0.05
        cs, sn = math.cos(pose[2]), math.sin(pose[2])
        x = pose[0] + cs * bd - sn * bd * u[None]
        y = pose[1] + sn * bd + cs * bd * u[None]
        c = np.floor((x - self.origin[0]) / RES_M).astype(int)
        r = np.floor((y - self.origin[1]) / RES_M).astype(int)
        ok &= (r >= 0) & (r < self.n) & (c >= 0) & (c < self.n)
        np.add.at(self.S, (r[ok], c[ok]), p[ok])

    def p_named(self):  # type: ignore[no-untyped-def]
        tot = self.S.sum(-1)
        return np.where(tot > 0, self.S[..., self.k] / np.maximum(tot, 1e-9), 0.0), tot

    def region(self, xy):  # type: ignore[no-untyped-def]
        rr = int(math.ceil(REGION_M / RES_M))
        c0, r0 = (np.floor((np.asarray(xy) - self.origin) / RES_M)).astype(int)
        win = self.S[max(r0 - rr, 0) : r0 + rr + 1, max(c0 - rr, 0) : c0 + rr + 1]
        tot = float(win.sum())
        return (float(win[..., self.k].sum()) / tot if tot > 0 else 0.0), tot

    def named_tree(self):  # type: ignore[no-untyped-def]
        p, tot = self.p_named()
        rc = np.argwhere((tot >= CELL_N) & (p >= GOOD_P))
        if len(rc) == 0:
            return None
        return cKDTree(self.origin + (rc[:, ::-1] + 0.5) * RES_M)


class Explorer(explorer_mod.Explorer):
    """The shipped frontier pick with `frontier_cost` = the straight distance to the nearest cell
    that reads as the named kind (re-read at every pick; none: as shipped). Until 981ea28 this
    recipe copied `Explorer._pick` with that term added; the results were made with the copy."""

    rooms = None

    def _pick(self, xy, head_world, yaw):  # type: ignore[no-untyped-def]
        tree = self.rooms.named_tree() if self.rooms is not None else None
        self.frontier_cost = None if tree is None else (lambda p: float(tree.query(p)[0]))
        if tree is not None:
            made["search_picks"] = made.get("search_picks", 0) + 1
        return super()._pick(xy, head_world, yaw)


class Seeker(seeker_mod.Seeker):
    def __init__(self, instruction, *a, **k):  # type: ignore[no-untyped-def]
        super().__init__(instruction, *a, **k)
        room = target_room(instruction)
        self.room_name = room
        self.rooms = None
        self.room_refuted = 0
        made["named"] = room is not None
        if room is None:
            return
        self.rooms = RoomEvidence(self.pose[:2], self.fov_deg, room_net.LABELS.index(room))
        if "search" in use:
            ex = Explorer(self.fov_deg)
            ex.rooms = self.rooms
            ex.reset(self.pose[:2])
            self.explorer = ex
        made["seeker"] = self

    def step(self, pose, rgb, depth, t):  # type: ignore[no-untyped-def]
        if self.rooms is not None and not self.stop and t >= self.last_step + seeker_mod.STEP_S - 1e-6:
            self.rooms.update(np.asarray(pose, np.float64), rgb, depth)
        return super().step(pose, rgb, depth, t)

    def other_room(self, xy):  # type: ignore[no-untyped-def]
        if self.rooms is not None and "evidence" in use:
            p, tot = self.rooms.region(xy)
            if DIAG:
                made.setdefault("checks", []).append([round(self.last_step, 1), *np.round(xy, 2).tolist(), round(p, 3), round(tot, 1), *truth(xy, self.room_name)])
            if tot >= REGION_N and p < VETO_P:
                self.room_refuted += 1
                return True
        return super().other_room(xy)


seeker_mod.Seeker = Seeker  # type: ignore[misc]
world_mod.World = World  # type: ignore[misc]
checks: dict[str, list] = {}
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label")))
detector = TargetDetector.load()
rows: dict[str, list] = {}
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("vln", "val", n, seed_offset=off)):
    made.clear()
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=detector)
    sk = made.get("seeker")
    refuted = sk.room_refuted if sk is not None else 0
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 2), r.end_reason, int(made.get("named", False)), refuted, made.get("search_picks", 0)]
    if DIAG:
        cells = []
        if sk is not None and sk.rooms is not None:  # per seen cell: P(named), N, in a named room box (privileged)
            p, tot = sk.rooms.p_named()
            rc = np.argwhere(tot >= CELL_N)
            xy = sk.rooms.origin + (rc[:, ::-1] + 0.5) * RES_M
            boxes = [r for r in made["world"].scene.rooms if r.label == sk.room_name]
            inside = np.zeros(len(xy), bool)
            for b in boxes:
                inside |= (xy[:, 0] >= b.xmin) & (xy[:, 0] <= b.xmax) & (xy[:, 1] >= b.ymin) & (xy[:, 1] <= b.ymax)
            edges = np.array([0, 0.2, 0.4, 0.6, 0.8, 1.01])
            k = np.digitize(p[tuple(rc.T)], edges) - 1
            cells = [[int((k == j).sum()), int(((k == j) & inside).sum())] for j in range(5)]
        checks[str(off + i)] = dict(checks=made.get("checks", []), cells_by_p=cells)
        out.with_suffix(".checks.json").write_text(json.dumps(dict(columns=["t", "x", "y", "p_named", "n", "m_to_named_room", "m_to_goal"], checks=checks)))
    print(episode_line(off + i, r), f"room_named {int(made.get('named', False))} room_refuted {refuted} search_picks {made.get('search_picks', 0)}", f"({time.monotonic() - t0:.0f} s)", flush=True)
    out.write_text(json.dumps(dict(mode=f"stream, front_end seek, room net {model} {sorted(use)} CELL_N {CELL_N} GOOD_P {GOOD_P} REGION_N {REGION_N} VETO_P {VETO_P}", split="val",
                                   eval_s=round(time.monotonic() - t0, 1), columns=["success", "collision", "NE (m)", "end_reason", "room_named", "room_refuted", "search_picks"], rows=rows)))  # fmt: skip
s = np.array([v[0] for v in rows.values()], float)
print(f"room net {sorted(use)}: SR {100 * s.mean():.1f} over {len(s)}")
