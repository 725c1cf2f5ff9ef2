"""python docs/recipes/2026-12-14b/critic_ft.py OUT STEPS NEW_REPEAT FILES...

Fine-tunes the shipped motion critic on its old data (train_pointnav_v2 + DAgger, as shipped)
plus on-policy data of `gen_onpolicy.py` (repeated NEW_REPEAT times, as extra episodes). The last
10 episodes of the last on-policy file are held out for the offline check (argmax pick value,
unsafe share, and for samples with a distracted walker < 2 m: how often the pick is a wait).
"""

import json
import logging
import sys
from pathlib import Path

import numpy as np
import torch

from sparkd.models.critic import SafetyCritic
from sparkd.train.critic import previous_index, train_critic

torch.set_num_threads(1)
logging.basicConfig(level=logging.INFO)
out, steps, rep, files = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
keys = ["rgb", "depth", "pose", "cand", "value", "t", "episode"]
OLD = ["data/train_pointnav_v2.npz", "data/train_pointnav_dagger.npz"]


def part(path: str, ep_base: int) -> dict[str, np.ndarray]:
    z = np.load(path)
    d = {k: z[k] for k in keys}
    d["near"] = z["near"] if "near" in z.files else np.full(len(d["t"]), np.inf)
    d["episode"] = d["episode"] + ep_base
    return d


parts = [part(f, 100000 * i) for i, f in enumerate(OLD)]
new = [part(f, 100000 * (10 + i)) for i, f in enumerate(files)]
last = new[-1]
cut = np.unique(last["episode"])[-10]
held = {k: v[last["episode"] >= cut] for k, v in last.items()}
new[-1] = {k: v[last["episode"] < cut] for k, v in last.items()}
for r in range(rep):
    for p in new:
        parts.append({**p, "episode": p["episode"] + 1000000 * r})
data = {k: np.concatenate([p[k] for p in parts]) for k in [*keys, "near"]}
print("train samples", len(data["t"]), "held out", len(held["t"]), flush=True)


def check(critic: SafetyCritic, d: dict[str, np.ndarray]) -> dict[str, float]:
    """Argmax and shipped-rule ("filter": veto < -1, medoid vs all) picks: mean privileged value,
    unsafe share, share of waits; on all held-out samples and on those with a distracted walker
    within 2 m."""
    from sparkd.train.critic import batch_scores, critic_batch

    net = critic.net
    full = {**d, "prev": previous_index(d)}
    idx = np.arange(len(d["t"]))
    rgbd, cand, value, motion = critic_batch(full, idx, np.zeros(len(idx), bool), net.cfg.motion)
    b, m = value.shape
    with torch.inference_mode():
        pred = batch_scores(net, rgbd, cand, motion)
    flat = cand[..., :2].reshape(b, m, -1)
    dist = torch.cdist(flat, flat).mean(-1)  # (B, M)
    keep = pred >= -1.0
    keep = torch.where(keep.any(1, keepdim=True), keep, pred >= pred.max(1, keepdim=True).values)
    filt = torch.where(keep, dist, torch.full_like(dist, float("inf"))).argmin(1)
    arg = pred.argmax(1)
    rows = torch.arange(b)
    travel = cand[..., -1, :2].norm(dim=-1)  # (B, M)
    out: dict[str, float] = {}
    near = torch.as_tensor(d["near"] < 2.0)
    for name, mask in (("all", torch.ones(b, dtype=torch.bool)), ("near", near)):
        if int(mask.sum()) == 0:
            continue
        v = value[mask]
        out[f"{name}_n"] = int(mask.sum())
        out[f"{name}_random"] = float(v.mean())
        out[f"{name}_best"] = float(v.max(1).values.mean())
        for rule, pick in (("argmax", arg), ("filter", filt)):
            pv = value[rows, pick][mask]
            out[f"{name}_{rule}_value"] = float(pv.mean())
            out[f"{name}_{rule}_unsafe"] = float((pv < -1.0).float().mean())
            out[f"{name}_{rule}_wait"] = float((travel[rows, pick][mask] < 0.3).float().mean())
        # veto quality: of the truly unsafe candidates, the share vetoed; of the safe, kept
        unsafe = v < -1.0
        out[f"{name}_veto_recall"] = float((~keep[mask] & unsafe).sum() / unsafe.sum().clamp(min=1))
        out[f"{name}_keep_recall"] = float(
            (keep[mask] & ~unsafe).sum() / (~unsafe).sum().clamp(min=1)
        )
    return {k: round(x, 3) for k, x in out.items()}


before = check(SafetyCritic.load(None), held)
print("shipped critic on held-out:", json.dumps(before), flush=True)
meta = train_critic(data, Path(out), steps=steps, batch=32, lr=3e-4, seed=3, init="",
                    state_dir=Path("data/onpol"), data_meta={"old": OLD, "new": files, "repeat": rep,
                    "held_out": "last 10 episodes of the last new file"})  # fmt: skip
after = check(SafetyCritic.load(out), held)
print("new critic on held-out:", json.dumps(after), flush=True)
summary = {"before": before, "after": after, "final_loss": meta.get("final_loss")}
Path(out + ".check.json").write_text(json.dumps(summary, indent=1))
