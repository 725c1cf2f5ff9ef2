"""python docs/recipes/2026-12-22b/turn_contacts.py SEED,SEED,... (val offsets)

The slot-turn arm's contacts: at the end of each episode, whether the shim was turning, for how
long, its share of the plans in the last 2 s and in the episode, and the nearest walker (distance,
bearing, speed, distracted or not)."""
import sys, math, json, numpy as np, torch
import sparkd.sim.world as world_mod
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.models.intent import IntentProbe, SlotTurn
from sparkd.sim.episodes import make_episode
from sparkd.train.evaluate import run_vln
torch.set_num_threads(1)
made = {}
class W(world_mod.World):
    def __init__(self, *a, **k):
        super().__init__(*a, **k); made["w"] = self
world_mod.World = W
class T(SlotTurn):
    def step(self, slots):
        out = super().step(slots)
        self.log.append((made["w"].steps, out is not None))
        return out
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label"))); det = TargetDetector.load()
shim = T(IntentProbe.load(asset_dir("intent_label")))
for sd in [int(s) for s in sys.argv[1].split(",")]:
    shim.log = []
    spec = make_episode("vln", "val", 100000 + sd)
    r, _ = run_vln(spec, reasoner, bridge, planner, detector=det, slot_turn=shim)
    w = made["w"]; L = shim.log
    on = [x[1] for x in L]
    # how long turning before the end (plans of 0.1 s)
    run = 0
    for x in reversed(on):
        if not x: break
        run += 1
    last2s = sum(on[-20:])
    peds = w.pedestrian_states()
    p = np.asarray(w.pose)
    d = np.hypot(*(peds[:, :2] - p[:2]).T) if len(peds) else np.array([np.inf])
    j = int(np.argmin(d))
    rel = peds[j, :2] - p[:2]; brg = math.degrees((math.atan2(rel[1], rel[0]) - p[2] + math.pi) % (2*math.pi) - math.pi)
    dis = bool(w.crowd.distracted[j]) if hasattr(w, "crowd") and hasattr(w.crowd, "distracted") else None
    print(json.dumps(dict(seed=sd, end=r.end_reason, T=round(w.steps * w.settings.sim.dt, 1), turning_at_end=bool(on[-1]) if on else None,
        turn_run_s=round(run * 0.1, 1), turning_share_last2s=last2s / 20, turn_share_episode=round(float(np.mean(on)), 2),
        ped_d=round(float(d[j]), 2), ped_bearing=round(brg), ped_speed=round(float(np.hypot(*peds[j, 2:4])), 2) if peds.shape[1] >= 4 else None, distracted=dis)), flush=True)
