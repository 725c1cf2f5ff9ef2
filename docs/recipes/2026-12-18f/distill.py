"""Distil the shipped planner into a narrower vector field (train split only).

python docs/recipes/2026-12-18f/distill.py OUT_DIR [--width 64] [--steps 2000] [--batch 64]

Data: data/distill/pn_expert.npz and data/distill/vln_expert.npz (README.sh makes them); the last
10 episodes of each are held out for the agreement check (same noise, teacher vs student).
Writes OUT_DIR/planner (the student checkpoint) and OUT_DIR/agreement.json.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, PointGoal, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.train.bridge import vlm_hidden
from sparkd.train.data import load
from sparkd.train.distill import distill_planner, sample_agreement
from sparkd.train.planner import concat


def split_last(data: dict[str, np.ndarray], n_eps: int) -> tuple[dict, dict]:
    ep = data["episode"]
    cut = np.unique(ep)[-n_eps]
    tr, ho = ep < cut, ep >= cut
    rows = {k: v for k, v in data.items() if len(v) == len(ep)}  # per-sample arrays
    return {k: v[tr] for k, v in rows.items()}, {k: v[ho] for k, v in rows.items()}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--width", type=int, default=64)
    ap.add_argument("--heads", type=int, default=None)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--resume", action="store_true")
    ap.add_argument(
        "--extra", nargs="*", default=[], help="more PointNav .npz files (e.g. student rollouts)"
    )
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO)
    torch.set_num_threads(1)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    teacher = FlowPlanner.load()
    pn, pn_ho = split_last(load("data/distill/pn_expert.npz"), 10)
    on_path = Path("data/distill/pn_onpolicy.npz")  # the teacher's own states (README.sh)
    if on_path.exists():
        on, _ = split_last(load(on_path), 5)
        pn = concat([pn, on])
    extra = [Path(p) for p in args.extra]
    for p in extra:  # their last 5 episodes are held out too
        pn = concat([pn, split_last(load(p), 5)[0]])
    vln, vln_ho = split_last(load("data/distill/vln_expert.npz"), 10)
    reasoner = VlmReasoner.load()
    bridges = [LatentBridge.load(), LatentBridge.load(kind="meanpool")]
    hid_path = out / "vln_hidden.npz"
    if hid_path.exists():
        z = np.load(hid_path)
        hidden, lengths = z["hidden"], z["lengths"]
    else:
        t0 = time.monotonic()
        _toks, hidden, lengths = vlm_hidden(reasoner, vln, progress=True)
        np.savez(hid_path, hidden=hidden, lengths=lengths)
        logging.info("vlm hidden of %d samples in %.0f s", len(lengths), time.monotonic() - t0)
    meta = distill_planner(
        teacher.net,
        pn,
        out / "planner",
        width=args.width,
        n_heads=args.heads,
        vln=vln,
        hidden=hidden,
        lengths=lengths,
        bridges=[b.net for b in bridges],
        steps=args.steps,
        batch=args.batch,
        lr=args.lr,
        seed=args.seed,
        resume=args.resume,
        progress=True,
        data_meta={
            "files": ["data/distill/pn_expert.npz", "data/distill/vln_expert.npz"]
            + ([str(on_path)] if on_path.exists() else [])
            + [str(p) for p in extra],
            "episodes": "pointnav + vln train seeds 0..239 (240..249 held out)"
            + (", pointnav on-policy train seeds 5300..5394" if on_path.exists() else ""),
            "data_seed": 7,
        },
    )
    student = FlowPlanner.load(str(out / "planner"), None)
    teacher_c = FlowPlanner(teacher.net, teacher.critic)
    student_c = FlowPlanner(student.net, teacher.critic)
    rng = np.random.default_rng(0)
    i_pn = rng.choice(len(pn_ho["t"]), 100, replace=False)
    i_vl = rng.choice(len(vln_ho["t"]), 100, replace=False)
    _t, hid_ho, len_ho = vlm_hidden(reasoner, {k: v[i_vl] for k, v in vln_ho.items()})
    slot_goals = [
        SlotGoal(bridges[0](hid_ho[j, : len_ho[j]].astype(np.float32))) for j in range(len(i_vl))
    ]
    report = {
        "train": meta,
        "point": sample_agreement(
            teacher_c,
            student_c,
            pn_ho["rgb"][i_pn],
            pn_ho["depth"][i_pn].astype(np.float32),
            [PointGoal(g) for g in pn_ho["goal"][i_pn]],
        ),
        "slots": sample_agreement(
            teacher_c,
            student_c,
            vln_ho["rgb"][i_vl],
            vln_ho["depth"][i_vl].astype(np.float32),
            slot_goals,
        ),
    }
    (out / "agreement.json").write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps({k: report[k] for k in ("point", "slots")}, indent=2))


if __name__ == "__main__":
    main()
