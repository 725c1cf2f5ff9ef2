"""python docs/recipes/2026-12-22b/nearmiss.py SEED,SEED,... [SPLIT]

Wrong stops of the shipped seek front-end 3–5 m from the goal: where the robot stopped against
the target object, the goal and the estimate (privileged diagnostic)."""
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
from sparkd.train.evaluate import run_vln
torch.set_num_threads(1)
seeds = [int(s) for s in sys.argv[1].split(",")]
split = sys.argv[2] if len(sys.argv) > 2 else "val"
made = {}
class W(world_mod.World):
    def __init__(self, *a, **k):
        super().__init__(*a, **k); made["w"] = self
class S(seeker_mod.Seeker):
    def __init__(self, *a, **k):
        super().__init__(*a, **k); made["s"] = self
world_mod.World = W; seeker_mod.Seeker = S
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label")))
det = TargetDetector.load()
from sparkd.sim.config import DEFAULT_SPLIT_SEEDS
base = DEFAULT_SPLIT_SEEDS[split][0]
for sd in seeds:
    spec = make_episode("vln", split, base + sd)
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=det)
    w, s = made["w"], made["s"]
    sc = w.scene
    pos = np.asarray(w.pose[:2])
    tgt = sc.objects[spec.target_index]
    dt = float(tgt.distance_to(pos[None])[0])
    goal = np.asarray(spec.goal)
    # nearest object of same label
    same = [(i, float(o.distance_to(pos[None])[0])) for i, o in enumerate(sc.objects) if o.label == tgt.label]
    near_obj = min(range(len(sc.objects)), key=lambda i: float(sc.objects[i].distance_to(pos[None])[0]))
    no = sc.objects[near_obj]
    est = s.est
    print(json.dumps(dict(seed=sd, end=r.end_reason, ok=bool(r.success), ne=round(r.geodesic_end, 2),
        instr=spec.instruction, target=tgt.label, size=[round(float(x),2) for x in getattr(tgt,'size',(0,0))],
        d_target=round(dt, 2), d_goal_euclid=round(float(np.hypot(*(pos-goal))), 2),
        goal_to_target=round(float(tgt.distance_to(goal[None])[0]), 2),
        nearest=no.label, d_nearest=round(float(no.distance_to(pos[None])[0]), 2),
        same_label=[(i, round(d,2)) for i, d in same], target_idx=spec.target_index,
        est_to_target=(round(float(tgt.distance_to(np.asarray(est)[None])[0]), 2) if est is not None else None))), flush=True)
