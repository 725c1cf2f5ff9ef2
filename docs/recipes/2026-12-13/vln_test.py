"""Final, one-shot VLN measurements on the TEST split (no tuning after this):
direction check on >= 100 (scene, pose) pairs, early-intent curve at 100 start poses.
python data/cand2/vln_test.py VLM BRIDGE PLANNER OUT   ("" = shipped)"""
import sys, json, math, time, logging
import numpy as np, torch
torch.set_num_threads(1)
from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.evaluate import _heading, _wrap, direction_check, visible_direction_check, run_vln, summarize
from sparkd.train.contrast import generate_pairs
from sparkd.bench.metrics import bootstrap_ci
vlm, bridge, planner, out = sys.argv[1:5]
r = VlmReasoner.load(vlm or None); b = LatentBridge.load(bridge or None); p = FlowPlanner.load(planner or None)
res = {"split": "test", "vlm": vlm or "shipped", "bridge": bridge or "shipped", "planner": planner or "shipped"}
t0 = time.monotonic()
pairs = generate_pairs(110, split="test", seed_offset=0, seed=5, for_eval=True)
res["visible_direction_check"] = visible_direction_check(pairs, r, b, p)
print(res["visible_direction_check"], round(time.monotonic() - t0), flush=True)
n_specs = 170
dc = direction_check(make_episodes("vln", "test", n_specs), r, b, p)
res["direction_check"] = {**dc, "pairs": dc["pairs_x2"] / 2, "specs": n_specs}
print(res["direction_check"], round(time.monotonic() - t0), flush=True)
fr = (1 / 8, 1 / 4, 1 / 2, 3 / 4)
agree = {f: [] for f in fr}
for spec in make_episodes("vln", "test", 100):
    w = World(spec); obs = w.observe()
    frames = np.repeat(obs.rgb[None], r.cfg.n_frames, 0)
    hidden = np.stack([s.hidden for s in r.generate(frames, spec.instruction)])
    full = _heading(p.plan(obs.rgb, obs.depth, SlotGoal(b(hidden)), seed=0).traj)
    for f in fr:
        k = max(1, round(f * len(hidden)))
        h = _heading(p.plan(obs.rgb, obs.depth, SlotGoal(b(hidden[:k])), seed=0).traj)
        agree[f].append(abs(_wrap(h - full)) < math.radians(30))
res["early_curve"] = {f"{f:.3f}": {"agree_pct": 100.0 * float(np.mean(v)), "ci95": [100 * x for x in bootstrap_ci(np.array(v, float))]} for f, v in agree.items()}
print(res["early_curve"], flush=True)
rows = []
n_stream = int(sys.argv[5]) if len(sys.argv) > 5 else 0
for spec in make_episodes("vln", "test", n_stream):
    rr, _ = run_vln(spec, r, b, p); rows.append(rr); print(spec.episode_id, rr, flush=True)
if rows:
    res["stream"] = summarize(rows)
    res["stream"]["SR_ci"] = [100 * x for x in bootstrap_ci(np.array([x.success for x in rows], float))]
res["eval_s"] = round(time.monotonic() - t0, 1)
print(json.dumps(res), flush=True)
json.dump(res, open(out, "w"), indent=1)
