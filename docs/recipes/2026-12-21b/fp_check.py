"""python docs/recipes/2026-12-21b/fp_check.py HELD.npz[,MORE.npz] DET.pt [DET.pt ...]

Per-frame "visible" false positives (per negative frame) and recall at 0.5 and at the stop's
0.95 of `mask_detector.py` checkpoints on `pixel_detector.py gen` (or `onpolicy_frames.py`)
frames."""

import importlib.util
import sys

import numpy as np
import torch

s_ = importlib.util.spec_from_file_location("md", "docs/recipes/2026-12-21b/mask_detector.py")
md = importlib.util.module_from_spec(s_)  # type: ignore[arg-type]
s_.loader.exec_module(md)  # type: ignore[union-attr]

if __name__ == "__main__":
    torch.set_num_threads(1)
    for held in sys.argv[1].split(","):
        d = dict(np.load(held))
        lab = d["vis"].astype(bool)
        for path in sys.argv[2:]:
            net = md.load_mask_detector(path)
            ps = []
            with torch.inference_mode():
                for k in range(0, len(lab), 500):
                    v, _, _ = net(md.pd.tensor(d["rgb"][k : k + 500], d["depth"][k : k + 500]),
                                  torch.from_numpy(d["color"][k : k + 500]), torch.from_numpy(d["name"][k : k + 500]))  # fmt: skip
                    ps.append(torch.sigmoid(v).numpy())
            p = np.concatenate(ps)
            print(f"{held.split('/')[-1]} ({len(lab)} frames, {int(lab.sum())} positive) {path.split('/')[-1]}: "
                  f"FP per negative frame @0.5 {(p[~lab] > 0.5).mean():.4f} @0.95 {(p[~lab] > 0.95).mean():.4f}; "
                  f"recall @0.5 {(p[lab] > 0.5).mean():.3f} @0.95 {(p[lab] > 0.95).mean():.3f}", flush=True)  # fmt: skip
