"""python docs/recipes/2026-12-21/vlm_perception.py VLM_DIR DATA.npz [MAX_SAMPLES] [GEO_DATA.npz] [OUT.json]

How well a VLM's greedy answers tell "the target is visible": its `target … visible|not visible`
clause on every sample of DATA (an npz of `sparkd.train.data.generate`, its 8-frame history and
instruction, as the reasoner process sees them) against the labels in DATA's answers, and against
GEO_DATA's (the same rollouts labelled with the other visibility test) when given. VLM_DIR: a
checkpoint folder ("" = shipped). Prints precision / recall of "visible" and the side accuracy;
OUT.json keeps the per-sample answers' classes with their episode (for `perception_paired.py`).
"""

import json
import re
import sys
import time

import numpy as np
import torch

from sparkd.models.vlm import VlmReasoner
from sparkd.train.data import history_index

TARGET_RE = re.compile(r"target .+? (not visible|visible (left|ahead|right))")


def vis(a: str) -> int:  # -1 no clause, 0 not visible, 1 left, 2 ahead, 3 right
    m = TARGET_RE.search(a)
    if not m:
        return -1
    return 0 if m.group(1) == "not visible" else 1 + ["left", "ahead", "right"].index(m.group(2))


def report(name: str, pred: np.ndarray, lab: np.ndarray) -> str:
    ok = (pred >= 0) & (lab >= 0)
    p, lb = pred[ok] > 0, lab[ok] > 0
    tp = float((p & lb).sum())
    side = float((pred[ok][p & lb] == lab[ok][p & lb]).mean()) if tp else float("nan")
    return (f"{name}: n {int(ok.sum())}, labels visible {int(lb.sum())}, VLM says visible "
            f"{int(p.sum())}; precision {tp / max(1.0, float(p.sum())):.3f}, recall "
            f"{tp / max(1.0, float(lb.sum())):.3f}, side right when both visible {side:.3f}")  # fmt: skip


if __name__ == "__main__":
    torch.set_num_threads(1)
    vlm_dir, path = sys.argv[1], sys.argv[2]
    cap = int(sys.argv[3]) if len(sys.argv) > 3 else 10**9
    geo_path = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] else None
    out = sys.argv[5] if len(sys.argv) > 5 else None
    d = np.load(path)
    hist = history_index(d["episode"], 8)
    idx = np.arange(len(hist))[:cap]
    r = VlmReasoner.load(vlm_dir or None)
    t0 = time.monotonic()
    own = np.array([vis(r.answer(d["rgb"][hist[i]], str(d["instruction"][i]))) for i in idx])
    print(f"{vlm_dir or 'shipped'} on {path}: {len(idx)} samples, {time.monotonic() - t0:.0f} s")
    lab = np.array([vis(str(a)) for a in d["answer"][idx]])
    print(report("against " + path, own, lab))
    if out:
        rec = {"episode": d["episode"][idx].tolist(), "own": own.tolist(), "label": lab.tolist()}
        with open(out, "w") as fh:
            json.dump(rec, fh)
    if geo_path:
        g = np.load(geo_path)
        assert np.array_equal(g["pose"][idx], d["pose"][idx]), "not the same rollouts"
        print(report("against " + geo_path, own, np.array([vis(str(a)) for a in g["answer"][idx]])))
