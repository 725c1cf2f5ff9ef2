"""python docs/recipes/2026-12-22b/trace.py SEED (val offset)

A shipped seek VLN episode, once a second: pose, speed, the seeker's waypoint (bearing, distance),
whether it has an estimate, the nearest pedestrian and the answer the VLM is made to say."""
import sys, math, numpy as np, torch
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
made = {}
class W(world_mod.World):
    def __init__(self, *a, **k):
        super().__init__(*a, **k); made["w"] = self
class S(seeker_mod.Seeker):
    def __init__(self, *a, **k):
        super().__init__(*a, **k); made["s"] = self
world_mod.World = W; seeker_mod.Seeker = S
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(str(asset_dir("bridge_label"))); det = TargetDetector.load()
sd = int(sys.argv[1]); spec = make_episode("vln", "val", 100000 + sd)
print(spec.instruction)
last = {"t": -9, "xy": None}
def on_cycle(t, text, k):
    w, s = made["w"], made["s"]
    if t - last["t"] < 1.0: return
    p = np.asarray(w.pose); v = 0.0 if last["xy"] is None else math.hypot(*(p[:2] - last["xy"])) / (t - last["t"])
    last.update(t=t, xy=p[:2].copy())
    wp = s.wp - p[:2]; b = math.degrees((math.atan2(wp[1], wp[0]) - p[2] + math.pi) % (2 * math.pi) - math.pi)
    peds = [math.hypot(*(np.asarray(q) - p[:2])) for q in w.pedestrian_states()[:, :2]] if len(w.pedestrian_states()) else []
    print(f"t {t:5.1f} xy ({p[0]:5.2f},{p[1]:5.2f}) yaw {math.degrees(p[2]):6.1f} v {v:4.2f} wp b {b:6.1f} d {math.hypot(*wp):4.1f} est {s.est is not None} ped {min(peds) if peds else -1:4.1f} | {text[:60]}")
r, _ = run_vln(spec, reasoner, bridge, planner, detector=det, on_cycle=on_cycle)
print(r.end_reason, r.success)
