"""python docs/recipes/2026-12-22b/timeout_diag.py SEED,SEED,... (val offsets)

Where the time of the shipped seek front-end's VLN timeouts goes (privileged diagnostic, used
val seeds): per episode the time with a target estimate, whether the robot ever entered the
target's room, the rooms in the order visited, its path length and mean speed, the own map's
known free area against the scene's."""
import json, sys, math
import numpy as np, torch
import sparkd.models.seeker as seeker_mod
import sparkd.sim.world as world_mod
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episode
from sparkd.sim.config import DEFAULT_SPLIT_SEEDS
from sparkd.train.evaluate import run_vln
torch.set_num_threads(1)
seeds = [int(s) for s in sys.argv[1].split(",")]
made = {}
class W(world_mod.World):
    def __init__(self, *a, **k):
        super().__init__(*a, **k); made["w"] = self
class S(seeker_mod.Seeker):
    def __init__(self, *a, **k):
        super().__init__(*a, **k); made["s"] = self; self.log = []
    def step(self, pose, rgb, depth, t):
        did = super().step(pose, rgb, depth, t)
        if did:
            w = made["w"]; o = w.scene.objects[w.spec.target_index]
            ids = None
            self.log.append((t, float(pose[0]), float(pose[1]), self.est is not None, w.scene.room_at(np.asarray(pose[:2])), self.explorer.picks))
        return did
world_mod.World = W; seeker_mod.Seeker = S
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label"))); det = TargetDetector.load()
base = DEFAULT_SPLIT_SEEDS["val"][0]
for sd in seeds:
    spec = make_episode("vln", "val", base + sd)
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=det)
    w, s = made["w"], made["s"]; sc = w.scene; o = sc.objects[spec.target_index]
    L = s.log; T = L[-1][0]
    rooms = [x[4] for x in L]
    t_room = next((x[0] for x in L if x[4] == o.room), None)
    est_t = sum(1 for x in L if x[3]) * 0.1
    path = sum(math.hypot(L[i+1][1]-L[i][1], L[i+1][2]-L[i][2]) for i in range(len(L)-1))
    m = s.explorer.map; known = float(((m._kept < 0) & ~m.occupancy).sum()) * m.cfg.resolution**2
    order = []
    for x in rooms:
        if not order or order[-1] != x: order.append(x)
    start_room = sc.room_at(np.asarray(spec.start[:2]))
    print(json.dumps(dict(seed=sd, end=r.end_reason, T=round(T,1), budget=round(spec.max_steps*w.settings.sim.dt,1), geo=round(spec.geodesic_m,1),
        instr=spec.instruction, target_room=o.room, start_room=start_room, n_rooms=len(sc.rooms) if hasattr(sc,'rooms') else None,
        t_enter_target_room=t_room, est_time=round(est_t,1), path_m=round(path,1), mean_speed=round(path/T,2), known_free_m2=round(known,1),
        free_m2=round(sc.free_area_m2,1), picks=s.explorer.picks, room_order=order[:12], refuted=s.refuted, size_vetoes=s.size_vetoes)), flush=True)
