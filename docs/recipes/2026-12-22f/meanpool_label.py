"""A meanpool bridge for the seek front-end, trained as the shipped `bridge_label` was.

`bridge_label` (the seek front-end's xattn bridge) learnt from the privileged label answers
teacher-forced through a VLM; the meanpool method had only `bridge_meanpool`, trained on the
VLM's own answers, so `meanpool` vs `stream` under `front_end: seek` compared two trainings as
well as two bridges. This trains the meanpool twin with `bridge_label`'s settings (init from
the shipped meanpool bridge, 1000 steps, batch 64, intent_w = contrast_w = 0.5, planner frozen)
on the label answers of train VLN episodes 0..249 (`sparkd train data`'s default), teacher-forced
through the shipped VLM (the one the benchmark runs).

    python docs/recipes/2026-12-22f/meanpool_label.py OUT_DIR [DATA_DIR]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import torch


def main() -> None:
    from sparkd.models.checkpoint import asset_dir
    from sparkd.models.planner import FlowPlanner
    from sparkd.models.vlm import VlmReasoner
    from sparkd.train.bridge import forced_hidden, train_bridge
    from sparkd.train.data import DataSettings, generate, load

    torch.set_num_threads(1)
    out = Path(sys.argv[1])
    ddir = Path(sys.argv[2]) if len(sys.argv) > 2 else out / "data"
    ddir.mkdir(parents=True, exist_ok=True)
    vln_path = ddir / "train_vln.npz"
    if not vln_path.exists():
        generate("vln", "train", 250, vln_path, workers=2, settings=DataSettings(seed=0))
    vln = load(vln_path)
    vln = {k: v for k, v in vln.items() if len(v) == len(vln["episode"])}
    reasoner = VlmReasoner.load(str(asset_dir("vlm")))
    _, hidden, lengths = forced_hidden(reasoner, vln, progress=True)
    planner = FlowPlanner.load(str(asset_dir("planner"))).net
    meta = train_bridge(
        planner,
        vln,
        hidden,
        lengths,
        vln,
        out / "bridge_meanpool_label",
        kind="meanpool",
        train_planner=False,
        steps=1000,
        seed=0,
        progress=True,
        state_dir=ddir / "state",
        data_meta={
            "vln": f"{vln_path} (train 0..249, sparkd train data's default)",
            "answers": "labels teacher-forced",
            "vlm": "sparkd/assets/vlm (shipped)",
        },
        init_bridge=str(asset_dir("bridge_meanpool")),
    )
    print(json.dumps(meta, indent=2, default=str))


if __name__ == "__main__":
    main()
