"""Step 4 (VAL split only): direction_check, VLM head contrast at the direction-check poses,
visible-pair check (val contrast pairs, `sparkd.train.contrast` on val specs), early-intent curve,
optional stream SR.

.venv/bin/python data/vln2/eval.py --vlm data/vln2/vlm --bridge data/vln2/bridge --planner P --json out.json
(empty string = shipped)
"""

import argparse
import json
import logging
import math
import time

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.evaluate import _bearing, _heading, _wrap, direction_check, run_vln, summarize

ap = argparse.ArgumentParser()
ap.add_argument("--vlm", default="")
ap.add_argument("--bridge", default="")
ap.add_argument("--kind", default="xattn")
ap.add_argument("--planner", default="")
ap.add_argument("--json", required=True)
ap.add_argument("--stream", type=int, default=0)
ap.add_argument("--vis-pairs", type=int, default=60)
args = ap.parse_args()
logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
torch.set_num_threads(1)
r = VlmReasoner.load(args.vlm or None)
b = LatentBridge.load(args.bridge or None, kind=args.kind)
p = FlowPlanner.load(args.planner or None)
out = {
    "vlm": args.vlm or "shipped",
    "bridge": args.bridge or "shipped",
    "kind": args.kind,
    "planner": args.planner or "shipped",
    "split": "val",
}
t0 = time.time()
specs60 = make_episodes("vln", "val", 60)
out["direction_check"] = direction_check(specs60, r, b, p)
logging.info("direction_check %s (%.0f s)", out["direction_check"], time.time() - t0)

# VLM head clause at the direction-check poses (same selection as direction_check)
diff = tot = 0
for spec in specs60:
    w = World(spec)
    pose = w.pose
    objs = [(o, _bearing(pose, o.center)) for o in w.scene.objects]
    left = [x for x in objs if math.radians(30) < x[1] < math.radians(100)]
    right = [x for x in objs if -math.radians(100) < x[1] < -math.radians(30)]
    if not left or not right:
        continue
    frames = np.repeat(w.observe().rgb[None], r.cfg.n_frames, 0)
    heads = []
    for obj, _ in (left[0], right[0]):
        text = f"Walk towards the {obj.label} in the {obj.room}. Stop next to the {obj.label}."
        heads.append(r.answer(frames, text).split(" . ")[0])
    diff += heads[0] != heads[1]
    tot += 1
out["dc_vlm_head_differs"] = {"pairs": tot, "pct": 100.0 * diff / max(1, tot)}
logging.info("dc head differs %s", out["dc_vlm_head_differs"])

# visible pairs on val poses (both objects in view, labels differ, > 40 deg apart)
from sparkd.train.contrast import generate_pairs, head_word  # noqa: E402

vp = generate_pairs(args.vis_pairs, split="val", seed_offset=0, seed=1)
n = len(vp["t"]) // 2
hh = tt = dd = 0
for k in range(n):
    pair = []
    for m in (2 * k, 2 * k + 1):
        frames = np.repeat(vp["rgb"][m][None], r.cfg.n_frames, 0)
        steps = list(r.generate(frames, str(vp["instruction"][m])))
        ans = r.tokenizer.decode([s.token_id for s in steps])
        hidden = np.stack([s.hidden for s in steps])
        traj = p.plan(
            vp["rgb"][m], vp["depth"][m].astype(np.float32), SlotGoal(b(hidden)), seed=0
        ).traj
        pair.append(
            (head_word(ans) if ans.startswith("head ") else ans.split(" . ")[0], _heading(traj))
        )
    for m, (hw, h) in zip((2 * k, 2 * k + 1), pair, strict=True):
        other = 2 * k + 1 if m == 2 * k else 2 * k
        hh += hw == head_word(str(vp["answer"][m]))
        tt += abs(_wrap(h - vp["bearing"][m])) < abs(_wrap(h - vp["bearing"][other]))
    dd += pair[0][0] != pair[1][0]
out["visible_pairs"] = {
    "pairs": n,
    "vlm_head_right_pct": 50.0 * hh / n,
    "vlm_head_differs_pct": 100.0 * dd / n,
    "traj_toward_target_pct": 50.0 * tt / n,
}
logging.info("visible pairs %s (%.0f s)", out["visible_pairs"], time.time() - t0)

# early-intent curve at 40 val start poses
fr = (1 / 8, 1 / 4, 1 / 2, 3 / 4)
agree = {f: [] for f in fr}
for spec in make_episodes("vln", "val", 40):
    w = World(spec)
    obs = w.observe()
    frames = np.repeat(obs.rgb[None], r.cfg.n_frames, 0)
    hidden = np.stack([s.hidden for s in r.generate(frames, spec.instruction)])
    full = _heading(p.plan(obs.rgb, obs.depth, SlotGoal(b(hidden)), seed=0).traj)
    for f in fr:
        k = max(1, round(f * len(hidden)))
        h = _heading(p.plan(obs.rgb, obs.depth, SlotGoal(b(hidden[:k])), seed=0).traj)
        agree[f].append(abs(_wrap(h - full)) < math.radians(30))
out["early_curve"] = {f"{f:.3f}": 100.0 * float(np.mean(v)) for f, v in agree.items()}
logging.info("early curve %s (%.0f s)", out["early_curve"], time.time() - t0)

if args.stream:
    rows, ag = [], []
    for s in make_episodes("vln", "val", args.stream):
        res, a = run_vln(s, r, b, p)
        rows.append(res)
        ag.append(a)
        logging.info("stream %s %s", s.episode_id, res)
    out["stream"] = summarize(rows)
    out["stream"]["run_agree"] = 100.0 * float(np.nanmean(ag))
out["wall_s"] = time.time() - t0
logging.info("%s", json.dumps(out, indent=1))
with open(args.json, "w") as f:
    json.dump(out, f, indent=1)
