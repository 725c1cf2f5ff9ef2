"""Train an `IntentProbe` on one bridge's slots (train split only).

Data: for TRAIN VLN episodes, the start frame (repeated to the VLM's 8 frames) and the episode's
instruction; per episode `answers` random answers in the VLM's grammar (`ReasoningLabels`, the
heading uniform over the circle, one in eight at the goal, the target seen or not, people near or
not) are teacher-forced through the frozen VLM, and every prefix H^(1:k) goes through the frozen
bridge. Each (slots, heading of the answer) pair is a sample, so the probe also sees the prefixes
that do not yet name the heading. The last `held_out` episodes are held out.

    python -m sparkd.train.intent --episodes 200 --out sparkd/assets/intent_label
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.intent import IntentConfig, IntentProbe
from sparkd.models.reasoning import HEADINGS, ReasoningLabels, heading_word
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.instructions import target_phrase


def random_answer(rng: np.random.Generator, target: str) -> tuple[str, int]:
    """One answer in the grammar and the index of its heading in `HEADINGS`."""
    at_goal = bool(rng.random() < 1 / 8)
    bearing = float(rng.uniform(-math.pi, math.pi))
    seen = rng.random() < 0.4
    person = rng.random() < 0.5
    lab = ReasoningLabels(
        path_bearing=bearing,
        at_goal=at_goal,
        target=target,
        target_bearing=float(rng.uniform(-0.7, 0.7)) if seen else None,
        person_bearing=float(rng.uniform(-0.7, 0.7)) if person else None,
        person_dist=float(rng.uniform(0.3, 4.0)) if person else None,
        goal_dist=float(rng.uniform(0.5, 10.0)),
        free_m=float(rng.uniform(0.0, 1.0)),
    )
    return lab.answer(), HEADINGS.index(heading_word(bearing, at_goal))


def make_data(
    episodes: int,
    answers: int,
    reasoner: VlmReasoner,
    bridge: LatentBridge,
    seed: int = 0,
    seed_offset: int = 0,
) -> dict[str, np.ndarray]:
    """slots (S, N, d), heading (S,), k (S,), episode (S,) over `episodes` train episodes."""
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.world import World

    rng = np.random.default_rng(seed)
    slots, heads, ks, eps = [], [], [], []
    for e, spec in enumerate(make_episodes("vln", "train", episodes, seed_offset=seed_offset)):
        obs = World(spec).observe()
        frames = np.repeat(obs.rgb[None], reasoner.cfg.n_frames, 0)
        instruction = spec.instruction or ""
        phrase = target_phrase(instruction) or "white table"
        target = phrase if len(phrase.split()) == 2 else f"white {phrase}"
        for _ in range(answers):
            text, head = random_answer(rng, target)
            hidden = np.stack([s.hidden for s in reasoner.generate(frames, instruction, say=text)])
            for k in range(1, len(hidden) + 1):
                slots.append(bridge(hidden[:k]))
                heads.append(head)
                ks.append(k)
                eps.append(e)
    return {
        "slots": np.stack(slots).astype(np.float32),
        "heading": np.asarray(heads, np.int64),
        "k": np.asarray(ks, np.int64),
        "episode": np.asarray(eps, np.int64),
    }


def train(
    data: dict[str, np.ndarray],
    held_out: int,
    steps: int = 1500,
    batch: int = 256,
    lr: float = 2e-3,
    seed: int = 0,
    cfg: IntentConfig | None = None,
) -> tuple[IntentProbe, dict[str, Any]]:
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    probe = IntentProbe(cfg)
    last = int(data["episode"].max())
    tr = np.flatnonzero(data["episode"] <= last - held_out)
    te = np.flatnonzero(data["episode"] > last - held_out)
    x = torch.from_numpy(data["slots"])
    y = torch.from_numpy(data["heading"])
    opt = torch.optim.AdamW(probe.parameters(), lr=lr, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, steps)
    losses = []
    for _ in range(steps):
        idx = torch.from_numpy(rng.choice(tr, batch))
        loss = nn.functional.cross_entropy(probe(x[idx]), y[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        losses.append(loss.item())
    probe.eval()
    meta: dict[str, Any] = {"first_loss": losses[0], "final_loss": float(np.mean(losses[-50:]))}
    if len(te):
        meta["held_out"] = evaluate(probe, {k: v[te] for k, v in data.items()})
    return probe, meta


@torch.inference_mode()
def evaluate(probe: IntentProbe, data: dict[str, np.ndarray], sure: float = 0.8) -> dict[str, Any]:
    """Accuracy by prefix length, and how often a sure prediction (p ≥ `sure`) is right."""
    p = torch.softmax(probe(torch.from_numpy(data["slots"])), 1).numpy()
    pred, conf = p.argmax(1), p.max(1)
    ok = pred == data["heading"]
    out: dict[str, Any] = {"samples": len(ok), "accuracy": float(ok.mean())}
    for k in (1, 2, 3, 4, 8):
        m = data["k"] == k
        if m.any():
            out[f"accuracy_k{k}"] = float(ok[m].mean())
            out[f"sure_share_k{k}"] = float((conf[m] >= sure).mean())
    s = conf >= sure
    out["sure_share"] = float(s.mean())
    out["sure_precision"] = float(ok[s].mean()) if s.any() else float("nan")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=200)
    ap.add_argument("--answers", type=int, default=8, help="random answers per episode")
    ap.add_argument("--held-out", type=int, default=20, help="last episodes held out")
    ap.add_argument("--seed-offset", type=int, default=0, help="first train seed")
    ap.add_argument("--steps", type=int, default=1500)
    ap.add_argument(
        "--bridge", default="bridge_label", help="the bridge asset whose slots it reads"
    )
    ap.add_argument("--out", required=True)
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args(argv)
    torch.set_num_threads(a.threads)
    t0 = time.monotonic()
    reasoner = VlmReasoner.load()
    bridge = LatentBridge.load(str(asset_dir(a.bridge)))
    data = make_data(a.episodes, a.answers, reasoner, bridge, seed_offset=a.seed_offset)
    t_data = time.monotonic() - t0
    print(f"{len(data['heading'])} samples from {a.episodes} train episodes in {t_data:.0f} s")
    n, d = data["slots"].shape[1:]
    probe, meta = train(
        data, a.held_out, a.steps, cfg=IntentConfig(n_slots=n, d=d, bridge=a.bridge)
    )
    meta.update(
        episodes=f"vln train seeds {a.seed_offset}..{a.seed_offset + a.episodes - 1}, last {a.held_out} held out",
        answers_per_episode=a.answers, samples=len(data["heading"]), steps=a.steps,
        bridge=a.bridge, data_s=round(t_data, 1), train_s=round(time.monotonic() - t0 - t_data, 1),
    )  # fmt: skip
    probe.save(a.out, train_meta=meta)
    print(json.dumps(meta, indent=2))
    print(f"wrote {Path(a.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
